// PARC's loss names (LossType) and a fixed-size record of one evaluation's terms.
#pragma once

#include <array>
#include <map>
#include <string>

namespace motionopt {

// Same order and names as PARC's LossType (ROOT_POS_LOSS = 0 ... JERK_LOSS = 8), then ours:
// kJerkSimple (simplified optimization's squared jerk), kJointLimit (hinge ranges,
// joint_limit_term.h), kPlant (contact_model: plant, plant_term.h) and kTotal (the weighted
// sum).
enum class LossType {
  kRootPos = 0,
  kRootRot,
  kJointRot,
  kSmoothness,
  kPenetration,
  kContact,
  kSliding,
  kBodyConstraint,
  kJerk,
  kJerkSimple,
  kJointLimit,
  kPlant,
  kTotal,
};
inline constexpr int kNumLossTypes = 13;

// "ROOT_POS_LOSS", ..., "JERK_LOSS", "JERK_SIMPLE_LOSS", "JOINT_LIMIT_LOSS", "PLANT_LOSS",
// "TOTAL".
const char* loss_type_name(LossType type);
// Inverse of loss_type_name; throws std::invalid_argument listing the known names.
LossType loss_type_from_name(const std::string& name);

// Unweighted value of every term plus the weighted TOTAL of one evaluation.
struct LossValues {
  std::array<double, kNumLossTypes> values{};
  double& operator[](LossType t) { return values[static_cast<int>(t)]; }
  double operator[](LossType t) const { return values[static_cast<int>(t)]; }
  double total() const { return (*this)[LossType::kTotal]; }
};

// PARC-style map (terms that the problem computes, plus TOTAL).
using LossMap = std::map<LossType, double>;

}  // namespace motionopt
