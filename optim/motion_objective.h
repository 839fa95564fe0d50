// MotionProblem as a FirstOrderFunction of the flat vector x = [root_pos (T*3),
// root_exp_map (T*3), joint_dof (T*D)], row-major per block, for Adam.
#pragma once

#include <vector>

#include "optim/first_order_function.h"
#include "optim/motion_problem.h"

namespace motionopt {

void pack_params(const MotionParams& params, std::vector<double>& x);
// `x` must hold T * (6 + D) values; `params` is resized to T frames, D dofs.
void unpack_params(const double* x, int num_frames, int num_dofs, MotionParams& params);

class MotionObjective : public FirstOrderFunction {
 public:
  explicit MotionObjective(MotionProblem& problem);
  int num_parameters() const override;
  bool evaluate(const double* x, double* cost, double* gradient, std::string* error) override;
  // The terms of the last evaluation.
  const Evaluation& last() const { return last_; }

 private:
  MotionProblem& problem_;
  MotionParams params_, gradient_;
  Evaluation last_;
};

}  // namespace motionopt
