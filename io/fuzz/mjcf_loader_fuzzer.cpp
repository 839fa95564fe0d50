// libFuzzer target for the MJCF loader: any bytes either give a Model or one of our errors
// (runtime_error from the loader, invalid_argument from the model), and a Model that loads
// is usable: finite offsets, unit orientations and geoms, and forward kinematics of the
// rest pose gives finite body poses — never a silently broken character.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "kinematics/forward_kinematics.h"
#include "kinematics/mjcf_loader.h"
#include "kinematics/model.h"
#include "kinematics/motion.h"

namespace {

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "loaded model is broken: %s\n", what);
  std::abort();
}

void check_model(const motionopt::Model& model) {
  for (int b = 0; b < model.num_bodies(); ++b) {
    const motionopt::Body& body = model.body(b);
    if (!body.local_pos.allFinite()) fail("non-finite body pos");
    if (!body.local_rot.coeffs().allFinite() || std::abs(body.local_rot.norm() - 1.0) > 1e-9)
      fail("body orientation not a unit quaternion");
    if (!body.hinge_axis.allFinite()) fail("non-finite hinge axis");
    for (const motionopt::Geom& g : body.geoms) {
      if (!g.pos.allFinite() || !g.size.allFinite() || !g.quat.coeffs().allFinite())
        fail("non-finite geom");
    }
  }
  motionopt::BodyStates states;
  motionopt::forward_kinematics(model, motionopt::MotionParams::zeros(2, model.num_dofs()), states);
  for (const motionopt::Vec3& p : states.pos) {
    if (!p.allFinite()) fail("forward kinematics gave a non-finite position");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  motionopt::ModelSpec spec;
  try {
    spec = motionopt::parse_mjcf_string(xml, "fuzz.xml", "/nonexistent-mjcf-dir");
  } catch (const std::runtime_error&) {
    return 0;
  }
  try {
    const motionopt::Model model(spec);
    check_model(model);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  return 0;
}
