// The terrains the experiments run on, by name, built from geometry's generators and the
// PARC files. Deterministic: the same name always gives the same terrain.
#pragma once

#include <string>
#include <vector>

#include "geometry/sdf_factory.h"
#include "geometry/terrain.h"

namespace motionopt::experiments {

struct NamedTerrain {
  std::string name;  // e.g. "parc-sfu", "stairs", "mesh-100k", "tunnel"
  std::string kind;  // "heightfield" or "mesh"
  Terrain terrain;
};

// A heightfield terrain whose blocky mesh has its floor kFloorDepth below the lowest cell,
// far from the points the experiments sample (the heightfield itself has no floor).
inline constexpr double kFloorDepth = 2.0;
Terrain heightfield_terrain(const Heightfield& heightfield, const std::string& source);
Terrain mesh_terrain(TriangleMesh mesh, const std::string& source);

// Options for `backend` with the library's defaults, vdb at `voxel_size` metres with its
// bands widened where needed to the 3 voxels (plus half a voxel) it requires. "vdb-coarse" is
// vdb with vdb_far_field "coarse" (its coarse voxel no finer than `voxel_size`).
SdfOptions backend_options(const std::string& backend, double voxel_size);

// The heightfields of PARC's motion files in <shared>/parc/motions/ (empty when absent).
std::vector<NamedTerrain> parc_heightfield_terrains();
// Our procedural heightfields: "stairs", "boxes", "pits".
std::vector<NamedTerrain> procedural_heightfield_terrains();
// A rough closed mesh terrain of about `triangles` triangles.
NamedTerrain heavy_mesh_terrain(int triangles);
// Shapes no heightfield can hold: "ledge", "tunnel", "bridge".
NamedTerrain overhang_terrain(const std::string& name);
std::vector<std::string> overhang_terrain_names();

// Heightfield of the highest surface of a mesh at `dx` (what a heightfield backend sees).
Heightfield upper_envelope(const TriangleMesh& mesh, double dx);

}  // namespace motionopt::experiments
