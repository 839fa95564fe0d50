// compare_sdf_backends: build time, memory, throughput and accuracy of every SDF backend on
// heightfield and mesh terrains.
//
// Accuracy is measured against the exact reference (the analytic heightfield SDF for
// heightfield terrains, mesh-exact for mesh terrains) on points 0-1 m from the surface and
// inside it, drawn around area-weighted surface samples with a fixed seed. Throughput is
// value + gradient per second over the same points sorted in Morton order (queries in a
// motion come spatially coherent), at 1 and 2 threads.
//
// "vdb-coarse" is vdb with its coarse far field (SdfOptions::vdb_far_field "coarse"): the
// same band grid, then a coarse level set out to vdb_far_exterior_band. It runs at one band
// voxel only (the library default; --coarse-voxel-sizes): inside its band it answers exactly
// like the vdb row at that voxel, so a sweep would repeat those numbers and rebuild the
// costliest fine grids (0.025 m) a second time; what differs is the 0.2-1m band.
//
// Sloppy and damaged files (tests/common/sloppy_meshes.h: non-manifold, duplicated, open,
// flipped) are measured against the solid each file means, on points away from its defect;
// the generated MJCF level against the primitives backend (the analytic union). A backend
// that refuses a terrain (vdb on an open rim that bounds solid) gets a row saying why.
#include <algorithm>
#include <numeric>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "experiments/programs/expected_sdf.h"
#include "experiments/programs/experiment_output.h"
#include "experiments/programs/experiment_terrains.h"
#include "experiments/programs/sample_points.h"
#include "geometry/scene/generated_level.h"
#include "geometry/scene/mjcf_scene.h"
#include "geometry/sdf_factory.h"
#include "geometry/terrain.h"
#include "tests/common/overlapping_solids.h"

namespace motionopt::experiments {
namespace {

struct Options {
  std::string out = "results/compare_sdf_backends";
  bool quick = false;
  int points = 0;  // 0: 20000 (quick 3000)
  std::vector<double> voxel_sizes;
  std::vector<double> coarse_voxel_sizes;  // band voxels of vdb-coarse; empty: default
  double min_seconds = 0.0;
  std::uint64_t seed = 7;
  std::vector<std::string> only_terrains;
  std::vector<std::string> only_backends;  // empty: all (the reference always builds)
  double max_voxels = 1e8;  // skip a vdb grid estimated to hold more active voxels
  int level_rubble = 0;     // 0: 110 (quick 12)
};

// A terrain measured against the solid a sloppy file means rather than against a backend.
struct SloppyReference {
  std::shared_ptr<const ExpectedSignedDistance> expected;
  std::function<bool(const Eigen::Vector3d&)> near_defect;
};

double surface_area(const TriangleMesh& mesh) {
  double area = 0.0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    area += 0.5 * (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).norm();
  }
  return area;
}

struct BackendRun {
  std::string backend;
  double voxel_size = 0.0;
};

struct Evaluation {
  std::vector<double> value;
  std::vector<Eigen::Vector3d> gradient;
};

Evaluation evaluate(const SignedDistance& sdf, const std::vector<Eigen::Vector3d>& points) {
  Evaluation e;
  e.value.resize(points.size());
  e.gradient.resize(points.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, points.size(), 256), [&](const auto& r) {
    sdf.query(points.data() + r.begin(), r.size(), e.value.data() + r.begin(),
              e.gradient.data() + r.begin());
  });
  return e;
}

double queries_per_second(const SignedDistance& sdf, const std::vector<Eigen::Vector3d>& points,
                          int threads, double min_seconds) {
  ThreadLimit limit(threads);
  std::vector<double> values(points.size());
  std::vector<Eigen::Vector3d> gradients(points.size());
  long long done = 0;
  Stopwatch clock;
  do {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, points.size(), 256), [&](const auto& r) {
      sdf.query(points.data() + r.begin(), r.size(), values.data() + r.begin(),
                gradients.data() + r.begin());
    });
    done += static_cast<long long>(points.size());
  } while (clock.seconds() < min_seconds);
  return done / clock.seconds();
}

// Angle in degrees between two gradients; 90 when either is zero (no direction at all,
// e.g. a narrow band's constant background).
double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double na = a.norm(), nb = b.norm();
  if (na < 1e-12 || nb < 1e-12) return 90.0;
  const double c = std::clamp(a.dot(b) / (na * nb), -1.0, 1.0);
  return std::acos(c) * 180.0 / M_PI;
}

struct Band {
  std::string name;
  double lo, hi;  // reference phi in [lo, hi)
};

const std::vector<Band>& bands(double interior_depth) {
  static std::vector<Band> b;
  // 0.2 m: the default vdb band ends there, so beyond it vdb answers from its far field
  // (exact, or the coarse grid for vdb-coarse).
  b = {{"inside", -interior_depth, 0.0},
       {"0-0.1m", 0.0, 0.1},
       {"0.1-0.2m", 0.1, 0.2},
       {"0.2-1m", 0.2, 1.0 + 1e-9}};
  return b;
}

struct ErrorStats {
  int count = 0;
  double err_max = 0.0, err_p95 = std::nan(""), err_mean = 0.0;
  double angle_p50 = std::nan(""), angle_p95 = std::nan("");
  double angle_mean = std::nan(""), angle_max = std::nan("");
};

ErrorStats error_stats(const Evaluation& test, const Evaluation& ref, double lo, double hi) {
  std::vector<double> errors, angles;
  for (size_t i = 0; i < ref.value.size(); ++i) {
    if (ref.value[i] < lo || ref.value[i] >= hi) continue;
    errors.push_back(std::abs(test.value[i] - ref.value[i]));
    angles.push_back(angle_deg(test.gradient[i], ref.gradient[i]));
  }
  ErrorStats s;
  s.count = static_cast<int>(errors.size());
  if (errors.empty()) return s;
  s.err_max = *std::max_element(errors.begin(), errors.end());
  s.err_p95 = percentile(errors, 95);
  double sum = 0;
  for (double e : errors) sum += e;
  s.err_mean = sum / errors.size();
  s.angle_p50 = percentile(angles, 50);
  s.angle_p95 = percentile(angles, 95);
  s.angle_max = *std::max_element(angles.begin(), angles.end());
  s.angle_mean = std::accumulate(angles.begin(), angles.end(), 0.0) / angles.size();
  return s;
}

std::vector<NamedTerrain> terrains_for(const Options& o,
                                       std::map<std::string, SloppyReference>& sloppy) {
  std::vector<NamedTerrain> all;
  auto add = [&](NamedTerrain t) {
    if (o.only_terrains.empty() ||
        std::find(o.only_terrains.begin(), o.only_terrains.end(), t.name) !=
            o.only_terrains.end()) {
      all.push_back(std::move(t));
    }
  };
  auto parc = parc_heightfield_terrains();
  if (o.quick && !parc.empty()) {  // the smallest one only
    std::sort(parc.begin(), parc.end(), [](const NamedTerrain& a, const NamedTerrain& b) {
      return a.terrain.mesh.triangles.size() < b.terrain.mesh.triangles.size();
    });
    parc.resize(1);
  }
  for (auto& t : parc) add(std::move(t));
  auto procedural = procedural_heightfield_terrains();
  for (size_t i = 0; i < procedural.size(); ++i) {
    if (!o.quick || i == 0) add(std::move(procedural[i]));
  }
  const std::vector<int> sizes =
      o.quick ? std::vector<int>{1000} : std::vector<int>{1000, 10000, 100000, 1000000};
  for (int n : sizes) add(heavy_mesh_terrain(n));
  for (const auto& name : overhang_terrain_names()) {
    if (!o.quick || name == "tunnel") add(overhang_terrain(name));
  }
  // ~100 overlapping rotated boxes and prisms, stairs touching face to face, a 12 m floor:
  // the mesh backends' union surface and the vdb grid's build time and memory (issue 11).
  if (!o.quick)
    add({"overlap-scene", "mesh",
         mesh_terrain(testing::overlapping_solids_scene().mesh, "overlapping solids scene")});
  // Our generated MJCF level (geometry/scene/generated_level.h), analytic solids only so that
  // the primitives backend is the exact reference: 110 (quick 12) overlapping rotated boxes,
  // cylinders, capsules and spheres, a ramp, touching stairs, a plane.
  const bool level_asked = std::find(o.only_terrains.begin(), o.only_terrains.end(),
                                     "generated-level") != o.only_terrains.end();
  if (o.only_terrains.empty() || level_asked) {
    const std::string dir = (std::filesystem::temp_directory_path() /
                             ("motionopt_compare_level_" + std::to_string(::getpid())))
                                .string();
    LevelOptions level_options;
    level_options.rubble = o.level_rubble > 0 ? o.level_rubble : (o.quick ? 12 : 110);
    level_options.hfield_and_mesh = false;
    const GeneratedLevel level = write_generated_level(dir, level_options);
    Scene scene = read_mjcf_scene(level.xml_path);
    add({"generated-level", "scene", terrain_from_solids(std::move(scene.solids), "generated level")});
    std::filesystem::remove_all(dir);
  }
  // The files as they come: every sloppy and damaged mesh, each small (quick too).
  std::vector<testing::SloppyMesh> files = testing::sloppy_meshes();
  for (testing::SloppyMesh& m : testing::damaged_meshes()) files.push_back(std::move(m));
  for (testing::SloppyMesh& m : files) {
    const std::string name = m.name;
    const size_t before = all.size();
    add({name, "sloppy-mesh", mesh_terrain(m.mesh, name)});
    if (all.size() == before) continue;
    auto near_defect = m.near_defect;
    sloppy[name] = {std::make_shared<ExpectedSignedDistance>(std::move(m)), near_defect};
  }
  return all;
}

// Points where the reference disagrees in sign, at least `margin` from the surface.
std::int64_t sign_errors(const Evaluation& test, const Evaluation& ref, double margin) {
  std::int64_t wrong = 0;
  for (size_t i = 0; i < ref.value.size(); ++i)
    wrong += std::abs(ref.value[i]) > margin && (test.value[i] < 0) != (ref.value[i] < 0);
  return wrong;
}

int run(const Options& o) {
  // The full run samples 100k points per terrain, as issue 4's accuracy check asks.
  const int num_points = o.points > 0 ? o.points : (o.quick ? 3000 : 100000);
  const std::vector<double> voxels =
      !o.voxel_sizes.empty() ? o.voxel_sizes
                             : (o.quick ? std::vector<double>{0.1}
                                        : std::vector<double>{0.1, 0.05, 0.025});
  // Quick: at the quick vdb voxel, so the coarse row's band matches the vdb row's.
  const std::vector<double> coarse_voxels =
      !o.coarse_voxel_sizes.empty()
          ? o.coarse_voxel_sizes
          : std::vector<double>{o.quick ? voxels.front() : SdfOptions{}.voxel_size};
  const SdfOptions coarse_defaults = backend_options("vdb-coarse", coarse_voxels.front());
  const double min_seconds = o.min_seconds > 0 ? o.min_seconds : (o.quick ? 0.05 : 0.5);
  // Inside points are drawn down to this depth (contacts rarely go deeper).
  const double interior_depth = 0.3;
  const double exterior_reach = 1.0;  // "0-1 m from the surface"

  Table summary{"backends", "SDF backends per terrain (errors over all sampled points)", {}};
  summary.columns = {"terrain",       "kind",          "triangles",     "cells",
                     "backend",       "voxel_size",    "reference",     "status",
                     "points",        "sign_errors",   "build_s",       "memory_mib",    "rss_delta_mib", "build_peak_rss_mib", "qps_1t",
                     "qps_2t",        "value_err_max", "value_err_p95", "value_err_mean",
                     "grad_angle_p50_deg", "grad_angle_p95_deg", "grad_angle_mean_deg",
                     "grad_angle_max_deg"};
  summary.timing_columns = {"build_s", "rss_delta_mib", "build_peak_rss_mib", "qps_1t", "qps_2t"};
  Table by_band{"errors_by_band", "Errors per distance band (reference phi)", {}};
  by_band.columns = {"terrain",       "backend",       "voxel_size",     "band",
                     "points",        "value_err_max", "value_err_p95",  "value_err_mean",
                     "grad_angle_p50_deg", "grad_angle_p95_deg", "grad_angle_mean_deg",
                     "grad_angle_max_deg"};

  nlohmann::json config = {{"quick", o.quick},           {"points", num_points},
                           {"voxel_sizes", voxels},      {"seed", o.seed},
                           {"vdb_coarse_voxel_sizes", coarse_voxels},
                           {"vdb_far_voxel_size", coarse_defaults.vdb_far_voxel_size},
                           {"vdb_far_exterior_band", coarse_defaults.vdb_far_exterior_band},
                           {"exterior_reach", exterior_reach}, {"interior_depth", interior_depth},
                           {"vdb_bands", "library defaults, at least 3.5 voxels"},
                           {"threads", {1, 2}},          {"min_seconds", min_seconds},
                           {"max_voxels", o.max_voxels},
                           {"only_backends", o.only_backends},
                           {"terrains", nlohmann::json::array()},
                           {"skipped", nlohmann::json::array()}};

  std::map<std::string, SloppyReference> sloppy;
  for (const auto& named : terrains_for(o, sloppy)) {
    const Terrain& terrain = named.terrain;
    const bool is_hf = terrain.heightfield.has_value();
    const bool is_scene = named.kind == "scene";
    const auto sloppy_it = sloppy.find(named.name);
    const bool is_sloppy = sloppy_it != sloppy.end();
    const std::string reference_backend =
        is_hf ? "heightfield"
              : (is_scene ? "primitives" : (is_sloppy ? "expected" : "mesh-exact"));
    std::cerr << "[compare_sdf_backends] " << named.name << ": "
              << terrain.mesh.triangles.size() << " triangles\n";
    config["terrains"].push_back(named.name);

    Stopwatch ref_clock;
    std::shared_ptr<const SignedDistance> reference;
    if (is_sloppy) {
      reference = sloppy_it->second.expected;
    } else {
      SdfOptions ref_options;
      ref_options.backend = reference_backend;
      reference = make_signed_distance(terrain, ref_options);
    }
    const double ref_build = ref_clock.seconds();
    // A sloppy file's bounding box is the file's own (no heightfield walls or floor to avoid);
    // points near its defect have no expected answer.
    auto points = sample_points_near_surface(terrain, *reference, num_points, -interior_depth,
                                             exterior_reach, o.seed,
                                             is_sloppy ? -2 * exterior_reach : 1.05);
    if (is_sloppy)
      points.erase(std::remove_if(points.begin(), points.end(), sloppy_it->second.near_defect),
                   points.end());
    const auto ordered = morton_ordered(points);
    const Evaluation ref_eval = evaluate(*reference, points);

    std::vector<BackendRun> runs;
    if (is_hf) runs.push_back({"heightfield", 0.0});
    if (is_scene) runs.push_back({"primitives", 0.0});
    // Active voxels ~ surface area x band thickness / voxel^3: skip grids too big to build here.
    const double area = surface_area(terrain.mesh);
    auto add_vdb = [&](const std::string& backend, double v) {
      const SdfOptions vo = backend_options(backend, v);
      double estimate = area * (vo.exterior_band + vo.interior_band + 2 * v) / (v * v * v);
      if (vo.vdb_far_field == "coarse") {
        const double c = vo.vdb_far_voxel_size;
        estimate += area * (vo.vdb_far_exterior_band + 5 * c) / (c * c * c);
      }
      if (estimate > o.max_voxels) {
        std::cerr << "  " << backend << " " << v << ": skipped (about " << estimate
                  << " voxels > --max-voxels)\n";
        config["skipped"].push_back({{"terrain", named.name}, {"backend", backend},
                                     {"voxel_size", v}, {"estimated_voxels", estimate}});
        return;
      }
      runs.push_back({backend, v});
    };
    for (double v : voxels) add_vdb("vdb", v);
    for (double v : coarse_voxels) add_vdb("vdb-coarse", v);
    runs.push_back({"mesh-exact", 0.0});
    runs.push_back({"embree", 0.0});

    for (const auto& r : runs) {
      if (!o.only_backends.empty() &&
          std::find(o.only_backends.begin(), o.only_backends.end(), r.backend) ==
              o.only_backends.end())
        continue;
      std::shared_ptr<const SignedDistance> sdf;
      double build_s = 0, rss_delta = 0, build_peak = 0;
      if (r.backend == reference_backend) {
        sdf = reference;
        build_s = ref_build;
      } else {
        // The library's vdb defaults: thin bands, exact (vdb-coarse: coarse) far field beyond.
        const SdfOptions options = backend_options(r.backend, r.voxel_size);
        const double rss_before = current_rss_mib();
        reset_peak_rss();
        Stopwatch clock;
        try {
          sdf = make_signed_distance(terrain, options);
        } catch (const std::invalid_argument& e) {
          // Refused (vdb: an open rim that bounds solid): a row that says why.
          std::cerr << "  " << r.backend << ": refused: " << e.what() << "\n";
          const double nan = std::nan("");
          summary.add_row({named.name, named.kind,
                           static_cast<std::int64_t>(terrain.mesh.triangles.size()),
                           std::int64_t{0}, r.backend, r.voxel_size, reference_backend,
                           "refused: " + std::string(e.what()), std::int64_t{0},
                           std::int64_t{0}, clock.seconds(), nan, nan, nan, nan, nan, nan, nan,
                           nan, nan, nan, nan, nan});
          continue;
        } catch (const std::exception& e) {
          std::cerr << "  " << r.backend << ": not available: " << e.what() << "\n";
          continue;
        }
        build_s = clock.seconds();
        rss_delta = current_rss_mib() - rss_before;
        build_peak = peak_rss_mib() - rss_before;
      }
      const Evaluation eval = evaluate(*sdf, points);
      const double qps1 = queries_per_second(*sdf, ordered, 1, min_seconds);
      const double qps2 = queries_per_second(*sdf, ordered, 2, min_seconds);
      const ErrorStats all = error_stats(eval, ref_eval, -interior_depth, exterior_reach + 1e-9);
      const std::int64_t cells =
          is_hf ? std::int64_t{terrain.heightfield->nx} * terrain.heightfield->ny : 0;
      summary.add_row({named.name, named.kind,
                       static_cast<std::int64_t>(terrain.mesh.triangles.size()), cells,
                       r.backend, r.voxel_size, reference_backend, std::string("ok"),
                       static_cast<std::int64_t>(all.count),
                       sign_errors(eval, ref_eval, r.backend.rfind("vdb", 0) == 0
                                                       ? r.voxel_size
                                                       : 1e-3),
                       build_s,
                       sdf->memory_bytes() / 1048576.0, rss_delta, build_peak, qps1, qps2, all.err_max,
                       all.err_p95, all.err_mean, all.angle_p50, all.angle_p95,
                       all.angle_mean, all.angle_max});
      for (const auto& band : bands(interior_depth)) {
        const ErrorStats s = error_stats(eval, ref_eval, band.lo, band.hi);
        by_band.add_row({named.name, r.backend, r.voxel_size, band.name,
                         static_cast<std::int64_t>(s.count), s.err_max, s.err_p95, s.err_mean,
                         s.angle_p50, s.angle_p95, s.angle_mean, s.angle_max});
      }
      std::cerr << "  " << r.backend << (r.voxel_size > 0 ? " " + std::to_string(r.voxel_size) : "")
                << ": build " << build_s << " s, " << qps1 << " q/s, err max " << all.err_max
                << "\n";
    }
  }
  auto fmt = [](double x) {
    std::ostringstream text;
    text << x;
    return text.str();
  };
  const std::string notes =
      "Errors are |phi - phi_ref| in metres against the exact reference (heightfield "
      "terrains: the analytic heightfield SDF; meshes: mesh-exact; sloppy meshes: the solid "
      "the file means, away from its defect; the generated level: primitives, whose depth "
      "inside overlapping solids is a lower bound) on points whose reference "
      "distance lies in [-" + std::to_string(interior_depth) + ", 1] m. sign_errors: points "
      "farther than 1 mm (vdb: one voxel) from the surface whose sign differs from the "
      "reference's. A refused row names the backend's reason. Gradient angle: degrees "
      "between gradients (90 where a backend returns a zero gradient). qps: value + gradient "
      "queries per second over the points in Morton order. build_peak_rss_mib: peak resident "
      "memory during the build above the resident memory before it (0 for the reference, built "
      "first). vdb-coarse: vdb with the coarse "
      "far field (a " + fmt(coarse_defaults.vdb_far_voxel_size) + " m level set out to " +
      fmt(coarse_defaults.vdb_far_exterior_band) + " m) beyond its band.";
  write_results(o.out, "compare_sdf_backends", config, {summary, by_band}, notes);
  std::cout << summary.to_markdown();
  return 0;
}

}  // namespace
}  // namespace motionopt::experiments

int main(int argc, char** argv) {
  motionopt::experiments::Options o;
  CLI::App app{"Compare the SDF backends: build time, memory, speed, accuracy."};
  app.add_option("--out", o.out, "output folder");
  app.add_flag("--quick", o.quick, "small terrains and sample counts (CI)");
  app.add_option("--points", o.points, "sample points per terrain");
  app.add_option("--voxel-sizes", o.voxel_sizes, "vdb voxel sizes in metres");
  app.add_option("--coarse-voxel-sizes", o.coarse_voxel_sizes,
                 "band voxel sizes of vdb-coarse (vdb with the coarse far field), metres; "
                 "default 0.05 (quick: the quick vdb voxel)");
  app.add_option("--min-seconds", o.min_seconds, "timing loop length per measurement");
  app.add_option("--seed", o.seed, "sampling seed");
  app.add_option("--terrains", o.only_terrains, "only these terrains (names)");
  app.add_option("--backends", o.only_backends,
                 "only these backends (vdb, vdb-coarse, mesh-exact, embree, ...); the reference "
                 "is built anyway");
  app.add_option("--max-voxels", o.max_voxels, "skip vdb grids estimated above this many voxels");
  app.add_option("--level-rubble", o.level_rubble,
                 "rubble solids of the generated level (default 110, quick 12)");
  CLI11_PARSE(app, argc, argv);
  return motionopt::experiments::run_reporting_errors(
      "compare_sdf_backends", [&] { return motionopt::experiments::run(o); });
}
