// glTF 2.0 binary (.glb) of one or more animated characters on a terrain, for Blender's
// importer and web viewers. Written with tinygltf.
//
// Layout: a root node "motionopt_root" rotated -90 deg about X (motionopt is Z-up, glTF
// Y-up); under it a node "terrain" with the terrain mesh (flat shaded) and one group node
// per character named after it. A group holds one node per body, "<character>/<body>",
// with the body's geoms merged into one mesh and LINEAR translation + rotation channels
// holding the body's world pose (from forward kinematics) keyed at i / fps. Bodies are
// siblings, not a hierarchy, so every key is exactly the FK pose. A body labelled in
// contact at some frame has a child marker node "<character>/<body>/contact" (a sphere at
// the body's first geom) whose scale is STEP-animated: 1 while contacts[t][b] >= the
// threshold, 0 otherwise. All channels of all characters sit in one animation "motion".
#pragma once

#include <array>
#include <string>
#include <vector>

#include "geometry/terrain.h"
#include "kinematics/model.h"
#include "kinematics/motion.h"

namespace motionopt {

struct GltfCharacter {
  std::string name;             // group node name and body node prefix, e.g. "input"
  const MotionFrames* motion = nullptr;
  std::array<double, 4> color{0.35, 0.5, 0.75, 1.0};  // linear RGBA of the body meshes
};

struct GltfExportOptions {
  int segments = 24;               // subdivisions around spheres, capsules, cylinders
  double contact_threshold = 0.5;  // contacts[t][b] >= this shows the marker
  double marker_radius = 0.035;    // metres
  std::array<double, 4> marker_color{0.9, 0.1, 0.1, 1.0};
  std::array<double, 4> terrain_color{0.45, 0.5, 0.42, 1.0};
};

// Colours used when the caller has no preference: the first character (input) grey-blue,
// the second (e.g. the optimized result) orange.
std::array<double, 4> default_character_color(int index);

// GLB bytes. `terrain` may be null. Every motion is validated against the model; throws
// std::invalid_argument naming the character and field when one does not fit.
std::string gltf_binary(const Model& model, const std::vector<GltfCharacter>& characters,
                        const Terrain* terrain, const GltfExportOptions& options);

// gltf_binary written to `path` atomically.
void write_gltf_file(const std::string& path, const Model& model,
                     const std::vector<GltfCharacter>& characters, const Terrain* terrain,
                     const GltfExportOptions& options);

}  // namespace motionopt
