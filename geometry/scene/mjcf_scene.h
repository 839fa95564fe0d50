// MJCF scenes as terrain: the static geoms of a MuJoCo XML file as world-posed solids.
//
// Static: the worldbody's own geoms and the geoms of bodies with no joint (joint or
// freejoint) in themselves or any body above them; jointed bodies are a robot and skipped.
// Read as MuJoCo does: <include file> (paths from the main file's folder, nested, no
// cycles), <default> classes (nested, class= and childclass=), <compiler angle eulerseq
// meshdir assetdir> (meshdir over assetdir; hfield PNGs resolve like meshes),
// pos / quat / axisangle / euler / xyaxes / zaxis, fromto (capsule, cylinder, box,
// ellipsoid; a box's or ellipsoid's x and y half sizes are then both the first size, as
// MuJoCo's), <frame> (pos and orientation, childclass).
// Geoms: plane, box, sphere, capsule, cylinder, ellipsoid (sizes as geometry/solid.h),
// mesh (<asset><mesh file scale>: STL, OBJ, PLY, OFF) and hfield (<asset><hfield> from a
// PNG file or nrow/ncol/elevation, size rx ry top base, elevation normalised to [0, 1] as
// MuJoCo does: minus its minimum, over its range when that is not zero).
// Visual-only geoms (contype = conaffinity = 0) are skipped unless include_visual_geoms.
// Planes: MuJoCo collides with every plane as unbounded; here a plane with both sizes > 0
// is bounded to its rectangle (geometry/solid.h).
// Sloppy files: what MuJoCo accepts is accepted: stray closing </mujoco> tags after the
// root, and elements that do not shape the terrain (actuator, sensor, light, ...), which
// are listed in Scene::ignored.
// Errors: std::runtime_error "<file>: <element>: attribute '<name>': <what>", the file
// being the one (main or included) that holds the element.
#pragma once

#include <string>
#include <vector>

#include "geometry/solid.h"

namespace motionopt {

struct SceneOptions {
  bool include_visual_geoms = false;
};

struct Scene {
  std::string source;              // the main file
  std::vector<Solid> solids;       // in document order
  std::vector<std::string> files;  // every file read: MJCF, includes, meshes, PNGs
  // One line: what was read but does not shape the terrain ("" when nothing), e.g.
  // "ignored 3 geoms of 1 jointed body, 2 visual-only geoms, <actuator> x1, <sensor> x1".
  std::string ignored;
};

Scene read_mjcf_scene(const std::string& path, const SceneOptions& options = {});
// `xml` named `source` in messages; includes, meshes and PNGs resolve against base_dir.
Scene parse_mjcf_scene(const std::string& xml, const std::string& source,
                       const std::string& base_dir, const SceneOptions& options = {});

}  // namespace motionopt
