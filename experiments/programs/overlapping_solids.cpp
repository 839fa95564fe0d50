// overlapping_solids: the mesh backends on a level of overlapping closed solids (a floor
// slab, ~100 rotated boxes and prisms piled through it and each other, stairs whose steps
// touch face to face; tests/common/overlapping_solids.h), against the exact union.
// Per backend: build time, peak resident memory during the build, sign errors at random
// points farther than 1 mm from the surface, the largest error outside (exact: the minimum
// of the solids' own distances) and single-thread throughput.
#include "tests/common/overlapping_solids.h"

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <random>

#include "experiments/programs/experiment_output.h"
#include "geometry/sdf_factory.h"
#include "geometry/terrain.h"

namespace motionopt::experiments {
namespace {

struct Options {
  std::string out = "results/overlapping_solids";
  double size = 12.0;
  int solids = 100;
  int points = 20000;
  double voxel_size = 0.02;
  std::vector<std::string> backends = {"embree", "mesh-exact", "vdb"};
  std::uint64_t seed = 7;
};

int run(const Options& o) {
  const testing::OverlappingSolidsScene scene =
      testing::overlapping_solids_scene(o.size, o.solids, o.seed);
  Terrain terrain;
  terrain.mesh = scene.mesh;
  terrain.source = scene.mesh.source;
  // Random points in the scene's bounds (1 m above), farther than 1 mm from the surface.
  std::vector<Eigen::Vector3d> points;
  std::vector<double> exact;
  std::mt19937_64 rng(o.seed + 1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector3d lo = scene.lo, hi = scene.hi + Eigen::Vector3d(0, 0, 1.0);
  while (static_cast<int>(points.size()) < o.points) {
    const Eigen::Vector3d p(lo.x() + u(rng) * (hi.x() - lo.x()),
                            lo.y() + u(rng) * (hi.y() - lo.y()),
                            lo.z() + u(rng) * (hi.z() - lo.z()));
    const double d = scene.signed_distance(p);
    if (std::abs(d) <= 1e-3) continue;
    points.push_back(p);
    exact.push_back(d);
  }
  int inside = 0;
  for (double d : exact) inside += d < 0;

  Table table("overlapping_solids", "Mesh backends on overlapping solids",
              {"backend", "voxel_size", "triangles", "points", "inside_points", "sign_errors",
               "inside_sign_errors", "outside_err_max", "build_s", "build_peak_rss_mib",
               "memory_mib", "qps_1t"},
              {"build_s", "build_peak_rss_mib", "qps_1t"});
  for (const std::string& backend : o.backends) {
    SdfOptions options;
    options.backend = backend;
    options.voxel_size = o.voxel_size;
    const double rss_before = current_rss_mib();
    reset_peak_rss();
    Stopwatch clock;
    std::unique_ptr<SignedDistance> sdf;
    try {
      sdf = make_signed_distance(terrain, options);
    } catch (const std::exception& e) {
      std::cerr << "[overlapping_solids] " << backend << ": not available: " << e.what() << "\n";
      continue;
    }
    const double build_s = clock.seconds();
    const double peak = peak_rss_mib() - rss_before;
    if (!sdf->report().empty())
      std::cerr << "[overlapping_solids] " << backend << ": " << sdf->report() << "\n";
    std::vector<double> values(points.size());
    {
      Stopwatch q;  // one call, one thread
      sdf->query(points.data(), points.size(), values.data(), nullptr);
      const double qps = points.size() / q.seconds();
      int wrong = 0, wrong_inside = 0;
      double outside_max = 0.0;
      for (std::size_t i = 0; i < points.size(); ++i) {
        if ((values[i] < 0) != (exact[i] < 0)) {
          ++wrong;
          wrong_inside += exact[i] < 0;
        }
        if (exact[i] > 0) outside_max = std::max(outside_max, std::abs(values[i] - exact[i]));
      }
      table.add_row({backend, backend == "vdb" ? o.voxel_size : 0.0,
                     static_cast<std::int64_t>(scene.mesh.triangles.size()),
                     static_cast<std::int64_t>(points.size()), static_cast<std::int64_t>(inside),
                     static_cast<std::int64_t>(wrong), static_cast<std::int64_t>(wrong_inside),
                     outside_max, build_s, peak, sdf->memory_bytes() / 1048576.0, qps});
      std::cerr << "[overlapping_solids] " << backend << ": " << wrong << " sign errors ("
                << wrong_inside << " of " << inside << " inside), outside err max " << outside_max
                << " m, build " << build_s << " s, peak +" << peak << " MiB, " << qps << " q/s\n";
    }
  }
  const nlohmann::json config = {{"size", o.size},
                                 {"solids", o.solids},
                                 {"points", o.points},
                                 {"voxel_size", o.voxel_size},
                                 {"seed", o.seed},
                                 {"backends", o.backends},
                                 {"solids_in_scene", scene.solids.size()}};
  write_results(o.out, "overlapping_solids", config, {table},
                "Sign errors at random points farther than 1 mm from the surface of the exact "
                "union; outside_err_max against the minimum of the solids' exact distances. "
                "build_peak_rss_mib: peak resident memory during the build, above the resident "
                "memory before it.");
  return 0;
}

}  // namespace
}  // namespace motionopt::experiments

int main(int argc, char** argv) {
  using namespace motionopt::experiments;
  Options o;
  CLI::App app{"Mesh backends on a level of overlapping solids against the exact union."};
  app.add_option("--out", o.out, "output folder");
  app.add_option("--size", o.size, "scene width in metres");
  app.add_option("--solids", o.solids, "rotated boxes and prisms");
  app.add_option("--points", o.points, "random points");
  app.add_option("--voxel-size", o.voxel_size, "vdb voxel size in metres");
  app.add_option("--backends", o.backends, "backends to run");
  app.add_option("--seed", o.seed, "scene and point seed");
  CLI11_PARSE(app, argc, argv);
  return run_reporting_errors("overlapping_solids", [&] { return run(o); });
}
