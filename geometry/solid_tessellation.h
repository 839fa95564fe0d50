// Solids -> one triangle mesh of overlapping closed components, for the mesh backends
// (vdb, embree, mesh-exact). Each solid is its own closed, outward-oriented component
// (no vertex shared with another solid).
// - Curved solids (sphere, capsule, cylinder, ellipsoid) are inscribed polyhedra, their
//   vertices on the surface, fine enough that no point of the surface is farther than
//   max_sag from the polyhedron.
// - An unbounded plane becomes a box kPlaneSolidDepth deep, covering the other solids'
//   extent (seen in the plane's frame) plus plane_margin on every side, at least
//   plane_margin from its origin; a bounded plane is the box of its rectangle.
// - An hfield is MuJoCo's triangulated surface closed by walls down to z = -base and a
//   floor there. A mesh is its vertices posed in the world.
#pragma once

#include <vector>

#include "geometry/solid.h"
#include "geometry/triangle_mesh.h"

namespace motionopt {

struct TessellationOptions {
  double max_sag = 5e-4;      // metres
  double plane_margin = 2.0;  // metres
};

TriangleMesh tessellate_solids(const std::vector<Solid>& solids,
                               const TessellationOptions& options = {});

}  // namespace motionopt
