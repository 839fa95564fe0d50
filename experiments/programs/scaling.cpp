// scaling: seconds per optimizer iteration (one evaluation with gradient plus the Adam step)
// against motion length, points per body, terrain size and threads, per SDF backend; peak
// memory; and power-law fits of how the cost grows.
//
// Motion: PARC's sfu case played forward and backward to the wanted length (the cost of an
// iteration does not depend on what the motion does, only on where its points are).
// Terrains: the sfu case's heightfield for the frame and point sweeps; flat ground with
// boxes (heightfields) and bumpy closed meshes for the terrain-size sweep, the motion
// walking in their middle. On the meshes vdb runs twice: with its exact far field (Embree)
// and as "vdb-coarse", a coarse second level set in between (SdfOptions::vdb_far_field).
#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "experiments/programs/experiment_motions.h"
#include "experiments/programs/experiment_output.h"
#include "experiments/programs/experiment_terrains.h"
#include "geometry/character_points.h"
#include "geometry/procedural_terrain.h"
#include "geometry/sdf_factory.h"
#include "optim/motion_problem.h"

namespace motionopt::experiments {
namespace {

struct Options {
  std::string out = "results/scaling";
  bool quick = false;
  double min_seconds = 0.0;
  double vdb_voxel = 0.0;
  double vdb_far_band = 0.0;  // vdb-coarse: vdb_far_exterior_band; 0: the library's default
  std::vector<int> threads = {1, 2};
  std::vector<std::string> sweeps = {"frames", "points", "terrain_size"};
  std::vector<int> mesh_triangles;  // empty: the sweep's default sizes
};

struct Measurement {
  double sec_per_iter = 0.0;
  double total = 0.0;  // TOTAL at the start (deterministic; shows thread independence)
  int iterations = 0;
  double rss_mib = 0.0;
};

// Iterations until min_seconds have passed (at least 2, after one warm-up evaluation).
Measurement time_iterations(MotionProblem& problem, const MotionFrames& motion,
                            double min_seconds, int threads) {
  ThreadLimit limit(threads);
  Measurement m;
  MotionParams grad;
  const MotionParams start = params_from_motion(problem.model(), motion);
  const Evaluation first = problem.evaluate(start, &grad);  // warm-up: buffers, caches
  if (!first.ok()) throw std::runtime_error("evaluation failed: " + first.error);
  m.total = first.losses.total();
  int iters = 2;
  double seconds = 0.0;
  for (;;) {
    const OptimizationResult r = optimize(problem, motion, iters, 1e-3);
    if (!r.error.empty()) throw std::runtime_error("optimization failed: " + r.error);
    seconds = r.seconds;
    if (seconds >= min_seconds || iters >= 1000) break;
    iters = std::min(1000, std::max(iters * 2, static_cast<int>(iters * min_seconds /
                                                                 std::max(seconds, 1e-6))));
  }
  m.iterations = iters;
  m.sec_per_iter = seconds / iters;
  m.rss_mib = current_rss_mib();
  return m;
}

std::unique_ptr<SignedDistance> make_backend(const Terrain& terrain, const std::string& backend,
                                             double voxel, double far_band, double* build_s) {
  SdfOptions options = backend_options(backend, voxel);
  if (far_band > 0) options.vdb_far_exterior_band = far_band;
  Stopwatch clock;
  auto sdf = make_signed_distance(terrain, options);
  *build_s = clock.seconds();
  return sdf;
}

// PARC's sampling with about `factor` times the points: more circle points on capsules,
// more rows on boxes, subdivided spheres from factor 4 on.
BodyPoints denser_body_points(const Model& model, int factor) {
  PointSamplingOptions o;
  o.capsule_num_circle_points *= factor;
  o.box_dim_y *= factor;
  if (factor >= 4) o.sphere_num_subdivisions = 1;
  return sample_body_points(model, o);
}

// Heights of the motion's lowest foot point so it can be put on a surface at z.
double lowest_point(const Model& model, const BodyPoints& points, const MotionFrames& motion) {
  BodyStates states;
  forward_kinematics(model, motion, states);
  double lo = 1e300;
  for (int t = 0; t < motion.num_frames(); ++t) {
    for (int b = 0; b < model.num_bodies(); ++b) {
      for (const auto& q : points[b]) {
        lo = std::min(lo, (states.rotation(t, b) * q + states.position(t, b)).z());
      }
    }
  }
  return lo;
}

int run(const Options& o) {
  const double min_seconds = o.min_seconds > 0 ? o.min_seconds : (o.quick ? 0.02 : 0.5);
  const double voxel = o.vdb_voxel > 0 ? o.vdb_voxel : (o.quick ? 0.1 : 0.05);
  const double far_band = o.vdb_far_band > 0
                              ? o.vdb_far_band
                              : backend_options("vdb-coarse", voxel).vdb_far_exterior_band;
  const Model model = load_humanoid();
  const BodyPoints points = humanoid_body_points();
  const ParcCase sfu = load_parc_case(shared_dir() + "/parc/cases/sfu", model);
  const LossWeights weights = sfu.weights;
  const BodyConstraints no_constraints;

  const std::vector<int> frame_counts =
      o.quick ? std::vector<int>{100, 400} : std::vector<int>{100, 300, 1000, 3000, 10000};
  const std::vector<int> densities = o.quick ? std::vector<int>{1, 2} : std::vector<int>{1, 2, 4, 8};
  const std::vector<int> hf_sizes =
      o.quick ? std::vector<int>{50, 200} : std::vector<int>{50, 100, 200, 500, 1000, 2000};
  const std::vector<int> mesh_sizes =
      !o.mesh_triangles.empty() ? o.mesh_triangles
      : o.quick                 ? std::vector<int>{10000, 100000}
                                : std::vector<int>{10000, 100000, 1000000, 2000000};
  auto runs = [&](const std::string& sweep) {
    return std::find(o.sweeps.begin(), o.sweeps.end(), sweep) != o.sweeps.end();
  };
  const int fixed_frames = o.quick ? 100 : 300;
  // mesh-exact (CGAL) costs microseconds per point: only the shorter motions.
  const int mesh_exact_max_frames = o.quick ? 100 : 1000;

  nlohmann::json config = {{"quick", o.quick},           {"min_seconds", min_seconds},
                           {"vdb_voxel_size", voxel},     {"vdb_far_exterior_band", far_band},
                           {"threads", o.threads},
                           {"frames", frame_counts},      {"point_factors", densities},
                           {"heightfield_sizes", hf_sizes}, {"mesh_triangles", mesh_sizes},
                           {"fixed_frames", fixed_frames}, {"sweeps", o.sweeps},
                           {"motion", "parc/cases/sfu ping-pong"},
                           {"weights", "parc/cases/sfu/weights.yaml, no body constraints"}};

  Table frames_table{"frames", "Seconds per iteration versus frames (sfu heightfield terrain)",
                     {"backend", "frames", "points_per_frame", "threads", "total_start",
                      "sec_per_iter", "ns_per_point", "iterations", "rss_mib"},
                     {"sec_per_iter", "ns_per_point", "iterations", "rss_mib"}};
  Table points_table{"points", "Seconds per iteration versus points per body (PARC sampling, denser)",
                     {"backend", "frames", "point_factor", "points_per_frame", "threads",
                      "total_start", "sec_per_iter", "ns_per_point", "iterations"},
                     {"sec_per_iter", "ns_per_point", "iterations"}};
  Table terrain_table{"terrain_size", "Seconds per iteration versus terrain size",
                      {"terrain", "backend", "terrain_size", "size_unit", "frames", "threads",
                       "total_start", "build_s", "memory_mib", "sec_per_iter", "ns_per_point",
                       "rss_mib"},
                      {"build_s", "sec_per_iter", "ns_per_point", "rss_mib"}};
  Table fits{"fits", "Power-law fits: sec_per_iter ~ size^exponent", {"sweep", "backend",
             "threads", "exponent", "points"}, {"exponent"}};

  // Frames and threads, every backend on PARC's sfu terrain.
  const Terrain sfu_terrain = heightfield_terrain(sfu.heightfield, sfu.dir + "/input.json");
  const std::vector<std::pair<std::string, double>> backends = {
      {"heightfield", 0.0}, {"vdb", voxel}, {"embree", 0.0}, {"mesh-exact", 0.0}};
  std::map<std::string, std::unique_ptr<SignedDistance>> sfu_sdfs;
  for (const auto& [backend, v] : backends) {
    if (!runs("frames") && !runs("points")) break;
    double build_s = 0;
    sfu_sdfs[backend] = make_backend(sfu_terrain, backend, v > 0 ? v : voxel, 0.0, &build_s);
    std::cerr << "[scaling] sfu " << backend << " built in " << build_s << " s\n";
  }
  std::map<std::pair<std::string, int>, std::pair<std::vector<double>, std::vector<double>>> frame_fit;
  for (int frames : runs("frames") ? frame_counts : std::vector<int>{}) {
    const MotionFrames motion = ping_pong(sfu.input, frames);
    for (const auto& [backend, v] : backends) {
      if (backend == "mesh-exact" && frames > mesh_exact_max_frames) continue;
      MotionProblem problem(model, motion, points, sfu_sdfs[backend].get(), no_constraints,
                            weights);
      for (int threads : o.threads) {
        const Measurement m = time_iterations(problem, motion, min_seconds, threads);
        const double work = static_cast<double>(frames) * problem.num_points_per_frame();
        frames_table.add_row({backend, std::int64_t{frames},
                              std::int64_t{problem.num_points_per_frame()}, std::int64_t{threads},
                              m.total, m.sec_per_iter, m.sec_per_iter / work * 1e9,
                              std::int64_t{m.iterations}, m.rss_mib});
        frame_fit[{backend, threads}].first.push_back(frames);
        frame_fit[{backend, threads}].second.push_back(m.sec_per_iter);
        std::cerr << "  " << backend << " " << frames << " frames, " << threads << " thr: "
                  << m.sec_per_iter << " s/iter\n";
      }
    }
  }
  for (const auto& [key, xy] : frame_fit) {
    const PowerFit f = fit_power_law(xy.first, xy.second);
    if (f.points < 2) continue;  // one size: nothing to fit
    fits.add_row({std::string("frames"), key.first, std::int64_t{key.second}, f.exponent,
                  std::int64_t{f.points}});
  }

  // Points per body (one thread).
  if (runs("points")) {
    const MotionFrames motion = ping_pong(sfu.input, fixed_frames);
    for (const auto& [backend, v] : backends) {
      if (backend == "mesh-exact") continue;
      std::vector<double> xs, ys;
      for (int factor : densities) {
        const BodyPoints dense = denser_body_points(model, factor);
        MotionProblem problem(model, motion, dense, sfu_sdfs[backend].get(), no_constraints,
                              weights);
        const Measurement m = time_iterations(problem, motion, min_seconds, 1);
        const double work = static_cast<double>(fixed_frames) * problem.num_points_per_frame();
        points_table.add_row({backend, std::int64_t{fixed_frames}, std::int64_t{factor},
                              std::int64_t{problem.num_points_per_frame()}, std::int64_t{1},
                              m.total, m.sec_per_iter, m.sec_per_iter / work * 1e9,
                              std::int64_t{m.iterations}});
        xs.push_back(problem.num_points_per_frame());
        ys.push_back(m.sec_per_iter);
      }
      const PowerFit f = fit_power_law(xs, ys);
      fits.add_row({std::string("points"), backend, std::int64_t{1}, f.exponent,
                    std::int64_t{f.points}});
    }
  }
  sfu_sdfs.clear();

  // Terrain size (one thread): the motion walks in the middle of each terrain.
  const MotionFrames base = ping_pong(sfu.input, fixed_frames);
  const double foot = lowest_point(model, points, base);
  auto measure_terrain = [&](const std::string& name, const Terrain& terrain,
                             const std::string& backend, double size, const std::string& unit,
                             double ground, std::vector<double>& xs, std::vector<double>& ys) {
    const MotionFrames motion =
        place_motion(base, 0.0, Eigen::Vector2d(0.0, -0.9), ground - foot + 0.01);
    double build_s = 0;
    const auto sdf = make_backend(terrain, backend, voxel, far_band, &build_s);
    MotionProblem problem(model, motion, points, sdf.get(), no_constraints, weights);
    const Measurement m = time_iterations(problem, motion, min_seconds, 1);
    const double work = static_cast<double>(fixed_frames) * problem.num_points_per_frame();
    terrain_table.add_row({name, backend, size, unit, std::int64_t{fixed_frames}, std::int64_t{1},
                           m.total, build_s, sdf->memory_bytes() / 1048576.0, m.sec_per_iter,
                           m.sec_per_iter / work * 1e9, m.rss_mib});
    xs.push_back(size);
    ys.push_back(m.sec_per_iter);
    std::cerr << "  " << name << " " << backend << ": build " << build_s << " s, "
              << m.sec_per_iter << " s/iter\n";
  };
  if (runs("terrain_size")) {
    std::vector<double> xs, ys;
    for (int n : hf_sizes) {
      HeightfieldGrid grid;
      grid.nx = grid.ny = n;
      grid.dx = 0.1;
      grid.min_point = Eigen::Vector2d::Constant(-0.5 * (n - 1) * grid.dx);
      const Heightfield hf = boxes_heightfield(grid, std::max(1, n * n / 400), 0.05, 0.3, 10, 5);
      const std::string name = "boxes-" + std::to_string(n);
      // Heightfield only: the heightfield backend needs no mesh (a 2000^2 blocky mesh would
      // dominate the peak memory).
      Terrain terrain;
      terrain.heightfield = hf;
      terrain.source = name;
      measure_terrain(name, terrain, "heightfield",
                      static_cast<double>(n) * n, "cells", 0.0, xs, ys);
    }
    const PowerFit f = fit_power_law(xs, ys);
    fits.add_row({std::string("terrain_size"), std::string("heightfield"), std::int64_t{1},
                  f.exponent, std::int64_t{f.points}});
  }
  for (const std::string backend : {"embree", "vdb", "vdb-coarse"}) {
    if (!runs("terrain_size")) break;
    std::vector<double> xs, ys;
    for (int n : mesh_sizes) {
      const std::string name = "bumpy-" + std::to_string(n / 1000) + "k";
      const TriangleMesh mesh = bumpy_terrain_mesh(12.0, static_cast<std::size_t>(n), 0.2, 1.0, 3);
      measure_terrain(name, mesh_terrain(mesh, name), backend,
                      static_cast<double>(mesh.triangles.size()), "triangles", 0.2, xs, ys);
    }
    const PowerFit f = fit_power_law(xs, ys);
    fits.add_row({std::string("terrain_size"), backend, std::int64_t{1}, f.exponent,
                  std::int64_t{f.points}});
  }

  config["peak_rss_mib_note"] = "see results.json peak_rss_mib (whole run)";
  const std::string notes =
      "sec_per_iter: one evaluation with gradient plus the Adam step, averaged over enough "
      "iterations to fill min_seconds, after one warm-up evaluation. ns_per_point = "
      "sec_per_iter / (frames x points per frame). Fits: least squares on log-log axes; "
      "expected ~1 for frames and points (linear in frames x points), ~0 for terrain size "
      "with the local backends. vdb-coarse: vdb with vdb_far_field \"coarse\" (a second level "
      "set, 0.2 m voxels, vdb_far_exterior_band above the surface, between the band and "
      "Embree); memory_mib counts both grids and Embree.";
  write_results(o.out, "scaling", config, {frames_table, points_table, terrain_table, fits}, notes);
  std::cout << frames_table.to_markdown() << "\n" << terrain_table.to_markdown() << "\n"
            << fits.to_markdown() << "\npeak RSS: " << peak_rss_mib() << " MiB\n";
  return 0;
}

}  // namespace
}  // namespace motionopt::experiments

int main(int argc, char** argv) {
  motionopt::experiments::Options o;
  CLI::App app{"Cost per iteration versus frames, points, terrain size and threads."};
  app.add_option("--out", o.out, "output folder");
  app.add_flag("--quick", o.quick, "small sweeps (CI)");
  app.add_option("--min-seconds", o.min_seconds, "timing loop length per measurement");
  app.add_option("--vdb-voxel", o.vdb_voxel, "vdb voxel size in metres");
  app.add_option("--vdb-far-band", o.vdb_far_band,
                 "vdb-coarse: the coarse grid's exterior band in metres");
  app.add_option("--threads", o.threads, "thread counts to run");
  app.add_option("--sweeps", o.sweeps, "sweeps to run: frames, points, terrain_size")
      ->check(CLI::IsMember({"frames", "points", "terrain_size"}));
  app.add_option("--mesh-triangles", o.mesh_triangles,
                 "mesh sizes of the terrain-size sweep (triangles)");
  CLI11_PARSE(app, argc, argv);
  return motionopt::experiments::run_reporting_errors(
      "scaling", [&] { return motionopt::experiments::run(o); });
}
