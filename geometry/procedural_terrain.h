// Our own terrains for tests, benchmarks and examples. Every generator is deterministic for
// its seed (bit for bit: std::mt19937_64 and our own int->double mapping, no std
// distributions).
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "geometry/heightfield.h"
#include "geometry/triangle_mesh.h"

namespace motionopt {

struct HeightfieldGrid {
  int nx = 64, ny = 64;
  double dx = 0.1;
  Eigen::Vector2d min_point = Eigen::Vector2d::Zero();  // centre of cell (0, 0)
};

Heightfield flat_heightfield(const HeightfieldGrid& grid, double height = 0.0);
// Steps rising along +x: cells [k * step_cells, (k+1) * step_cells) have height k * step_height.
Heightfield stairs_heightfield(const HeightfieldGrid& grid, double step_height, int step_cells);
// `count` random axis-aligned boxes (1..max_cells cells a side) of height in
// [min_height, max_height] on flat ground at 0; overlapping boxes keep the higher top.
Heightfield boxes_heightfield(const HeightfieldGrid& grid, int count, double min_height,
                              double max_height, int max_cells, std::uint64_t seed);
// Flat ground at 0 with `count` random rectangular pits (1..max_cells a side) of `depth`.
Heightfield pits_heightfield(const HeightfieldGrid& grid, int count, double depth, int max_cells,
                             std::uint64_t seed);
// Every cell an independent height in [min_height, max_height]: the worst case for searches.
Heightfield random_heightfield(const HeightfieldGrid& grid, double min_height, double max_height,
                               std::uint64_t seed);

// Meshes a heightfield cannot hold. Each is closed, manifold, oriented outward, and stands on
// a ground slab [-size_x/2, size_x/2] x [-size_y/2, size_y/2] x [-slab_depth, 0].
struct StructureOptions {
  double size_x = 6.0, size_y = 4.0;
  double slab_depth = 0.5;
};
// A slab you can walk under: a box on a pillar, its ledge overhanging free space at
// height `clearance` (top at clearance + thickness).
TriangleMesh overhang_ledge_mesh(const StructureOptions& options, double clearance = 1.0,
                                 double thickness = 0.2);
// A block with a straight tunnel along x (cross-section width x height) cut through it; the
// ground slab is the tunnel's floor (z = 0).
TriangleMesh tunnel_mesh(const StructureOptions& options, double tunnel_width = 1.2,
                         double tunnel_height = 1.5, double block_height = 2.2);
// A deck spanning two abutments along x, with open space below at height `clearance`.
TriangleMesh bridge_mesh(const StructureOptions& options, double clearance = 1.2,
                         double deck_thickness = 0.2, double deck_width = 1.5);

// A closed terrain block of about `target_triangles` triangles: a bumpy top (smooth random
// bumps of amplitude `bump_height`) over [-size/2, size/2]^2, walls and a flat bottom at
// -depth. For benchmarks (1M+ triangles are fine).
TriangleMesh bumpy_terrain_mesh(double size, std::size_t target_triangles, double bump_height,
                                double depth, std::uint64_t seed);

// Cells on `grid`: the highest surface point of the mesh over each cell centre (a vertical
// ray cast down from above), `empty_height` where no triangle lies above/below the centre.
// The heightfield stand-in for a mesh (it fills in overhangs and tunnels).
Heightfield upper_envelope_heightfield(const TriangleMesh& mesh, const HeightfieldGrid& grid,
                                       double empty_height);

}  // namespace motionopt
