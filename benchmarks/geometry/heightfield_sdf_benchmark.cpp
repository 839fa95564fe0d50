// Exact heightfield SDF throughput, one thread, points in the order the optimizer asks for
// them (frame by frame, the points of one character together).
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "geometry/heightfield_sdf.h"
#include "geometry/procedural_terrain.h"
#include "parc_case_heightfield.h"

namespace motionopt {
namespace {

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
}

// A PARC-sized terrain: 20 m x 20 m at 0.1 m cells with boxes up to 1.5 m.
const Heightfield& terrain() {
  static const Heightfield hf = boxes_heightfield(
      HeightfieldGrid{200, 200, 0.1, Eigen::Vector2d(-10.0, -10.0)}, 400, 0.1, 1.5, 12, 1);
  return hf;
}

// 200 frames of a "character" (300 points in a 0.6 x 0.6 x 1.8 m box) walking along x;
// `spread` is how far above the local ground the points reach (near surface: small).
std::vector<Eigen::Vector3d> motion_points(const HeightfieldSignedDistance& sdf, double spread,
                                           bool shuffle) {
  std::mt19937_64 rng(2);
  std::vector<Eigen::Vector3d> offsets;
  for (int k = 0; k < 300; ++k) {
    offsets.emplace_back(uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3),
                         uniform(rng, -0.05, spread));
  }
  std::vector<Eigen::Vector3d> points;
  for (int t = 0; t < 200; ++t) {
    const Eigen::Vector3d root(-6.0 + t * 0.05, 0.3 * std::sin(0.1 * t), 0.0);
    for (const Eigen::Vector3d& o : offsets) {
      Eigen::Vector3d p = root + o;
      // Ride on the column below the point, as a character stands on the ground.
      const Heightfield& hf = sdf.heightfield();
      const int i = static_cast<int>(std::floor((p.x() - hf.min_point.x()) / hf.dx + 0.5));
      const int j = static_cast<int>(std::floor((p.y() - hf.min_point.y()) / hf.dx + 0.5));
      p.z() += hf.height(i, j);
      points.push_back(p);
    }
  }
  if (shuffle) std::shuffle(points.begin(), points.end(), rng);
  return points;
}

void run(benchmark::State& state, double spread, bool shuffle, bool gradients) {
  const HeightfieldSignedDistance sdf(terrain());
  const std::vector<Eigen::Vector3d> points = motion_points(sdf, spread, shuffle);
  std::vector<double> values(points.size());
  std::vector<Eigen::Vector3d> grads(points.size());
  for (auto _ : state) {
    // Below the parallel threshold per call: one thread, as each optimizer worker would run.
    for (size_t begin = 0; begin < points.size(); begin += 2048) {
      const size_t n = std::min<size_t>(2048, points.size() - begin);
      sdf.query(points.data() + begin, n, values.data() + begin,
                gradients ? grads.data() + begin : nullptr);
    }
    benchmark::DoNotOptimize(values.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * points.size()));
}

void BM_NearSurfaceMotionOrder(benchmark::State& s) { run(s, 0.2, false, true); }
void BM_NearSurfaceValuesOnly(benchmark::State& s) { run(s, 0.2, false, false); }
void BM_NearSurfaceRandomOrder(benchmark::State& s) { run(s, 0.2, true, true); }
void BM_WholeBodyMotionOrder(benchmark::State& s) { run(s, 1.8, false, true); }
void BM_HighAboveMotionOrder(benchmark::State& s) { run(s, 8.0, false, true); }
BENCHMARK(BM_NearSurfaceMotionOrder);
BENCHMARK(BM_NearSurfaceValuesOnly);
BENCHMARK(BM_NearSurfaceRandomOrder);
BENCHMARK(BM_WholeBodyMotionOrder);
BENCHMARK(BM_HighAboveMotionOrder);

// Warm starts: each point's previous argmin cell as the hint.
void BM_WholeBodyWithHints(benchmark::State& state) {
  const HeightfieldSignedDistance sdf(terrain());
  const std::vector<Eigen::Vector3d> points = motion_points(sdf, 1.8, false);
  std::vector<double> values(points.size());
  std::vector<Eigen::Vector3d> grads(points.size());
  std::vector<int> hints(points.size(), -1);
  sdf.query_with_hints(points.data(), points.size(), values.data(), grads.data(), hints.data());
  for (auto _ : state) {
    for (size_t begin = 0; begin < points.size(); begin += 2048) {
      const size_t n = std::min<size_t>(2048, points.size() - begin);
      sdf.query_with_hints(points.data() + begin, n, values.data() + begin, grads.data() + begin,
                           hints.data() + begin);
    }
    benchmark::DoNotOptimize(values.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * points.size()));
}
BENCHMARK(BM_WholeBodyWithHints);

// Capped at 0.3 m: exact near the terrain, the cap above it.
void BM_WholeBodyCapped(benchmark::State& state) {
  const HeightfieldSignedDistance sdf(terrain());
  const std::vector<Eigen::Vector3d> points = motion_points(sdf, 1.8, false);
  std::vector<double> values(points.size());
  std::vector<Eigen::Vector3d> grads(points.size());
  for (auto _ : state) {
    for (size_t begin = 0; begin < points.size(); begin += 2048) {
      const size_t n = std::min<size_t>(2048, points.size() - begin);
      sdf.query_capped(points.data() + begin, n, 0.3, values.data() + begin, grads.data() + begin);
    }
    benchmark::DoNotOptimize(values.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * points.size()));
}
BENCHMARK(BM_WholeBodyCapped);

// PARC's own case: its terrain and the world points of its body samples, frame by frame.
void BM_ParcCase(benchmark::State& state, const std::string& name) {
  const std::string dir = parc_case_dir(name);
  std::ifstream reference(dir + "reference.json"), body_points(dir + "body_points.json");
  const std::optional<Heightfield> case_terrain = load_parc_case_heightfield(name);
  if (!case_terrain || !reference || !body_points) {
    state.SkipWithError("PARC case files not found");
    return;
  }
  const Heightfield& hf = *case_terrain;
  const nlohmann::json fk = nlohmann::json::parse(reference)["fk"];
  const nlohmann::json local = nlohmann::json::parse(body_points);
  std::vector<Eigen::Vector3d> points;
  for (size_t t = 0; t < fk["body_pos"].size(); ++t) {
    for (size_t b = 0; b < local.size(); ++b) {
      const auto& q = fk["body_rot"][t][b];
      const Eigen::Quaterniond rot(q[3], q[0], q[1], q[2]);  // stored x, y, z, w
      const Eigen::Vector3d pos(fk["body_pos"][t][b][0], fk["body_pos"][t][b][1],
                                fk["body_pos"][t][b][2]);
      for (const auto& p : local[b])
        points.push_back(pos + rot * Eigen::Vector3d(p[0], p[1], p[2]));
    }
  }
  const HeightfieldSignedDistance sdf(hf);
  std::vector<double> values(points.size());
  std::vector<Eigen::Vector3d> grads(points.size());
  for (auto _ : state) {
    sdf.query(points.data(), points.size(), values.data(), grads.data());
    benchmark::DoNotOptimize(values.data());
  }
  state.counters["points"] = static_cast<double>(points.size());
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * points.size()));
}
BENCHMARK_CAPTURE(BM_ParcCase, teaser, std::string("teaser"));
BENCHMARK_CAPTURE(BM_ParcCase, sfu, std::string("sfu"));

// The reference, on a small patch, for scale.
void BM_BruteForce64x64(benchmark::State& state) {
  const Heightfield hf =
      boxes_heightfield(HeightfieldGrid{64, 64, 0.1, Eigen::Vector2d::Zero()}, 40, 0.1, 1.5, 12, 1);
  std::mt19937_64 rng(3);
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < 256; ++k)
    points.emplace_back(uniform(rng, 0, 6.4), uniform(rng, 0, 6.4), uniform(rng, 0, 1.5));
  for (auto _ : state) {
    for (const auto& p : points) benchmark::DoNotOptimize(heightfield_sdf_brute_force(hf, p).value);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * points.size()));
}
BENCHMARK(BM_BruteForce64x64);

}  // namespace
}  // namespace motionopt

BENCHMARK_MAIN();
