// Speed of one optimizer iteration (loss + gradient + Adam step) on PARC's TEASER case and
// on longer motions made by playing it back and forth; per-stage times; peak RSS.
//   optimizer_benchmark --benchmark_filter=Teaser
// PARC (PyTorch, 2 threads): ~0.17 s/iter for TEASER (58 frames x 304 points), ~3 s/iter for
// 254 frames.
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <tbb/global_control.h>

#include <memory>

#include "geometry/heightfield_sdf.h"
#include "geometry/sdf_factory.h"
#include "geometry/terrain.h"
#include "optim/adam.h"
#include "optim/approx_body_constraints.h"
#include "optim/motion_objective.h"
#include "optim/motion_problem.h"
#include "optim_test_support.h"

namespace motionopt {
namespace {

// The input played forward, backward, forward... to `frames` frames (continuous motion).
MotionFrames ping_pong(const MotionFrames& m, int frames) {
  MotionFrames out = m;
  out.root_pos.clear();
  out.root_rot.clear();
  out.joint_rot.clear();
  out.contacts.clear();
  const int T = m.num_frames();
  for (int k = 0; k < frames; ++k) {
    const int period = 2 * (T - 1);
    const int r = k % period;
    const int t = r < T ? r : period - r;
    out.root_pos.push_back(m.root_pos[t]);
    out.root_rot.push_back(m.root_rot[t]);
    out.joint_rot.push_back(m.joint_rot[t]);
    if (!m.contacts.empty()) out.contacts.push_back(m.contacts[t]);
  }
  return out;
}

struct Setup {
  testing::ParcCase c;
  Terrain terrain;
  std::unique_ptr<SignedDistance> sdf;
  MotionFrames motion;
  BodyConstraints constraints;
};

Setup& setup(int frames, const std::string& backend) {
  static std::map<std::pair<int, std::string>, std::unique_ptr<Setup>> cache;
  auto& slot = cache[{frames, backend}];
  if (!slot) {
    slot = std::make_unique<Setup>(Setup{testing::load_parc_case("teaser"), {}, nullptr, {}, {}});
    Setup& s = *slot;
    s.terrain = terrain_from_heightfield(s.c.heightfield);
    SdfOptions o;
    o.backend = backend;
    o.voxel_size = 0.05;
    o.exterior_band = 0.5;
    o.interior_band = 0.3;
    s.sdf = make_signed_distance(s.terrain, o);
    if (frames == s.c.input.num_frames()) {
      s.motion = s.c.input;
      s.constraints = s.c.constraints;
    } else {
      s.motion = ping_pong(s.c.input, frames);
      s.constraints = compute_approx_body_constraints(s.motion, s.c.model, s.terrain);
    }
  }
  return *slot;
}

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

// Adam iterations exactly as motion_contact_optimization runs them; per-stage times as
// counters (milliseconds per iteration, from 200 profiled iterations after the timed ones).
// state.range(0) = TBB threads. With 1 thread, stages are timed with the thread's CPU clock
// (robust to other load on the machine); with more, with the wall clock.
void run_iterations(benchmark::State& state, int frames, const std::string& backend) {
  const int threads = static_cast<int>(state.range(0));
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  Setup& s = setup(frames, backend);
  MotionProblem problem(s.c.model, s.motion, s.c.body_points, s.sdf.get(), s.constraints,
                        s.c.weights);
  MotionObjective objective(problem);
  std::vector<double> x;
  pack_params(problem.source().params, x);
  AdamOptions adam;
  adam.learning_rate = s.c.yaml.at("step_size");
  adam.max_iterations = 1;
  for (auto _ : state) {
    adam_minimize(objective, adam, x);  // one evaluation + one step
  }
  // Stage times from further iterations: profiling reads a clock around every stage (a
  // system call for the thread CPU clock) and keeps forward kinematics out of the culling
  // pass to time it, so it stays out of the timed loop above.
  problem.set_profiling(true, threads == 1);
  for (int k = 0; k < 200; ++k) adam_minimize(objective, adam, x);
  const EvaluationProfile& p = problem.profile();
  const double n = std::max(1, p.evaluations);
  state.counters["frames"] = frames;
  state.counters["threads"] = threads;
  state.counters["queried"] = static_cast<double>(problem.last_query_count());
  state.counters["points"] = static_cast<double>(frames) * problem.num_points_per_frame();
  state.counters["ms_fk"] = 1e3 * p.forward_kinematics / n;
  state.counters["ms_points"] = 1e3 * p.world_points / n;
  state.counters["ms_sdf"] = 1e3 * p.sdf_query / n;
  state.counters["ms_sdf_culling"] = 1e3 * p.query_culling / n;
  state.counters["ms_point_adj"] = 1e3 * p.point_adjoints / n;
  state.counters["ms_vjp"] = 1e3 * p.fk_vjp / n;
  for (int i = 0; i < kNumLossTypes - 1; ++i) {
    if (!problem.enabled(static_cast<LossType>(i))) continue;
    std::string name = loss_type_name(static_cast<LossType>(i));
    name = "ms_" + name.substr(0, name.size() - 5);
    state.counters[name] = 1e3 * p.terms[i] / n;
  }
  state.counters["peak_rss_MB"] = peak_rss_mb();
  state.counters["sdf_MB"] = s.sdf->memory_bytes() / 1048576.0;
}

void BM_TeaserIteration_Heightfield(benchmark::State& st) { run_iterations(st, 58, "heightfield"); }
void BM_Frames254Iteration_Heightfield(benchmark::State& st) {
  run_iterations(st, 254, "heightfield");
}
void BM_TeaserIteration_Vdb(benchmark::State& st) { run_iterations(st, 58, "vdb"); }
void BM_Frames254Iteration_Vdb(benchmark::State& st) { run_iterations(st, 254, "vdb"); }
void BM_Frames10000Iteration_Heightfield(benchmark::State& st) {
  run_iterations(st, 10000, "heightfield");
}
// The SDF alone on TEASER's world points (single call, all points), with and without
// warm-start hints: process CPU time, so other load on the machine matters less.
void BM_TeaserSdfQuery(benchmark::State& state) {
  Setup& s = setup(58, "heightfield");
  MotionProblem problem(s.c.model, s.motion, s.c.body_points, s.sdf.get(), s.constraints,
                        s.c.weights);
  problem.set_distance_bound(nullptr);
  problem.evaluate(problem.source().params, nullptr);
  const std::vector<Vec3> pts = problem.world_points().pos;
  std::vector<double> phi(pts.size());
  std::vector<Vec3> grad(pts.size());
  std::vector<int> hints(pts.size(), -1);
  const auto& hf = dynamic_cast<const HeightfieldSignedDistance&>(*s.sdf);
  for (auto _ : state) {
    if (state.range(0))
      hf.query_with_hints(pts.data(), pts.size(), phi.data(), grad.data(), hints.data());
    else
      hf.query(pts.data(), pts.size(), phi.data(), grad.data());
  }
  state.counters["ns_per_point_cpu"] = benchmark::Counter(
      static_cast<double>(pts.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_TeaserSdfQuery)
    ->Arg(0)
    ->Arg(1)
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMicrosecond);

BENCHMARK(BM_TeaserIteration_Heightfield)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();
BENCHMARK(BM_Frames254Iteration_Heightfield)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();
BENCHMARK(BM_TeaserIteration_Vdb)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();
BENCHMARK(BM_Frames254Iteration_Vdb)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();
BENCHMARK(BM_Frames10000Iteration_Heightfield)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Iterations(10);

}  // namespace
}  // namespace motionopt

BENCHMARK_MAIN();
