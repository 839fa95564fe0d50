#include "optim/loss_type.h"

#include <stdexcept>

namespace motionopt {
namespace {
constexpr const char* kNames[kNumLossTypes] = {
    "ROOT_POS_LOSS",    "ROOT_ROT_LOSS",    "JOINT_ROT_LOSS", "SMOOTHNESS_LOSS",
    "PENETRATION_LOSS", "CONTACT_LOSS",     "SLIDING_LOSS",   "BODY_CONSTRAINT_LOSS",
    "JERK_LOSS",        "JERK_SIMPLE_LOSS", "JOINT_LIMIT_LOSS", "PLANT_LOSS",
    "TOTAL"};
}  // namespace

const char* loss_type_name(LossType type) {
  const int i = static_cast<int>(type);
  if (i < 0 || i >= kNumLossTypes) throw std::invalid_argument("loss_type_name: bad LossType");
  return kNames[i];
}

LossType loss_type_from_name(const std::string& name) {
  std::string known;
  for (int i = 0; i < kNumLossTypes; ++i) {
    if (name == kNames[i]) return static_cast<LossType>(i);
    known += (i ? ", " : "") + std::string(kNames[i]);
  }
  throw std::invalid_argument("loss_type_from_name: unknown loss '" + name + "'; expected one of " +
                              known);
}

}  // namespace motionopt
