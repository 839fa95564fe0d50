// FK and its VJP on 1000 frames of PARC's humanoid, single thread.
// Counter per_body_frame: CPU time per body per frame.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <random>

#include "kinematics/forward_kinematics.h"
#include "kinematics/mjcf_loader.h"

namespace motionopt {
namespace {

constexpr int kFrames = 1000;

struct Setup {
  Model model = load_mjcf(std::string(MOTIONOPT_SHARED_DIR) + "/parc/humanoid.xml");
  MotionParams params;
  BodyStates states;
  BodyAdjoints adjoints;
  MotionParams grad;

  Setup() {
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    params = MotionParams::zeros(kFrames, model.num_dofs());
    for (int t = 0; t < kFrames; ++t) {
      for (int k = 0; k < 3; ++k) {
        params.root_pos(t, k) = u(rng);
        params.root_exp_map(t, k) = u(rng);
      }
      for (int d = 0; d < model.num_dofs(); ++d) params.joint_dof(t, d) = u(rng);
    }
    forward_kinematics(model, params, states);
    adjoints.resize_and_zero(kFrames, model.num_bodies());
    for (size_t i = 0; i < adjoints.pos.size(); ++i) {
      adjoints.pos[i] = Vec3(u(rng), u(rng), u(rng));
      adjoints.rot[i] = Vec3(u(rng), u(rng), u(rng));
    }
  }
};

void set_counters(benchmark::State& state, const Setup& s) {
  const double body_frames = static_cast<double>(kFrames) * s.model.num_bodies();
  // CPU seconds per body per frame (printed with an SI prefix, e.g. 29n = 29 ns).
  state.counters["per_body_frame"] = benchmark::Counter(
      body_frames, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_ForwardKinematics(benchmark::State& state) {
  tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
  Setup s;
  for (auto _ : state) {
    forward_kinematics(s.model, s.params, s.states);
    benchmark::DoNotOptimize(s.states.pos.data());
  }
  set_counters(state, s);
}
BENCHMARK(BM_ForwardKinematics)->Unit(benchmark::kMicrosecond);

void BM_ForwardKinematicsVjp(benchmark::State& state) {
  tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
  Setup s;
  for (auto _ : state) {
    forward_kinematics_vjp(s.model, s.params, s.states, s.adjoints, s.grad);
    benchmark::DoNotOptimize(s.grad.joint_dof.data());
  }
  set_counters(state, s);
}
BENCHMARK(BM_ForwardKinematicsVjp)->Unit(benchmark::kMicrosecond);

// As the optimizer calls it: one workspace kept across iterations (no allocation per call).
void BM_ForwardKinematicsVjpWorkspace(benchmark::State& state) {
  tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
  Setup s;
  KinematicsWorkspace workspace;
  for (auto _ : state) {
    forward_kinematics_vjp(s.model, s.params, s.states, s.adjoints, s.grad, workspace);
    benchmark::DoNotOptimize(s.grad.joint_dof.data());
  }
  set_counters(state, s);
}
BENCHMARK(BM_ForwardKinematicsVjpWorkspace)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace motionopt

BENCHMARK_MAIN();
