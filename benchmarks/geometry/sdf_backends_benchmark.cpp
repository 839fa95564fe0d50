// Throughput of every SDF backend (value + gradient), per thread count, on a PARC-sized
// heightfield like TEASER_TERRAIN and on a closed mesh of 200k+ triangles; memory per backend
// as counters. Points come in the order the optimizer asks for them: frame by frame, the
// ~300 points of one character together, walking across the terrain.
//   near: contact-like points, 0-5 cm above the ground (the vdb grid answers them);
//   body: points up to 1.8 m above the ground (vdb: mostly its exact far field; vdb-coarse:
//         mostly its coarse second grid, SdfOptions::vdb_far_field "coarse").
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "geometry/procedural_terrain.h"
#include "geometry/sdf_factory.h"
#include "geometry/surface_projection.h"
#include "parc_case_heightfield.h"

namespace motionopt {
namespace {

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
}

struct Scenario {
  std::string name;
  Terrain terrain;
  std::function<double(double, double)> ground;  // surface height under (x, y)
  double half_size;                              // terrain spans center +- half_size
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  SdfOptions vdb;                                // grid settings that fit this terrain
};

// A heightfield scenario: the motion crosses its middle, vdb at PARC-terrain settings.
Scenario heightfield_scenario(std::string name, Heightfield heightfield, std::string source) {
  Scenario s;
  s.name = std::move(name);
  s.terrain.heightfield = std::move(heightfield);
  s.terrain.source = std::move(source);
  const Heightfield& hf = *s.terrain.heightfield;
  s.ground = [hf](double x, double y) {
    const int i = std::clamp(static_cast<int>(std::floor((x - hf.min_point.x()) / hf.dx + 0.5)), 0,
                             hf.nx - 1);
    const int j = std::clamp(static_cast<int>(std::floor((y - hf.min_point.y()) / hf.dx + 0.5)), 0,
                             hf.ny - 1);
    return hf.height(i, j);
  };
  s.half_size = 0.5 * (std::min(hf.nx, hf.ny) - 1) * hf.dx;
  s.center = hf.min_point + 0.5 * hf.dx * Eigen::Vector2d(hf.nx - 1, hf.ny - 1);
  s.vdb.voxel_size = 0.05;
  s.vdb.exterior_band = 0.2;
  s.vdb.interior_band = 0.15;
  return s;
}

// TEASER_TERRAIN's size: 102 x 102 cells of 0.4 m with blocks up to 4.6 m.
Scenario teaser_like() {
  const HeightfieldGrid grid{102, 102, 0.4, Eigen::Vector2d(-20.2, -20.2)};
  return heightfield_scenario("teaser_like_hf", boxes_heightfield(grid, 300, 0.2, 4.6, 6, 7),
                              "teaser-like boxes heightfield");
}

double bump(double x, double y) {
  return 0.6 * std::sin(0.7 * x) * std::cos(0.5 * y) + 0.25 * std::sin(1.9 * x + 0.3 * y) +
         0.1 * std::cos(3.1 * y - 0.7 * x);
}

void add_quad(TriangleMesh& m, int a, int b, int c, int d, const Eigen::Vector3d& outward) {
  const Eigen::Vector3d n = (m.vertices[b] - m.vertices[a]).cross(m.vertices[c] - m.vertices[a]);
  if (n.dot(outward) >= 0.0) {
    m.triangles.emplace_back(a, b, c);
    m.triangles.emplace_back(a, c, d);
  } else {
    m.triangles.emplace_back(a, c, b);
    m.triangles.emplace_back(a, d, c);
  }
}

// A closed 20 m x 20 m block: smooth bumpy top on an n x n vertex grid, same grid as bottom
// 2 m down, walls between their borders. 4 (n-1)^2 + 8 (n-1) triangles.
Scenario bumpy_mesh(int n) {
  Scenario s;
  s.name = "bumpy_mesh";
  const double half = 10.0, depth = -2.0;
  TriangleMesh& m = s.terrain.mesh;
  m.source = "bumpy block";
  auto id = [n](int layer, int i, int j) { return layer * n * n + i * n + j; };
  for (int layer = 0; layer < 2; ++layer)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const double x = -half + 2 * half * i / (n - 1), y = -half + 2 * half * j / (n - 1);
        m.vertices.emplace_back(x, y, layer == 0 ? bump(x, y) : depth);
      }
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      add_quad(m, id(0, i, j), id(0, i + 1, j), id(0, i + 1, j + 1), id(0, i, j + 1),
               Eigen::Vector3d::UnitZ());
      add_quad(m, id(1, i, j), id(1, i + 1, j), id(1, i + 1, j + 1), id(1, i, j + 1),
               -Eigen::Vector3d::UnitZ());
    }
  for (int k = 0; k + 1 < n; ++k) {
    add_quad(m, id(0, 0, k), id(0, 0, k + 1), id(1, 0, k + 1), id(1, 0, k),
             -Eigen::Vector3d::UnitX());
    add_quad(m, id(0, n - 1, k), id(0, n - 1, k + 1), id(1, n - 1, k + 1), id(1, n - 1, k),
             Eigen::Vector3d::UnitX());
    add_quad(m, id(0, k, 0), id(0, k + 1, 0), id(1, k + 1, 0), id(1, k, 0),
             -Eigen::Vector3d::UnitY());
    add_quad(m, id(0, k, n - 1), id(0, k + 1, n - 1), id(1, k + 1, n - 1), id(1, k, n - 1),
             Eigen::Vector3d::UnitY());
  }
  s.terrain.source = m.source;
  s.ground = [](double x, double y) { return bump(x, y); };
  s.half_size = half;
  s.vdb.voxel_size = 0.02;
  s.vdb.exterior_band = 0.08;
  s.vdb.interior_band = 0.06;
  return s;
}

const std::vector<Scenario>& scenarios() {
  static const std::vector<Scenario> all = [] {
    std::vector<Scenario> list = {teaser_like(), bumpy_mesh(240)};
    // PARC's own TEASER_TERRAIN when the shared data is there.
    if (std::optional<Heightfield> teaser = load_parc_case_heightfield("teaser"))
      list.push_back(heightfield_scenario("parc_teaser_hf", std::move(*teaser), "PARC teaser"));
    return list;
  }();
  return all;
}

// 200 frames x 300 points; offsets above the local ground in [-1 cm, spread].
std::vector<Eigen::Vector3d> motion_points(const Scenario& s, double spread) {
  std::mt19937_64 rng(2);
  std::vector<Eigen::Vector3d> offsets;
  for (int k = 0; k < 300; ++k)
    offsets.emplace_back(uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3),
                         uniform(rng, -0.01, spread));
  std::vector<Eigen::Vector3d> points;
  for (int t = 0; t < 200; ++t) {
    const Eigen::Vector3d root(s.center.x() - 0.8 * s.half_size + t * 0.05,
                               s.center.y() + 2.0 * std::sin(0.03 * t), 0.0);
    for (const Eigen::Vector3d& o : offsets) {
      Eigen::Vector3d p = root + o;
      p.z() += s.ground(p.x(), p.y());
      points.push_back(p);
    }
  }
  return points;
}

struct Built {
  std::unique_ptr<SignedDistance> sdf;
  double build_seconds = 0.0;
};

const Built& backend(const Scenario& s, const std::string& name) {
  static std::map<std::string, Built> cache;
  const std::string key = s.name + "/" + name;
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  SdfOptions o = s.vdb;
  o.backend = name;
  if (name == "vdb-coarse") {
    o.backend = "vdb";
    o.vdb_far_field = "coarse";
  }
  const auto start = std::chrono::steady_clock::now();
  Built b;
  b.sdf = make_signed_distance(s.terrain, o);
  b.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return cache.emplace(key, std::move(b)).first->second;
}

void run(benchmark::State& state, const Scenario* s, std::string name, double spread) {
  const Built& b = backend(*s, name);
  static std::map<std::pair<std::string, double>, std::vector<Eigen::Vector3d>> point_cache;
  auto& all = point_cache[{s->name, spread}];
  if (all.empty()) all = motion_points(*s, spread);
  // CGAL is ~100x slower: a tenth of the frames keeps a run short.
  const size_t total = name == "mesh-exact" ? all.size() / 10 : all.size();
  const size_t begin = total * state.thread_index() / state.threads();
  const size_t end = total * (state.thread_index() + 1) / state.threads();
  std::vector<double> values(end - begin);
  std::vector<Eigen::Vector3d> gradients(end - begin);
  for (auto _ : state) {
    for (size_t i = begin; i < end; i += 2048) {
      const size_t n = std::min<size_t>(2048, end - i);
      b.sdf->query(all.data() + i, n, values.data() + (i - begin), gradients.data() + (i - begin));
    }
    benchmark::DoNotOptimize(values.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * (end - begin)));
  using benchmark::Counter;
  state.counters["memory_MB"] = Counter(b.sdf->memory_bytes() / 1e6, Counter::kAvgThreads);
  state.counters["build_s"] = Counter(b.build_seconds, Counter::kAvgThreads);
}

// SurfaceProjector: closest point and vertical drop, one scene per terrain.
void run_projection(benchmark::State& state, const Scenario* s, bool drop, double spread) {
  static std::map<std::string, std::unique_ptr<SurfaceProjector>> projectors;
  auto& projector = projectors[s->name];
  if (!projector) projector = std::make_unique<SurfaceProjector>(s->terrain.mesh);
  const std::vector<Eigen::Vector3d> all = motion_points(*s, spread);
  const size_t begin = all.size() * state.thread_index() / state.threads();
  const size_t end = all.size() * (state.thread_index() + 1) / state.threads();
  for (auto _ : state) {
    for (size_t i = begin; i < end; ++i) {
      if (drop)
        benchmark::DoNotOptimize(projector->drop_to_ground(all[i] + Eigen::Vector3d(0, 0, 0.5)));
      else
        benchmark::DoNotOptimize(projector->closest_point(all[i]));
    }
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * (end - begin)));
}

}  // namespace
}  // namespace motionopt

int main(int argc, char** argv) {
  using namespace motionopt;
  for (const Scenario& s : scenarios())
    for (const std::string name : {"heightfield", "vdb", "vdb-coarse", "embree", "mesh-exact"}) {
      if (name == "heightfield" && !s.terrain.heightfield) continue;
      for (const auto& [pattern, spread] :
           {std::pair<const char*, double>{"near", 0.05}, {"body", 1.8}}) {
        const std::string label = s.name + "/" + name + "/" + pattern;
        benchmark::RegisterBenchmark(label.c_str(), run, &s, name, spread)
            ->Threads(1)
            ->Threads(2)
            ->Unit(benchmark::kMillisecond);
      }
    }
  const Scenario& mesh = scenarios()[1];
  benchmark::RegisterBenchmark("bumpy_mesh/projector/closest_point/near", run_projection, &mesh,
                               false, 0.05)
      ->Threads(1)
      ->Threads(2)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("bumpy_mesh/projector/closest_point/body", run_projection, &mesh,
                               false, 1.8)
      ->Threads(1)
      ->Threads(2)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("bumpy_mesh/projector/drop_to_ground", run_projection, &mesh, true,
                               1.8)
      ->Threads(1)
      ->Threads(2)
      ->Unit(benchmark::kMillisecond);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
