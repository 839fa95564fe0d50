// nonheightfield_terrain: optimize a walking motion on terrains a heightfield cannot hold
// (under a ledge, through a tunnel, under a bridge deck), once per SDF backend, and judge
// every result on the true mesh.
//
// The motion is PARC's sfu case input (a walk perturbed on purpose: lowered root, jittered
// joints), placed rigidly on each terrain's ground. The mesh backends see the real shape;
// "heightfield-envelope" sees the upper envelope of the mesh (what a heightfield can store:
// the ledge, tunnel roof or deck filled down to the ground). Penetration, contact gap and
// sliding are measured before and after with an exact SDF of the true mesh. "bridge-deck"
// (walking on the deck) is the control a heightfield represents correctly.
//
// Then the signs table: every mesh backend on sloppy and damaged files (tests/common/
// sloppy_meshes.h: non-manifold, duplicated, open, flipped) and on the generated MJCF level
// of overlapping solids (geometry/scene/generated_level.h), against the expected answer:
// wrong signs off the surface (beyond 1 mm, vdb beyond a voxel) and away from each file's
// defect, and the largest error outside (the primitives backend, the analytic union, is the
// level's reference; the curved solids are inscribed within 0.5 mm).
//
// The same walk is also optimized on those files and on the generated level, once per exact
// backend (and vdb where it takes the file), and judged against the answer expected there:
// the solid each file means (the unit-box files scaled to a 4 m x 4 m x 0.4 m platform), the
// level's analytic union (primitives).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include <CLI/CLI.hpp>

#include "experiments/programs/expected_sdf.h"
#include "experiments/programs/experiment_motions.h"
#include "experiments/programs/experiment_output.h"
#include "experiments/programs/experiment_terrains.h"
#include "geometry/heightfield_sdf.h"
#include "geometry/procedural_terrain.h"
#include "geometry/scene/generated_level.h"
#include "geometry/scene/mjcf_scene.h"
#include "geometry/sdf_factory.h"
#include "kinematics/forward_kinematics.h"
#include "optim/motion_problem.h"
#include "tests/common/sloppy_meshes.h"

namespace motionopt::experiments {
namespace {

struct Options {
  std::string out = "results/nonheightfield_terrain";
  bool quick = false;
  int iters = 0;
  int threads = 0;
  double envelope_dx = 0.05;
  double vdb_voxel = 0.05;
  std::vector<std::string> backends;
  int sign_points = 0;
  int level_rubble = 0;
};

struct Scene {
  std::string name;
  TriangleMesh mesh;
  double yaw;               // applied to the motion (sfu walks along +y)
  Eigen::Vector2d start;    // first root position, xy
  double ground;            // height of the surface walked on
};

// Height of the character: highest minus lowest body point over the motion.
double character_height(const Model& model, const BodyPoints& points, const MotionFrames& m) {
  BodyStates states;
  forward_kinematics(model, m, states);
  double lo = 1e300, hi = -1e300;
  for (int t = 0; t < m.num_frames(); ++t) {
    for (int b = 0; b < model.num_bodies(); ++b) {
      for (const auto& q : points[b]) {
        const double z = (states.rotation(t, b) * q + states.position(t, b)).z();
        lo = std::min(lo, z);
        hi = std::max(hi, z);
      }
    }
  }
  return hi - lo;
}

std::vector<Scene> scenes(double height) {
  StructureOptions o;  // 6 m x 4 m ground slab, top at z = 0
  std::vector<Scene> s;
  // Ledge slab over x in [-1.8, 1.8], y in [-1.2, 1.2]: walk along +y at x = 0.3 from outside
  // in under it.
  s.push_back({"ledge", overhang_ledge_mesh(o, height + 0.2, 0.2), 0.0, {0.3, -1.6}, 0.0});
  // Tunnel along x through a block x in [-3, 3], |y| < 2 on a 12 m x 5 m slab (the slab is
  // its floor, z = 0): walk along +x inside it.
  StructureOptions long_block;
  long_block.size_x = 12.0;  // the block is half as long as the slab
  long_block.size_y = 5.0;   // and 0.8 times as wide
  s.push_back({"tunnel", tunnel_mesh(long_block, 1.2, height + 0.25, height + 0.8), -M_PI / 2,
               {-1.0, 0.0}, 0.0});
  // Deck over x in [-2.1, 2.1], |y| < 0.75: walk along +y underneath it, across its width.
  const double clearance = height + 0.2, deck = 0.2;
  s.push_back({"bridge-under", bridge_mesh(o, clearance, deck, 1.5), 0.0, {0.0, -1.5}, 0.0});
  // Control: the same bridge walked on along +x (a heightfield represents the deck top).
  s.push_back({"bridge-deck", bridge_mesh(o, clearance, deck, 1.5), -M_PI / 2, {-1.2, 0.0},
               clearance + deck});
  return s;
}

// A terrain whose signs are checked: the expected signed distance at a point, and where
// no answer is expected (a file's defect).
struct SignCheck {
  std::string name;
  Terrain terrain;
  std::function<double(const Eigen::Vector3d&)> expected;
  std::function<bool(const Eigen::Vector3d&)> near_defect;
  Eigen::Vector3d lo, hi;
  bool open = false;  // vdb refuses it (an open rim that bounds solid)
};

std::vector<SignCheck> sign_checks(const std::string& level_dir, int rubble) {
  std::vector<SignCheck> out;
  std::vector<testing::SloppyMesh> meshes = testing::sloppy_meshes();
  for (testing::SloppyMesh& m : testing::damaged_meshes()) meshes.push_back(std::move(m));
  for (const testing::SloppyMesh& m : meshes) {
    const std::shared_ptr<const testing::SloppyMesh> mesh =
        std::make_shared<testing::SloppyMesh>(m);
    out.push_back({m.name, mesh_terrain(m.mesh, m.name),
                   [mesh](const Eigen::Vector3d& p) {
                     return testing::expected_signed_distance(*mesh, p);
                   },
                   m.near_defect, m.lo, m.hi, m.open});
  }
  LevelOptions level_options;
  level_options.rubble = rubble;
  level_options.hfield_and_mesh = false;  // analytic solids: primitives is the reference
  const GeneratedLevel level = write_generated_level(level_dir, level_options);
  motionopt::Scene scene = read_mjcf_scene(level.xml_path);
  const Terrain terrain = terrain_from_solids(std::move(scene.solids), "generated level");
  SdfOptions reference;
  reference.backend = "primitives";
  const std::shared_ptr<const SignedDistance> exact = make_signed_distance(terrain, reference);
  out.push_back({"generated level (" + std::to_string(rubble) + " rubble solids)", terrain,
                 [exact](const Eigen::Vector3d& p) { return exact->value(p); },
                 [](const Eigen::Vector3d&) { return false; }, Eigen::Vector3d(-6, -6, -0.3),
                 Eigen::Vector3d(6, 6, 1.5), false});
  return out;
}

// `m` with every coordinate multiplied by `scale` (what the file means scales with it).
testing::SloppyMesh scaled(testing::SloppyMesh m, const Eigen::Vector3d& scale) {
  for (TriangleMesh* mesh : {&m.mesh, &m.surface})
    for (Eigen::Vector3d& v : mesh->vertices) v = v.cwiseProduct(scale);
  const Eigen::Vector3d inverse = scale.cwiseInverse();
  m.inside = [inside = m.inside, inverse](const Eigen::Vector3d& p) {
    return inside(p.cwiseProduct(inverse));
  };
  m.near_defect = [near = m.near_defect, inverse](const Eigen::Vector3d& p) {
    return near(p.cwiseProduct(inverse));
  };
  m.lo = m.lo.cwiseProduct(scale);
  m.hi = m.hi.cwiseProduct(scale);
  return m;
}

// Where the walk goes on a sloppy file: centred on `center` (xy), heading `yaw` (sfu walks
// along +y). The unit-box files are scaled to a 4 m x 4 m x 0.4 m platform first.
struct FileWalk {
  std::string file;
  double yaw;
  Eigen::Vector2d center;
};

std::vector<FileWalk> file_walks() {
  const Eigen::Vector2d middle(2.0, 2.0);  // of the platform, and of the 4 m sheet
  return {// Diagonally from one box onto the other, across the edge they share.
          {"two boxes sharing an edge", -M_PI / 4, {4.0, 4.0}},
          {"a duplicated face", 0.0, middle},
          {"a dangling triangle", 0.0, middle},
          {"a fan of three faces on an edge", 0.0, middle},
          {"a terrain sheet with holes", 0.0, middle},  // between its two holes
          {"a closed mesh with one face missing", 0.0, middle},  // across the missing face
          {"duplicated triangles", 0.0, middle},
          // On the inside-out box (x 6-10 m, 0.24 m high).
          {"one component with flipped faces", 0.0, {8.0, 2.0}}};
}

// Height of the surface under (x, y): marching down from `top` until `sdf` is negative,
// then bisection.
double surface_height(const SignedDistance& sdf, const Eigen::Vector2d& xy, double top,
                      double bottom) {
  const double step = 0.01;
  for (double z = top; z > bottom; z -= step) {
    if (sdf.value({xy.x(), xy.y(), z - step}) >= 0) continue;
    double hi = z, lo = z - step;
    for (int i = 0; i < 40; ++i) {
      const double mid = 0.5 * (lo + hi);
      (sdf.value({xy.x(), xy.y(), mid}) < 0 ? lo : hi) = mid;
    }
    return hi;
  }
  throw std::runtime_error("no surface under the walk's start");
}

void check_signs(const SignCheck& check, const std::string& backend, double voxel, int count,
                 Table& table) {
  Stopwatch build;
  std::unique_ptr<SignedDistance> sdf;
  try {
    sdf = make_signed_distance(check.terrain, backend_options(backend, voxel));
  } catch (const std::invalid_argument& e) {
    if (!(check.open && backend == "vdb")) throw;
    table.add_row({check.name, backend, std::string("refused: needs a closed mesh"),
                   std::int64_t{0}, std::int64_t{0}, std::int64_t{0}, 0.0, build.seconds()});
    return;
  }
  const double seconds = build.seconds();
  const double margin = backend == "vdb" ? voxel : 1e-3;
  std::int64_t points = 0, inside = 0, wrong = 0;
  double outside_max = 0.0;
  for (const Eigen::Vector3d& p : testing::random_points(check.lo, check.hi, 4 * count, 31)) {
    if (points == count) break;
    if (check.near_defect(p)) continue;
    const double expected = check.expected(p);
    if (std::abs(expected) <= margin) continue;
    const double v = sdf->value(p);
    ++points;
    inside += expected < 0;
    wrong += (v < 0) != (expected < 0);
    if (expected > 0) outside_max = std::max(outside_max, std::abs(v - expected));
  }
  table.add_row({check.name, backend, std::string("ok"), points, inside, wrong, outside_max,
                 seconds});
  std::cerr << "  " << check.name << " / " << backend << ": " << wrong << " wrong signs of "
            << points << " points, outside max error " << outside_max << " m\n";
}

int run(const Options& o) {
  ThreadLimit limit(o.threads);
  const Model model = load_humanoid();
  const ParcCase sfu = load_parc_case(shared_dir() + "/parc/cases/sfu", model);
  const BodyPoints& points = sfu.body_points;
  const int iters = o.iters > 0 ? o.iters : (o.quick ? 100 : 300);
  std::vector<std::string> backends = o.backends;
  if (backends.empty()) {
    backends = {"heightfield-envelope", "vdb", "embree"};
    if (!o.quick) backends.push_back("mesh-exact");  // CGAL: ~50 us per point
  }
  const double height = character_height(model, points, sfu.input);

  nlohmann::json config = {{"quick", o.quick},
                           {"iterations", iters},
                           {"step_size", sfu.step_size},
                           {"weights", "parc/cases/sfu/weights.yaml, no body constraints"},
                           {"motion", "parc/cases/sfu input, placed rigidly"},
                           {"character_height_m", height},
                           {"envelope_dx", o.envelope_dx},
                           {"vdb_voxel_size", o.vdb_voxel},
                           {"backends", backends},
                           {"threads", o.threads},
                           {"refused", nlohmann::json::array()},
                           {"judged_with", "embree (exact closest point) on the true mesh; sloppy files: the "
                                           "solid each means; the generated level: primitives"}};

  Table summary{"summary", "Before and after optimization, judged on the true mesh",
                {"terrain", "backend", "iterations", "penetration_before", "penetration_after",
                 "max_depth_before", "max_depth_after", "inside_fraction_before",
                 "inside_fraction_after", "contact_gap_before", "contact_gap_after",
                 "sliding_before", "sliding_after", "total_start", "total_final",
                 "optimize_s"},
                {"optimize_s"}};
  Table per_frame{"per_frame", "Deepest penetration and contact gap per frame (m), true mesh",
                  {"terrain", "backend", "frame", "penetration_before", "penetration_after",
                   "contact_gap_before", "contact_gap_after"}};

  const BodyConstraints no_constraints;
  // One optimization per backend of the walk `motion` on `terrain`, judged with `judge`.
  auto run_walk = [&](const std::string& name, const Terrain& terrain,
                      const SignedDistance& judge, const MotionFrames& motion,
                      const std::vector<std::string>& walk_backends) {
    const ContactMeasures before = measure_contacts(model, points, motion, judge);
    std::cerr << "[nonheightfield_terrain] " << name << ": penetration before "
              << before.penetration_sum << "\n";

    for (const std::string& backend : walk_backends) {
      if (backend == "primitives" && terrain.solids.empty()) continue;  // scenes only
      std::unique_ptr<SignedDistance> sdf;
      if (backend == "heightfield-envelope") {
        sdf = std::make_unique<HeightfieldSignedDistance>(
            upper_envelope(terrain.mesh, o.envelope_dx));
      } else {
        try {
          sdf = make_signed_distance(terrain, backend_options(backend, o.vdb_voxel));
        } catch (const std::invalid_argument& e) {
          if (backend != "vdb") throw;
          // An open rim that bounds solid: OpenVDB's flood fill would leak through it.
          std::cerr << "  vdb: refused: " << e.what() << "\n";
          config["refused"].push_back({{"terrain", name}, {"backend", backend},
                                       {"reason", e.what()}});
          continue;
        }
      }
      MotionProblem problem(model, motion, points, sdf.get(), no_constraints, sfu.weights);
      const OptimizationResult r = optimize(problem, motion, iters, sfu.step_size);
      if (!r.error.empty()) {
        throw std::runtime_error(name + " / " + backend + ": " + r.error);
      }
      const ContactMeasures after = measure_contacts(model, points, r.motion, judge);
      summary.add_row({name, backend, std::int64_t{r.iterations}, before.penetration_sum,
                       after.penetration_sum, before.max_depth, after.max_depth,
                       before.penetrating_fraction, after.penetrating_fraction,
                       before.contact_gap_mean, after.contact_gap_mean, before.sliding_distance,
                       after.sliding_distance, r.initial.total(), r.final.total(), r.seconds});
      for (int t = 0; t < motion.num_frames(); ++t) {
        per_frame.add_row({name, backend, std::int64_t{t}, before.max_depth_per_frame[t],
                           after.max_depth_per_frame[t], before.contact_gap_per_frame[t],
                           after.contact_gap_per_frame[t]});
      }
      std::cerr << "  " << backend << ": penetration after " << after.penetration_sum
                << ", max depth " << after.max_depth << ", contact gap "
                << after.contact_gap_mean << "\n";
    }
  };
  for (const Scene& scene : scenes(height)) {
    const Terrain terrain = mesh_terrain(scene.mesh, scene.name);
    SdfOptions exact_options;
    exact_options.backend = "embree";
    const auto judge = make_signed_distance(terrain, exact_options);
    run_walk(scene.name, terrain, *judge,
             place_motion(sfu.input, scene.yaw, scene.start, scene.ground), backends);
  }

  // The sloppy files and the generated level: the exact backends (mesh-exact, CGAL, only in
  // the full run), and vdb where it takes the file (not in quick).
  const int rubble = o.level_rubble > 0 ? o.level_rubble : (o.quick ? 12 : 110);
  const std::string level_dir =
      (std::filesystem::temp_directory_path() /
       ("motionopt_nonheightfield_level_" + std::to_string(::getpid())))
          .string();
  const std::vector<SignCheck> checks = sign_checks(level_dir, rubble);
  std::filesystem::remove_all(level_dir);
  auto chosen = [&](std::vector<std::string> wanted) {
    if (!o.quick) wanted.insert(wanted.end(), {"mesh-exact", "vdb"});
    if (o.backends.empty()) return wanted;
    std::vector<std::string> kept;
    for (const std::string& b : wanted)
      if (std::find(o.backends.begin(), o.backends.end(), b) != o.backends.end())
        kept.push_back(b);
    return kept;
  };
  // The walk's displacement, first root to last (xy), before placement.
  const Eigen::Vector2d walk = (sfu.input.root_pos.back() - sfu.input.root_pos.front()).head<2>();
  auto placed = [&](const SignedDistance& judge, double yaw, const Eigen::Vector2d& center,
                    double top, double bottom) {
    const Eigen::Vector2d start = center - 0.5 * (Eigen::Rotation2Dd(yaw) * walk);
    return place_motion(sfu.input, yaw, start, surface_height(judge, start, top, bottom));
  };
  std::vector<testing::SloppyMesh> files = testing::sloppy_meshes();
  for (testing::SloppyMesh& m : testing::damaged_meshes()) files.push_back(std::move(m));
  for (const FileWalk& w : file_walks()) {
    const auto file = std::find_if(files.begin(), files.end(),
                                   [&](const testing::SloppyMesh& m) { return m.name == w.file; });
    if (file == files.end()) throw std::logic_error("no sloppy mesh named " + w.file);
    const bool sheet = w.file == "a terrain sheet with holes";
    const testing::SloppyMesh mesh =
        sheet ? *file : scaled(*file, Eigen::Vector3d(4.0, 4.0, 0.4));
    const ExpectedSignedDistance judge(mesh);
    const MotionFrames motion = placed(judge, w.yaw, w.center, mesh.hi.z(), mesh.lo.z());
    std::vector<std::string> walk_backends = chosen({"embree"});
    if (mesh.open)
      walk_backends.erase(std::remove(walk_backends.begin(), walk_backends.end(), "vdb"),
                          walk_backends.end());
    run_walk(w.file, mesh_terrain(mesh.mesh, w.file), judge, motion, walk_backends);
  }
  {
    // Through the rubble field (y from -5 to 0), along +y.
    const SignCheck& level = checks.back();
    SdfOptions exact_options;
    exact_options.backend = "primitives";
    const auto judge = make_signed_distance(level.terrain, exact_options);
    const Eigen::Vector2d start = Eigen::Vector2d(0.0, -2.5) - 0.5 * walk;  // on the floor
    run_walk(level.name, level.terrain, *judge, place_motion(sfu.input, 0.0, start, 0.0),
             chosen({"primitives", "embree"}));
  }

  const std::string notes =
      "penetration: sum over frames and points of max(0, -phi) on the true mesh (PARC's "
      "PENETRATION, m); max_depth: deepest point (m); inside_fraction: share of points with "
      "phi < 0; contact_gap: mean over body-frames labelled in contact (> 0.5) of "
      "max(0, min_p phi) (m); sliding: summed horizontal travel (m) of bodies in contact on "
      "consecutive frames. heightfield-envelope optimizes against the mesh's upper envelope "
      "(cells " + std::to_string(o.envelope_dx) + " m), the others against the mesh itself. "
      "On the sloppy files and the generated level the judge is the expected answer: the "
      "solid each file means (unit-box files scaled to 4 x 4 x 0.4 m), the level's analytic "
      "union; the walk starts on the surface under its first root (lowered as elsewhere).";

  Table signs{"signs",
              "Signs and outside distances against the expected answer, off the surface and "
              "away from each file's defect",
              {"terrain", "backend", "status", "points", "inside", "sign_errors",
               "outside_max_error", "build_s"},
              {"build_s"}};
  const int sign_points = o.sign_points > 0 ? o.sign_points : (o.quick ? 2000 : 20000);
  config["sign_points"] = sign_points;
  config["level_rubble"] = rubble;
  for (const SignCheck& check : checks) {
    for (const std::string backend : {"embree", "mesh-exact", "vdb"}) {
      if (!o.backends.empty() &&
          std::find(o.backends.begin(), o.backends.end(), backend) == o.backends.end())
        continue;
      check_signs(check, backend, o.vdb_voxel, sign_points, signs);
    }
  }
  write_results(o.out, "nonheightfield_terrain", config, {summary, per_frame, signs},
                notes + " signs: points off the surface (beyond 1 mm, vdb beyond a voxel) and "
                        "away from each file's defect; sign_errors against the solid the file "
                        "means; outside_max_error against the exact distance to the faces that "
                        "bound it (the generated level: the primitives backend, exact; its "
                        "curved solids are inscribed within 0.5 mm); vdb refuses open rims "
                        "that bound solid.");
  std::cout << summary.to_markdown() << signs.to_markdown();
  return 0;
}

}  // namespace
}  // namespace motionopt::experiments

int main(int argc, char** argv) {
  motionopt::experiments::Options o;
  CLI::App app{"Optimize motions under a ledge, through a tunnel and under a bridge, per backend."};
  app.add_option("--out", o.out, "output folder");
  app.add_flag("--quick", o.quick, "fewer iterations, no mesh-exact (CI)");
  app.add_option("--iters", o.iters, "Adam iterations (default 300, quick 100)");
  app.add_option("--threads", o.threads, "TBB threads (0: all)");
  app.add_option("--envelope-dx", o.envelope_dx, "cell size of the upper-envelope heightfield");
  app.add_option("--vdb-voxel", o.vdb_voxel, "vdb voxel size in metres");
  app.add_option("--backends", o.backends,
                 "backends: heightfield-envelope, vdb, embree, mesh-exact, primitives (scenes only)");
  app.add_option("--sign-points", o.sign_points,
                 "points per terrain in the signs table (default 20000, quick 2000)");
  app.add_option("--level-rubble", o.level_rubble,
                 "rubble solids of the generated level (default 110, quick 12)");
  CLI11_PARSE(app, argc, argv);
  return motionopt::experiments::run_reporting_errors(
      "nonheightfield_terrain", [&] { return motionopt::experiments::run(o); });
}
