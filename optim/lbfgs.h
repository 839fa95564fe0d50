// Limited-memory BFGS (Nocedal and Wright, algorithm 7.4) with a weak Wolfe line search by
// bracketing and bisection (Lewis and Overton, "Nonsmooth optimization via quasi-Newton
// methods", 2013). Knows nothing of kinematics: it minimises a FirstOrderFunction.
//
// Why not Ceres' GradientProblemSolver: its line search asks for the strong Wolfe conditions
// and interpolates the slope, which PARC's loss defeats at its kinks (min over body points,
// clamps, hinges): on TEASER its L-BFGS stalled at a TOTAL of 77 to 81 with its defaults
// (memory 5 to 40); its best variant tried (no eigenvalue scaling, memory 40) reached 74.58
// after 2315 evaluations, against PARC's 74.05 after 200 Adam steps. The weak conditions hold
// just past a kink. A curvature pair with s'y <= 0 is skipped; a direction that does not
// descend, or a failed line search, restarts from the scaled steepest descent (the diagonal
// scaling is kept: it is the memory that survives a restart). A failed evaluation (NaN/Inf)
// stops the run at once with the function's error, as Adam does; x is then the last accepted
// iterate.
//
// Why a scalar H0 = (s'y / y'y) I stalled on TEASER (74.85 after 3872 evaluations): the term
// that stayed high was JERK (13.6 against Adam's 9.9), and the joints barely moved (rms move
// 0.0096 rad against Adam's 0.027): their gradients are 8x smaller than the root's, so one
// scalar steps them 8x too short. One Barzilai-Borwein factor per block or per dof column
// reached 1.01 x PARC in 459 to 668 evaluations; Adam's per-coordinate gradient rms as H0's
// diagonal (LbfgsScaling::kGradientRms) in 94, and PARC's TOTAL in 122 (1 / rms^0.75: 173,
// 1 / rms^1.25: 155). Smoothing the kinks with the scalar H0 (JERK's hinge, PENETRATION's
// and CONTACT's clamps, 3 widths of continuation then the exact loss) never reached 1.01 x
// PARC in 1650 to 2350 evaluations (75.3 to 76.8 at the end). With Adam's diagonal, rounding
// them (OptimizationOptions::lbfgs_smoothing, optim/soft_hinge.h) took TEASER to PARC's TOTAL
// in 66 evaluations instead of 127.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "optim/first_order_function.h"

namespace motionopt {

struct LbfgsIterationSummary {
  int iteration = 0;    // 0 = the start point, then one per accepted step
  int evaluations = 0;  // calls of f so far (line-search trials included)
  double cost = 0.0;    // f at the accepted iterate
  double gradient_norm = 0.0;
  double elapsed_seconds = 0.0;
  const double* x = nullptr;  // the accepted iterate, valid during the callback
};

enum class LbfgsTermination {
  kConverged,          // a tolerance was met
  kMaxIterations,      // max_iterations steps taken
  kNumericalFailure,   // f failed (message names why)
  kLineSearchFailure,  // no step along any direction decreased f enough
  kUserStop,           // the callback returned false
};

// The initial inverse Hessian H0 of each direction, times the Barzilai-Borwein factor of the
// newest curvature pair.
enum class LbfgsScaling {
  kScalar,       // H0 = gamma I (Nocedal and Wright 7.20)
  kGradientRms,  // H0 = gamma diag(1 / rms of each coordinate's gradient), Adam's diagonal
};

struct LbfgsOptions {
  int max_iterations = 200;  // accepted steps; each costs one or more evaluations
  int memory = 20;           // curvature pairs kept
  // Largest coordinate move of a step before any curvature is known (the first, and after a
  // restart); 10 of PARC's Adam steps.
  double initial_step = 0.01;
  // kGradientRms: PARC's variables mix metres and radians and their gradients differ by 10x
  // per block and more per coordinate; a scalar H0 left the joints nearly still on TEASER.
  LbfgsScaling scaling = LbfgsScaling::kGradientRms;
  // The rms is a running mean over accepted iterates with this decay. Measured to PARC's
  // TOTAL: 0.99 took 122 evaluations on TEASER, 32 on SFU; Adam's beta2 0.999 took 140, 35.
  double scaling_decay = 0.99;
  // Stop when |f_k - f_{k+1}| < function_tolerance * f_k, or the max-norm of the gradient is
  // below gradient_tolerance, or the step is below parameter_tolerance * (|x| + tol).
  double function_tolerance = 1e-12;
  double gradient_tolerance = 1e-12;
  double parameter_tolerance = 1e-14;
  // Called at the start point and after every accepted step; return false to stop.
  std::function<bool(const LbfgsIterationSummary&)> callback;

  // Empty when valid, else what is wrong (field, value, what was expected).
  std::string invalid_reason() const;
};

struct LbfgsSummary {
  LbfgsTermination termination = LbfgsTermination::kMaxIterations;
  int iterations = 0;   // accepted steps
  int evaluations = 0;  // calls of f
  double initial_cost = 0.0;
  double last_cost = 0.0;  // f at the returned x
  double total_seconds = 0.0;
  std::string message;  // why it stopped (the evaluation error on failure)
  std::string brief_report() const;
};

// Minimises f from x (num_parameters doubles), updating x in place to the last accepted
// iterate. Throws std::invalid_argument when the options are invalid or x has the wrong size.
LbfgsSummary lbfgs_minimize(FirstOrderFunction& f, const LbfgsOptions& options,
                            std::vector<double>& x);

}  // namespace motionopt
