#include "optim/loss_weights.h"

#include <cmath>

namespace motionopt {

LossWeights LossWeights::none() {
  LossWeights w;
  w.w_root_pos = w.w_root_rot = w.w_joint_rot = w.w_smoothness = w.w_penetration = 0.0;
  w.w_contact = w.w_sliding = w.w_body_constraints = w.w_jerk = 0.0;
  w.w_joint_limits = 0.0;
  w.w_plant = 0.0;
  return w;
}

std::string LossWeights::invalid_reason() const {
  const std::pair<const char*, double> fields[] = {{"w_root_pos", w_root_pos},
                                                   {"w_root_rot", w_root_rot},
                                                   {"w_joint_rot", w_joint_rot},
                                                   {"w_smoothness", w_smoothness},
                                                   {"w_penetration", w_penetration},
                                                   {"w_contact", w_contact},
                                                   {"w_sliding", w_sliding},
                                                   {"w_body_constraints", w_body_constraints},
                                                   {"w_jerk", w_jerk},
                                                   {"w_joint_limits", w_joint_limits},
                                                   {"max_jerk", max_jerk},
                                                   {"w_plant", w_plant}};
  for (const auto& [name, value] : fields) {
    if (!std::isfinite(value) || value < 0.0) {
      return std::string("LossWeights: ") + name + " = " + std::to_string(value) +
             ", expected a finite value >= 0";
    }
  }
  return {};
}

}  // namespace motionopt
