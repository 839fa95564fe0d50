// Chooses a SignedDistance backend by the name used in configs.
#pragma once

#include <memory>
#include <string>

#include "geometry/signed_distance.h"
#include "geometry/terrain.h"

namespace motionopt {

struct SdfOptions {
  // "heightfield", "vdb", "mesh-exact", "embree", "primitives" (scene terrains of analytic
  // solids only: geometry/primitives_signed_distance.h)
  std::string backend = "heightfield";
  // vdb defaults keep a whole PARC terrain (40 m square) near 0.3 GB; the exact far field
  // answers beyond the band, so contact reach does not depend on the band width.
  double voxel_size = 0.05;  // vdb: metres
  // vdb: grid band (metres) above / below the surface; beyond it (less a voxel) an exact far
  // field answers, so thin bands (0.1 m) suffice and keep the grid small.
  double exterior_band = 0.2;
  double interior_band = 0.15;
  std::string cache_dir;  // vdb: where .vdb grids are cached; empty: no cache
  // vdb: what answers beyond the band. "exact": the exact far field straight away (its cost
  // grows with the mesh: Embree's tree gets deeper). "coarse": first a second level set of the
  // same mesh at vdb_far_voxel_size, vdb_far_exterior_band above the surface and 3 coarse
  // voxels below, answered like the band (trilinear value and its gradient, error about one
  // coarse voxel), cached beside the band grid; only beyond it the exact far field. Per-point
  // cost then hardly depends on the mesh size.
  std::string vdb_far_field = "exact";
  // 4x the band's default voxel: the coarse grid stays small beside the band grid (measured:
  // +15 MB on a 182 MB teaser-sized band grid, +5 MB on a 230k-triangle mesh at 2 cm), and
  // its trilinear error stays small against the distances of 0.2 m and more that it answers:
  // p95 ~1 cm; max 0.05-0.1 m on meshes, at medial surfaces where the distance has a kink, and
  // up to 0.27 m between thin columns of blocky heightfields (boxes, pits) just outside the
  // band, where "coarse" buys nothing anyway (the exact far field is analytic there).
  // Must be >= voxel_size.
  double vdb_far_voxel_size = 0.2;
  // The grid trusts its band less one coarse voxel: 2 m covers a standing humanoid's points
  // (head ~1.8 m above the ground). At 1.5 m the points above 1.3 m (head, shoulders)
  // still went to Embree and the cost kept growing with the mesh (scaling: exponent 0.27
  // against 0.00 at 2 m, for 0.3 MiB more). Must be >= exterior_band and >= 3 coarse voxels.
  double vdb_far_exterior_band = 2.0;
  // Mesh backends on a heightfield terrain without a mesh: floor of heightfield_to_mesh,
  // this far below the lowest cell (the heightfield's columns are unbounded below).
  double mesh_floor_depth = 2.0;
  // vdb: refuse grids whose estimated size exceeds this (the band costs ~8 B per voxel of
  // surface area x band thickness; 2 cm voxels over a whole PARC terrain take gigabytes).
  double vdb_max_gigabytes = 4.0;
};

// Throws std::invalid_argument when the backend is unknown or cannot take this terrain
// (e.g. "heightfield" for a mesh terrain, "vdb" for an open mesh), naming both. "embree" and
// "mesh-exact" take any mesh (geometry/solid_mesh.h says how they read it).
// "vdb" answers beyond its band with an exact far field: the heightfield SDF for heightfield
// terrains, Embree for meshes (geometry/vdb/vdb_signed_distance.h); a scene's grid is filled
// from its solids' own exact SDFs (analytic, Embree on one mesh or hfield's triangles) and
// their union (geometry/union_signed_distance.h) is its far field; with vdb_far_field
// "coarse" a coarse VdbSignedDistance of the same mesh comes in between (its own far field is
// the exact one). Invalid vdb_far_* options throw std::invalid_argument naming the option.
// A terrain.grid_file takes "vdb" only and keeps the grid's own voxel size and bands (the
// options' are ignored); it has no far field, so beyond its band points get the band value.
// An unreadable grid file throws std::runtime_error naming it.
std::unique_ptr<SignedDistance> make_signed_distance(const Terrain& terrain,
                                                     const SdfOptions& options);

}  // namespace motionopt
