#include "optim/motion_optimization.h"

#include <optional>
#include <stdexcept>

#include "kinematics/serial_scope.h"
#include "optim/motion_objective.h"
#include "optim/motion_problem.h"
#include "optim/optimization_logger.h"

namespace motionopt {
namespace {

LossResult to_result(const MotionProblem& problem, const Evaluation& e) {
  if (!e.ok()) throw std::runtime_error("motion loss: " + e.error);
  LossResult r;
  r.total = e.losses.total();
  for (int i = 0; i < kNumLossTypes; ++i) {
    const LossType t = static_cast<LossType>(i);
    const bool defined =
        problem.kind() == ProblemKind::kTerrainContact
            ? t != LossType::kJerkSimple && (t != LossType::kPlant || problem.enabled(t))
            : (t == LossType::kRootPos || t == LossType::kRootRot || t == LossType::kJointRot ||
               t == LossType::kJerkSimple || t == LossType::kJointLimit || t == LossType::kTotal);
    if (defined) r.losses[t] = e.losses[t];
  }
  return r;
}

MotionFrames optimize(MotionProblem& problem, const MotionFrames& source,
                      const OptimizationOptions& options, OptimizationReport* report) {
  std::vector<LossType> logged;
  for (int i = 0; i < kNumLossTypes - 1; ++i) {
    const LossType t = static_cast<LossType>(i);
    const bool defined = problem.kind() == ProblemKind::kTerrainContact
                             ? t != LossType::kJerkSimple &&
                                   (t != LossType::kPlant || problem.enabled(t))
                             : problem.enabled(t);
    if (defined) logged.push_back(t);
  }
  LoggerOptions lo;
  lo.exp_name = options.exp_name;
  lo.log_file = options.log_file;
  lo.use_wandb = options.use_wandb;
  lo.print = options.print_progress;
  lo.every = options.log_every;
  lo.total_iterations = options.num_iters;
  OptimizationLogger logger(lo);

  MotionObjective objective(problem);
  std::vector<double> x;
  pack_params(problem.source().params, x);
  OptimizationReport local;
  OptimizationReport& r = report ? *report : local;
  // The first evaluation is at the source: its losses are the report's "before" (one
  // evaluation fewer; the values do not depend on whether a gradient was asked for).
  std::optional<LossValues> initial;
  if (options.optimizer == Optimizer::kLbfgs) {
    problem.set_kink_smoothing(options.lbfgs_smoothing);
    LbfgsOptions lbfgs;
    lbfgs.max_iterations = options.num_iters;
    MotionParams logged_params;
    int exact_checks = 0;  // evaluations of the exact loss for stop_at_total
    auto exact_total = [&](const double* at) {
      unpack_params(at, problem.num_frames(), problem.model().num_dofs(), logged_params);
      problem.set_kink_smoothing(0.0);
      const double total = problem.evaluate(logged_params, nullptr).losses.total();
      problem.set_kink_smoothing(options.lbfgs_smoothing);
      ++exact_checks;
      return total;
    };
    lbfgs.callback = [&](const LbfgsIterationSummary& it) {
      if (it.iteration == 0 && problem.kink_smoothing() == 0.0) initial = objective.last().losses;
      // The rounded loss lies below the exact one: stop once the exact TOTAL is there too.
      if (it.cost <= options.stop_at_total &&
          (problem.kink_smoothing() == 0.0 || exact_total(it.x) <= options.stop_at_total))
        return false;
      const bool log_due = logger.due(it.iteration);
      if (!log_due && !options.on_iteration) return true;
      // The line search may have evaluated past the accepted iterate: report the accepted one.
      LossValues losses = objective.last().losses;
      if (losses.total() != it.cost) {
        unpack_params(it.x, problem.num_frames(), problem.model().num_dofs(), logged_params);
        losses = problem.evaluate(logged_params, nullptr).losses;
      }
      if (log_due) logger.log(it.iteration, it.elapsed_seconds, losses, logged);
      return !options.on_iteration ||
             options.on_iteration(it.iteration, it.elapsed_seconds, losses);
    };
    r.lbfgs = lbfgs_minimize(objective, lbfgs, x);
    problem.set_kink_smoothing(0.0);  // the report's losses are the exact ones
    r.iterations = r.lbfgs.iterations;
    r.evaluations = r.lbfgs.evaluations + exact_checks;
    r.error = r.lbfgs.termination == LbfgsTermination::kNumericalFailure ? r.lbfgs.message
                                                                          : std::string();
  } else {
    AdamOptions adam;
    adam.max_iterations = options.num_iters;
    adam.learning_rate = options.step_size;
    adam.callback = [&](const AdamIterationSummary& it) {
      if (it.iteration == 0) initial = objective.last().losses;
      if (logger.due(it.iteration))
        logger.log(it.iteration, it.elapsed_seconds, objective.last().losses, logged);
      if (!(it.cost > options.stop_at_total)) return false;
      return !options.on_iteration ||
             options.on_iteration(it.iteration, it.elapsed_seconds, objective.last().losses);
    };
    r.adam = adam_minimize(objective, adam, x);
    r.iterations = r.adam.iterations;
    // Stopped at iterate k (a NaN, the callback, stop_at_total): k + 1 evaluations, k steps.
    r.evaluations = r.adam.termination == AdamTermination::kMaxIterations ? r.adam.iterations
                                                                           : r.adam.iterations + 1;
    r.error =
        r.adam.termination == AdamTermination::kNumericalFailure ? r.adam.message : std::string();
  }
  unpack_params(x.data(), problem.num_frames(), problem.model().num_dofs(), r.params);
  const Evaluation final_eval = problem.evaluate(r.params, nullptr);
  r.final_losses = final_eval.losses;
  r.initial_losses = initial ? *initial : problem.evaluate(problem.source().params, nullptr).losses;
  logger.finish(r.ok() ? std::string()
                       : (options.exp_name.empty() ? "" : options.exp_name + ": ") +
                             "stopped: " + r.error + "; returning the last finite iterate");
  return motion_from_params(problem.model(), r.params, source);
}

}  // namespace

LossResult motion_terrain_contact_loss(const MotionParams& target, const MotionFrames& source,
                                       const BodyPoints& body_points, const SignedDistance& terrain,
                                       const Model& char_model, const LossWeights& weights,
                                       const BodyConstraints& body_constraints,
                                       MotionParams* gradient,
                                       const ContactModelOptions& contact) {
  MotionProblem problem(char_model, source, body_points, &terrain, body_constraints, weights,
                        ProblemKind::kTerrainContact, contact);
  return to_result(problem, problem.evaluate(target, gradient));
}

LossResult motion_terrain_contact_loss_localized(
    const MotionParams& target, const MotionFrames& source, const BodyPoints& body_points,
    const SignedDistance& terrain, const Model& char_model, const LossWeights& weights,
    const BodyConstraints& body_constraints, MotionParams* gradient) {
  return motion_terrain_contact_loss(target, source, body_points, terrain, char_model, weights,
                                     body_constraints, gradient);
}

LossResult simplified_motion_loss(const MotionParams& target, const MotionFrames& source,
                                  const Model& char_model, const LossWeights& weights,
                                  MotionParams* gradient) {
  MotionProblem problem(char_model, source, {}, nullptr, {}, weights, ProblemKind::kSimplified);
  return to_result(problem, problem.evaluate(target, gradient));
}

bool runs_on_one_thread(int num_frames, const BodyPoints& body_points) {
  // Below this many body points per evaluation each parallel loop lasts a few microseconds
  // and waking a second thread for it costs more than it saves, or not, by the hour: this
  // project's VMs have fast and slow spells for the second core. With the terms in two loops
  // (optim/framed_term.h), ms per iteration at 2 threads, serial against parallel, in a fast
  // and then a slow spell: TEASER's first 8 frames (2432 points) 0.025 / 0.021, then 0.031 /
  // 0.040; SFU (15 x 304) 0.047 / 0.036, then 0.067 / 0.083; TEASER's first 30 (9120) 0.102 /
  // 0.073, then 0.121 / 0.105. (A trial of both ways in a clip's first iterations chose wrongly:
  // serial iterations right after parallel ones ran at twice their steady cost.) The results
  // do not depend on threads.
  constexpr long kSerialBelowPoints = 9000;
  long points_per_frame = 0;
  for (const auto& body : body_points) points_per_frame += static_cast<long>(body.size());
  return static_cast<long>(num_frames) * points_per_frame < kSerialBelowPoints;
}

MotionFrames motion_contact_optimization(const MotionFrames& src_motion_frames,
                                         const BodyPoints& body_points,
                                         const SignedDistance& terrain, const Model& char_model,
                                         const OptimizationOptions& options,
                                         const BodyConstraints& body_constraints,
                                         OptimizationReport* report) {
  // Opened before the problem exists, so that TBB never starts for a short clip.
  std::optional<SerialScope> serial;
  if (runs_on_one_thread(src_motion_frames.num_frames(), body_points)) serial.emplace();
  MotionProblem problem(char_model, src_motion_frames, body_points, &terrain, body_constraints,
                        options.weights, ProblemKind::kTerrainContact, options.contact);
  return optimize(problem, src_motion_frames, options, report);
}

MotionFrames simplified_motion_optimization(const MotionFrames& src_motion_frames,
                                            const Model& char_model,
                                            const OptimizationOptions& options,
                                            OptimizationReport* report) {
  MotionProblem problem(char_model, src_motion_frames, {}, nullptr, {}, options.weights,
                        ProblemKind::kSimplified);
  return optimize(problem, src_motion_frames, options, report);
}

}  // namespace motionopt
