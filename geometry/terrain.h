// A terrain is a PARC heightfield or a triangle mesh; either can be turned into the other's
// kind where the backends need it (heightfield -> closed blocky mesh).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "geometry/heightfield.h"
#include "geometry/triangle_mesh.h"

namespace motionopt {

struct Terrain {
  std::optional<Heightfield> heightfield;  // set for heightfield terrains
  TriangleMesh mesh;                       // always set (built from the heightfield if needed)
  std::string source;
};

}  // namespace motionopt
