// A generated test level, written as MJCF (with an include, an hfield PNG and a mesh) and
// as one OBJ of overlapping closed solids, with the solids it means (the truth the reader
// and the backends are checked against).
//
// Content: an unbounded floor plane; `rubble` overlapping rotated boxes, cylinders,
// capsules, spheres and ellipsoids, many through the floor, their orientations written as
// quat, axisangle, euler, xyaxes, zaxis and fromto in turn; a flight of stairs whose steps
// touch face to face (a rotated body with childclass); a tilted ramp; a raised bounded
// plane; a static body with children; optionally an hfield (PNG) and a mesh rock. Sloppy
// on purpose: an <include>, nested default classes, a visual-only geom and a jointed body
// (both to be skipped), <actuator> and <sensor> sections, and </mujoco> closed twice.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "geometry/solid.h"

namespace motionopt {

struct LevelOptions {
  std::uint64_t seed = 1;
  int rubble = 110;
  // false: analytic solids only (backend "primitives" takes it).
  bool hfield_and_mesh = true;
};

struct GeneratedLevel {
  std::string xml_path;       // <dir>/level.xml (includes level_rubble.xml, assets/)
  std::string obj_path;       // <dir>/level.obj
  std::vector<Solid> solids;  // the static, non-visual geoms in document order
};

// Writes into `dir` (created if needed); throws std::runtime_error naming a file it cannot
// write.
GeneratedLevel write_generated_level(const std::string& dir, const LevelOptions& options = {});

}  // namespace motionopt
