// Speed on dense mesh-sampled bodies: one optimizer iteration (loss + gradient + Adam step) of
// the robot example (`motionopt example --robot`: 27 bodies, link meshes sampled at its
// config's density, 90 frames, sole constraints, joint limits on) on its flat heightfield and
// on the same ground as a mesh with the embree backend and with vdb (coarse far field), at 1
// and 2 threads.
//   robot_benchmark [--benchmark_filter=Heightfield]
// Counters: ms per iteration and ns per point-iteration (iteration time / (frames x points)).
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <memory>

#include "experiments/app/clip_input.h"
#include "experiments/app/config.h"
#include "experiments/app/robot_example.h"
#include "experiments/app/terrain_input.h"
#include "geometry/character_points.h"
#include "geometry/sdf_factory.h"
#include "geometry/terrain.h"
#include "kinematics/mjcf_loader.h"
#include "optim/adam.h"
#include "optim/approx_body_constraints.h"
#include "optim/motion_objective.h"
#include "optim/motion_problem.h"

namespace motionopt {
namespace {

struct RobotSetup {
  RobotExampleOutputs files;
  Config config;
  std::unique_ptr<Model> model;
  BodyPoints points;
  MotionFrames motion;
  Terrain terrain;
  std::unique_ptr<SignedDistance> sdf;
  BodyConstraints constraints;
};

RobotSetup& setup(const std::string& backend) {
  static std::map<std::string, std::unique_ptr<RobotSetup>> cache;
  auto& slot = cache[backend];
  if (slot) return *slot;
  slot = std::make_unique<RobotSetup>();
  RobotSetup& s = *slot;
  const std::string dir =
      (std::filesystem::temp_directory_path() / "motionopt_robot_benchmark").string();
  s.files = generate_robot_example(dir, 1);
  s.config = load_config(backend == "heightfield" ? s.files.config : s.files.mesh_config);
  s.model = std::make_unique<Model>(load_mjcf(s.files.character));
  s.points = sample_body_points(*s.model, s.config.char_point_samples);
  const MotionFile input = load_motion(s.files.motion, *s.model);
  s.motion = input.motion;
  s.terrain = backend == "heightfield" ? terrain_from_heightfield(*input.terrain)
                                       : load_terrain_file(s.files.mesh_terrain);
  SdfOptions o;
  o.backend = backend == "vdb-coarse" ? "vdb" : backend;
  if (backend == "vdb-coarse") o.vdb_far_field = "coarse";
  s.sdf = make_signed_distance(s.terrain, o);
  ApproxBodyConstraintOptions options;
  options.body_points = &s.points;
  options.sole_radius = s.config.body_constraint_sole_radius;
  s.constraints = compute_approx_body_constraints(s.motion, *s.model, s.terrain, options);
  return s;
}

void run(benchmark::State& state, const std::string& backend) {
  const int threads = static_cast<int>(state.range(0));
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  RobotSetup& s = setup(backend);
  MotionProblem problem(*s.model, s.motion, s.points, s.sdf.get(), s.constraints, s.config.weights);
  MotionObjective objective(problem);
  std::vector<double> x;
  pack_params(problem.source().params, x);
  AdamOptions adam;
  adam.learning_rate = s.config.step_size;
  adam.max_iterations = 1;
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) adam_minimize(objective, adam, x);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() /
      std::max<double>(1.0, static_cast<double>(state.iterations()));
  const double point_iterations =
      static_cast<double>(problem.num_frames()) * problem.num_points_per_frame();
  state.counters["frames"] = problem.num_frames();
  state.counters["points_per_frame"] = problem.num_points_per_frame();
  state.counters["threads"] = threads;
  state.counters["ms_per_iter"] = 1e3 * seconds;
  state.counters["ns_per_point_iter"] = 1e9 * seconds / point_iterations;
}

void BM_RobotIteration_Heightfield(benchmark::State& st) { run(st, "heightfield"); }
void BM_RobotIteration_MeshEmbree(benchmark::State& st) { run(st, "embree"); }
void BM_RobotIteration_MeshVdbCoarse(benchmark::State& st) { run(st, "vdb-coarse"); }
BENCHMARK(BM_RobotIteration_Heightfield)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RobotIteration_MeshVdbCoarse)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RobotIteration_MeshEmbree)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace motionopt

BENCHMARK_MAIN();
