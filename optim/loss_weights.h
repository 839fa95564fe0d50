// Term weights under PARC's keys (weights.yaml / motion_contact_optimization arguments).
#pragma once

#include <string>

namespace motionopt {

struct LossWeights {
  // Defaults: the values of PARC's cases (weights.yaml).
  double w_root_pos = 1.0;
  double w_root_rot = 10.0;
  double w_joint_rot = 1.0;
  double w_smoothness = 10.0;
  double w_penetration = 100.0;
  double w_contact = 100.0;   // 0 skips CONTACT entirely (PARC)
  double w_sliding = 1000.0;  // 0 skips SLIDING entirely (PARC)
  double w_body_constraints = 500.0;
  double w_jerk = 1.0;
  double w_joint_limits = 0.0;  // ours (JOINT_LIMIT); 0 keeps PARC's totals
  double max_jerk = 1000.0;  // J in m/s^3; threshold J * dt^3
  double w_plant = 1000.0;   // PLANT, read only with contact_model: plant

  // All term weights zero (handy to switch on one term).
  static LossWeights none();
  // Empty when valid, else why not (negative or non-finite values, named).
  std::string invalid_reason() const;
};

}  // namespace motionopt
