// A PARC heightfield as a closed blocky triangle mesh, for the mesh backends and for
// checking them against the exact heightfield SDF.
#pragma once

#include "geometry/heightfield.h"
#include "geometry/triangle_mesh.h"

namespace motionopt {

// Tops of the cells, side walls between neighbouring cells of different heights, outer walls
// around the grid and a floor at z = (lowest height) - floor_depth (floor_depth > 0; columns
// are unbounded below in the SDF, the mesh has to stop somewhere). Oriented outward.
// Vertical edges are split at every height incident to their corner, so there are no
// T-junctions: every edge is shared by exactly two triangles of opposite orientation.
// Where two columns touch only along a vertical edge (a checkerboard corner), that edge is
// doubled (two coincident vertices), so the mesh stays edge-manifold.
// Throws std::invalid_argument for an invalid heightfield or floor_depth <= 0.
TriangleMesh heightfield_to_mesh(const Heightfield& heightfield, double floor_depth);

}  // namespace motionopt
