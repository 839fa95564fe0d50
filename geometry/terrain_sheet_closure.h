// Closes an open terrain sheet (a scanned or exported ground surface with one rim) into a
// solid the signed-distance backends accept: walls straight down from the rim to a flat
// floor below the lowest vertex, and the floor itself. Meant for sheets that face up (+z)
// and are height-like near their rim; the walls are not checked against the sheet, so a
// sheet that overhangs beyond its own rim would be closed wrongly.
#pragma once

#include "geometry/triangle_mesh.h"

namespace motionopt {

// The sheet plus walls and floor, `floor_depth` metres below its lowest vertex. Throws
// std::invalid_argument naming mesh.source when the sheet has no boundary, more than one
// boundary loop (holes), a rim vertex on two loops, a rim that runs clockwise seen from
// above (the sheet faces down), or a rim that is not a simple polygon seen from above.
TriangleMesh close_terrain_sheet(const TriangleMesh& sheet, double floor_depth);

}  // namespace motionopt
