#include "geometry/solid.h"

#include "geometry/fnv1a_hash.h"
#include "geometry/mesh_hash.h"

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

std::uint64_t solids_content_hash(const std::vector<Solid>& solids) {
  Fnv1a f;
  f.value(solids.size());
  for (const Solid& s : solids) {
    f.value(static_cast<int>(s.type));
    f.bytes(s.pos.data(), 3 * sizeof(double));
    f.bytes(s.rot.coeffs().data(), 4 * sizeof(double));
    f.bytes(s.size.data(), 4 * sizeof(double));
    if (s.mesh) {
      hash_mesh(f, *s.mesh);
    }
    if (s.heightfield) {
      f.value(s.heightfield->nrow);
      f.value(s.heightfield->ncol);
      f.bytes(s.heightfield->elevation.data(), s.heightfield->elevation.size() * sizeof(double));
    }
  }
  return f.h;
}

}  // namespace motionopt
