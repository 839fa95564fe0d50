#include "geometry/solid.h"

namespace motionopt {

const char* solid_type_name(SolidType type) {
  switch (type) {
    case SolidType::kPlane:
      return "plane";
    case SolidType::kBox:
      return "box";
    case SolidType::kSphere:
      return "sphere";
    case SolidType::kCapsule:
      return "capsule";
    case SolidType::kCylinder:
      return "cylinder";
    case SolidType::kEllipsoid:
      return "ellipsoid";
    case SolidType::kMesh:
      return "mesh";
    case SolidType::kHeightfield:
      return "hfield";
  }
  return "?";
}

}  // namespace motionopt
