#include "optim/motion_objective.h"

#include <algorithm>

namespace motionopt {

void pack_params(const MotionParams& p, std::vector<double>& x) {
  const size_t a = p.root_pos.size(), b = p.root_exp_map.size(), c = p.joint_dof.size();
  x.resize(a + b + c);
  std::copy_n(p.root_pos.data(), a, x.data());
  std::copy_n(p.root_exp_map.data(), b, x.data() + a);
  std::copy_n(p.joint_dof.data(), c, x.data() + a + b);
}

void unpack_params(const double* x, int T, int D, MotionParams& p) {
  if (p.num_frames() != T || p.joint_dof.cols() != D) p = MotionParams::zeros(T, D);
  std::copy_n(x, 3 * T, p.root_pos.data());
  std::copy_n(x + 3 * T, 3 * T, p.root_exp_map.data());
  std::copy_n(x + 6 * T, static_cast<size_t>(D) * T, p.joint_dof.data());
}

MotionObjective::MotionObjective(MotionProblem& problem) : problem_(problem) {}

int MotionObjective::num_parameters() const {
  return problem_.num_frames() * (6 + problem_.model().num_dofs());
}

bool MotionObjective::evaluate(const double* x, double* cost, double* gradient,
                               std::string* error) {
  const int T = problem_.num_frames(), D = problem_.model().num_dofs();
  unpack_params(x, T, D, params_);
  last_ = problem_.evaluate(params_, gradient ? &gradient_ : nullptr);
  *cost = last_.losses.total();
  if (gradient) {
    std::copy_n(gradient_.root_pos.data(), 3 * T, gradient);
    std::copy_n(gradient_.root_exp_map.data(), 3 * T, gradient + 3 * T);
    std::copy_n(gradient_.joint_dof.data(), static_cast<size_t>(D) * T, gradient + 6 * T);
  }
  if (!last_.ok() && error) *error = last_.error;
  return last_.ok();
}

}  // namespace motionopt
