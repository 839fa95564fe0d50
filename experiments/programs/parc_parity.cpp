// parc_parity: our loss terms, gradients and optimization outcome against PARC's own
// numbers, for every case in <shared>/parc/cases/ and any case folder given on the command
// line (same layout: input.json, parc_opt.json, body_points.json, constraints.json,
// weights.yaml, reference.json).
//
// Two evaluation points per case, as reference.json has them: "src" (the input as source
// and target) and "opt" (PARC's optimized motion as target, the input as source). Then our
// Adam for the case's num_iters from the input, compared with PARC's result.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "experiments/programs/experiment_motions.h"
#include "experiments/programs/experiment_output.h"
#include "geometry/heightfield_sdf.h"
#include "optim/loss_type.h"
#include "optim/motion_problem.h"

namespace motionopt::experiments {
namespace {

struct Options {
  std::string out = "results/parc_parity";
  bool quick = false;
  bool no_shared = false;
  int threads = 0;
  std::vector<std::string> case_dirs;
};

double relative_difference(double ours, double parc) {
  return std::abs(ours - parc) / std::max(std::abs(parc), 1e-6);
}

RowMatrix matrix_from_json(const nlohmann::json& j) {
  const int rows = static_cast<int>(j.size());
  const int cols = rows ? static_cast<int>(j[0].size()) : 0;
  RowMatrix m(rows, cols);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) m(r, c) = j[r][c].get<double>();
  }
  return m;
}

void add_term_rows(Table& terms, const std::string& case_name, const std::string& point,
                   const LossValues& ours, const nlohmann::json& parc_losses) {
  for (const auto& [key, value] : parc_losses.items()) {
    const LossType type = loss_type_from_name(key);
    const double parc = value.get<double>();
    terms.add_row({case_name, point, key, ours[type], parc, std::abs(ours[type] - parc),
                   relative_difference(ours[type], parc)});
  }
}

void add_gradient_rows(Table& grads, const std::string& case_name, const std::string& point,
                       const MotionParams& ours, const nlohmann::json& parc_grad) {
  const std::vector<std::pair<std::string, const RowMatrix*>> blocks = {
      {"root_pos", &ours.root_pos},
      {"root_rot_expmap", &ours.root_exp_map},
      {"joint_dof", &ours.joint_dof}};
  for (const auto& [key, mine] : blocks) {
    const RowMatrix parc = matrix_from_json(parc_grad.at(key));
    if (parc.rows() != mine->rows() || parc.cols() != mine->cols()) {
      throw std::runtime_error(case_name + ": reference gradient " + key + " is " +
                               std::to_string(parc.rows()) + " x " + std::to_string(parc.cols()) +
                               ", ours " + std::to_string(mine->rows()) + " x " +
                               std::to_string(mine->cols()));
    }
    const double diff = (*mine - parc).norm();
    grads.add_row({case_name, point, key, mine->norm(), parc.norm(), diff,
                   diff / std::max(parc.norm(), 1e-12), (*mine - parc).cwiseAbs().maxCoeff()});
  }
}

int run(const Options& o) {
  ThreadLimit limit(o.threads);
  std::vector<std::string> dirs = o.no_shared ? std::vector<std::string>{} : shared_case_dirs();
  dirs.insert(dirs.end(), o.case_dirs.begin(), o.case_dirs.end());
  if (dirs.empty()) throw std::runtime_error("no case folders (none in the shared data, none given)");

  Table terms{"terms", "Loss terms: ours against PARC (unweighted; TOTAL weighted)", {}};
  terms.columns = {"case", "point", "term", "ours", "parc", "abs_diff", "rel_diff"};
  Table grads{"gradients", "Gradient of TOTAL per parameter block: ours against PARC", {}};
  grads.columns = {"case", "point", "block", "norm_ours", "norm_parc", "diff_norm", "rel_diff",
                   "max_abs_diff"};
  Table outcome{"outcome", "After each case's num_iters of Adam from the input", {}};
  outcome.columns = {"case",           "frames",          "points_per_frame", "iters",
                     "step_size",      "total_start",     "total_ours",       "total_parc",
                     "penetration_ours", "penetration_parc", "root_pos_max_diff_m",
                     "joint_dof_rms_diff_rad", "sec_per_iter_ours", "sec_per_iter_parc"};
  outcome.timing_columns = {"sec_per_iter_ours"};

  const Model model = load_humanoid();
  nlohmann::json config = {{"quick", o.quick}, {"threads", o.threads},
                           {"cases", nlohmann::json::array()}};
  for (const auto& dir : dirs) {
    const ParcCase c = load_parc_case(dir, model);
    config["cases"].push_back({{"name", c.name}, {"num_iters", c.num_iters},
                               {"step_size", c.step_size}});
    std::cerr << "[parc_parity] " << c.name << ": " << c.input.num_frames() << " frames\n";
    // PARC's cases are heightfields: the exact heightfield SDF is PARC's own definition.
    const HeightfieldSignedDistance sdf(c.heightfield);
    MotionProblem problem(model, c.input, c.body_points, &sdf, c.constraints, c.weights);

    MotionParams grad;
    const Evaluation src = problem.evaluate(params_from_motion(model, c.input), &grad);
    if (!src.ok()) throw std::runtime_error(c.name + ": evaluation at src failed: " + src.error);
    add_term_rows(terms, c.name, "src", src.losses, c.reference.at("losses_src"));
    add_gradient_rows(grads, c.name, "src", grad, c.reference.at("grad_src"));

    const MotionParams parc_params = params_from_motion(model, c.parc_opt);
    const Evaluation opt = problem.evaluate(parc_params, &grad);
    if (!opt.ok()) throw std::runtime_error(c.name + ": evaluation at opt failed: " + opt.error);
    add_term_rows(terms, c.name, "opt", opt.losses, c.reference.at("losses_opt"));
    add_gradient_rows(grads, c.name, "opt", grad, c.reference.at("grad_opt"));

    const OptimizationResult r = optimize(problem, c.input, c.num_iters, c.step_size);
    if (!r.error.empty()) throw std::runtime_error(c.name + ": optimization: " + r.error);
    const double root_diff = (r.params.root_pos - parc_params.root_pos).rowwise().norm().maxCoeff();
    const double dof_rms =
        std::sqrt((r.params.joint_dof - parc_params.joint_dof).squaredNorm() /
                  std::max<Eigen::Index>(1, parc_params.joint_dof.size()));
    const auto& lo = c.reference.at("losses_opt");
    outcome.add_row({c.name, std::int64_t{c.input.num_frames()},
                     std::int64_t{problem.num_points_per_frame()}, std::int64_t{r.iterations},
                     c.step_size, r.initial.total(), r.final.total(),
                     lo.at("TOTAL").get<double>(), r.final[LossType::kPenetration],
                     lo.at("PENETRATION_LOSS").get<double>(), root_diff, dof_rms,
                     r.seconds / std::max(1, r.iterations),
                     c.reference.at("sec_per_iter").get<double>()});
  }
  const std::string notes =
      "rel_diff = |ours - parc| / max(|parc|, 1e-6) for terms; |g_ours - g_parc| / |g_parc| "
      "(Frobenius) for gradient blocks. PARC computes in float32, so ~1e-5..1e-4 relative "
      "is agreement. sec_per_iter_parc: PARC (PyTorch) on 2 CPU threads, from reference.json.";
  write_results(o.out, "parc_parity", config, {terms, grads, outcome}, notes);
  std::cout << terms.to_markdown() << "\n" << grads.to_markdown() << "\n"
            << outcome.to_markdown();
  return 0;
}

}  // namespace
}  // namespace motionopt::experiments

int main(int argc, char** argv) {
  motionopt::experiments::Options o;
  CLI::App app{"Our losses, gradients and optimization outcome against PARC's reference cases."};
  app.add_option("--out", o.out, "output folder");
  app.add_flag("--quick", o.quick, "accepted for run_all.sh; the cases are small already");
  app.add_option("--threads", o.threads, "TBB threads (0: all)");
  app.add_flag("--no-shared-cases", o.no_shared, "only the case folders given");
  app.add_option("cases", o.case_dirs, "more case folders in the PARC case layout");
  CLI11_PARSE(app, argc, argv);
  return motionopt::experiments::run_reporting_errors(
      "parc_parity", [&] { return motionopt::experiments::run(o); });
}
