#include "optim/motion_optimization.h"

#include <stdexcept>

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
            ? t != LossType::kJerkSimple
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
    const bool defined = problem.kind() == ProblemKind::kTerrainContact ? t != LossType::kJerkSimple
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
  AdamOptions adam;
  adam.max_iterations = options.num_iters;
  adam.learning_rate = options.step_size;
  adam.callback = [&](const AdamIterationSummary& it) {
    if (logger.due(it.iteration))
      logger.log(it.iteration, it.elapsed_seconds, objective.last().losses, logged);
    return !options.on_iteration ||
           options.on_iteration(it.iteration, it.elapsed_seconds, objective.last().losses);
  };
  std::vector<double> x;
  pack_params(problem.source().params, x);
  OptimizationReport local;
  OptimizationReport& r = report ? *report : local;
  r.adam = adam_minimize(objective, adam, x);
  unpack_params(x.data(), problem.num_frames(), problem.model().num_dofs(), r.params);
  const Evaluation final_eval = problem.evaluate(r.params, nullptr);
  r.final_losses = final_eval.losses;
  r.initial_losses = problem.evaluate(problem.source().params, nullptr).losses;
  r.error =
      r.adam.termination == AdamTermination::kNumericalFailure ? r.adam.message : std::string();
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
                                       MotionParams* gradient) {
  MotionProblem problem(char_model, source, body_points, &terrain, body_constraints, weights);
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

MotionFrames motion_contact_optimization(const MotionFrames& src_motion_frames,
                                         const BodyPoints& body_points,
                                         const SignedDistance& terrain, const Model& char_model,
                                         const OptimizationOptions& options,
                                         const BodyConstraints& body_constraints,
                                         OptimizationReport* report) {
  MotionProblem problem(char_model, src_motion_frames, body_points, &terrain, body_constraints,
                        options.weights);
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
