// libFuzzer target for the MJCF scene reader (geometry/scene): any bytes either give a scene
// or one of our errors (std::runtime_error naming the file), and a scene that loads is
// usable: finite poses with unit rotations, finite sizes, and each analytic solid's signed
// distance finite — never a silently broken terrain.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "geometry/primitive_distance.h"
#include "geometry/scene/mjcf_scene.h"

namespace {

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "loaded scene is broken: %s\n", what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  motionopt::Scene scene;
  try {
    scene = motionopt::parse_mjcf_scene(xml, "fuzz.xml", "/nonexistent-scene-dir");
  } catch (const std::runtime_error&) {
    return 0;
  }
  for (const motionopt::Solid& s : scene.solids) {
    if (!s.pos.allFinite() || !s.size.allFinite()) fail("non-finite pose or size");
    if (std::abs(s.rot.norm() - 1.0) > 1e-9) fail("rotation not a unit quaternion");
    if (s.type == motionopt::SolidType::kHeightfield) {
      if (!s.heightfield || s.heightfield->nrow < 2 || s.heightfield->ncol < 2 ||
          s.heightfield->elevation.size() !=
              static_cast<size_t>(s.heightfield->nrow) * s.heightfield->ncol)
        fail("hfield without consistent samples");
      for (double e : s.heightfield->elevation)
        if (!(e >= 0.0 && e <= 1.0)) fail("hfield elevation outside [0, 1]");
      continue;
    }
    if (!motionopt::is_analytic(s.type)) continue;
    const double d = motionopt::solid_signed_distance(s, Eigen::Vector3d(0.1, -0.2, 0.3), nullptr);
    if (std::isnan(d)) fail("NaN signed distance");
  }
  return 0;
}
