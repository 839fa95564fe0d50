// The generated level (geometry/scene/generated_level.h) through the scene reader and the
// factory, against the generator's own solids at 100,000 random points farther than 1 mm
// from every solid's surface: primitives gets every sign right and equals the analytic
// union outside; the mesh backends, on the level as overlapping closed meshes, get every sign
// right too; vdb within one voxel outside.
// Scene vdb grids are cached by content: a changed PNG gives another grid.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <random>

#include "geometry/primitive_distance.h"
#include "geometry/scene/generated_level.h"
#include "geometry/scene/mjcf_scene.h"
#include "geometry/scene/png_gray.h"
#include "geometry/sdf_factory.h"
#include "geometry/solid_tessellation.h"
#include "geometry/vdb/vdb_signed_distance.h"
#include "tests/common/temp_dir.h"

namespace motionopt {
namespace {

using Eigen::Vector3d;

constexpr int kPoints = 100000;
constexpr double kMargin = 1e-3;

std::string temp_dir(const std::string& name) {
  return testing::fresh_temp_dir("level_" + name);
}

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Vector3d closest_on_triangle(const Vector3d& p, const Vector3d& a, const Vector3d& b,
                             const Vector3d& c) {
  const Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// The truth for one solid: analytic where it can be; for an hfield or a (convex) mesh, the
// exact distance to its triangles, signed by an exact inside test.
class TruthSolid {
 public:
  explicit TruthSolid(const Solid& s) : solid_(s) {
    if (is_analytic(s.type)) return;
    mesh_ = tessellate_solids({s});
    lo_ = hi_ = mesh_.vertices[0];
    for (const Vector3d& v : mesh_.vertices) {
      lo_ = lo_.cwiseMin(v);
      hi_ = hi_.cwiseMax(v);
    }
  }
  bool analytic() const { return is_analytic(solid_.type); }
  // A lower bound of |distance|: 0 for analytic solids, else the distance to the mesh's box.
  double lower_bound(const Vector3d& p) const {
    if (analytic()) return 0.0;
    return (p - p.cwiseMax(lo_).cwiseMin(hi_)).norm();
  }
  double distance(const Vector3d& p) const {
    if (analytic()) return solid_signed_distance(solid_, p, nullptr);
    double d = 1e300;
    for (const Eigen::Vector3i& t : mesh_.triangles)
      d = std::min(d, (p - closest_on_triangle(p, mesh_.vertices[t[0]], mesh_.vertices[t[1]],
                                               mesh_.vertices[t[2]]))
                          .norm());
    return inside(p) ? -d : d;
  }

 private:
  bool inside(const Vector3d& p) const {
    const Vector3d q = solid_.to_local(p);
    if (solid_.type == SolidType::kMesh) {  // convex: behind every face
      for (const Eigen::Vector3i& t : solid_.mesh->triangles) {
        const Vector3d& a = solid_.mesh->vertices[t[0]];
        const Vector3d n = (solid_.mesh->vertices[t[1]] - a).cross(solid_.mesh->vertices[t[2]] - a);
        if (n.dot(q - a) >= 0) return false;
      }
      return true;
    }
    // hfield: above the base, below MuJoCo's triangulated surface.
    const SolidHeightfield& hf = *solid_.heightfield;
    const Eigen::Vector4d& s = solid_.size;
    if (std::abs(q[0]) >= s[0] || std::abs(q[1]) >= s[1] || q[2] <= -s[3]) return false;
    const double fx = (q[0] + s[0]) / (2 * s[0]) * (hf.ncol - 1);
    const double fy = (q[1] + s[1]) / (2 * s[1]) * (hf.nrow - 1);
    const int c = std::min(static_cast<int>(fx), hf.ncol - 2);
    const int r = std::min(static_cast<int>(fy), hf.nrow - 2);
    const double u = fx - c, v = fy - r;
    const double h00 = hf.at(r, c), h11 = hf.at(r + 1, c + 1);
    // Below the diagonal (u >= v): triangle (r,c) (r,c+1) (r+1,c+1); above: (r,c) (r+1,c+1)
    // (r+1,c).
    const double h = u >= v ? h00 + u * (hf.at(r, c + 1) - h00) + v * (h11 - hf.at(r, c + 1))
                            : h00 + v * (hf.at(r + 1, c) - h00) + u * (h11 - hf.at(r + 1, c));
    return q[2] < h * s[2];
  }

  Solid solid_;
  TriangleMesh mesh_;
  Vector3d lo_, hi_;
};

struct Sample {
  std::vector<Vector3d> points;
  std::vector<double> truth;    // signed distance to the union (exact outside)
  std::vector<double> nearest;  // distance to the nearest surface of any solid
};

// Random points in the level's box, kept when farther than kMargin from every surface.
Sample sample_level(const std::vector<Solid>& solids) {
  std::vector<TruthSolid> truth(solids.begin(), solids.end());
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> x(-6.0, 6.0), z(-0.3, 1.5);
  Sample s;
  while (static_cast<int>(s.points.size()) < kPoints) {
    const Vector3d p(x(rng), x(rng), z(rng));
    double best = 1e300, nearest = 1e300;
    for (const TruthSolid& t : truth) {
      if (!t.analytic()) continue;
      const double d = t.distance(p);
      best = std::min(best, d);
      nearest = std::min(nearest, std::abs(d));
    }
    for (const TruthSolid& t : truth) {  // the meshes only where they can matter
      const double bound = t.lower_bound(p);
      if (t.analytic() || (bound >= best && bound >= nearest)) continue;
      const double d = t.distance(p);
      best = std::min(best, d);
      nearest = std::min(nearest, std::abs(d));
    }
    if (nearest <= kMargin) continue;
    s.points.push_back(p);
    s.truth.push_back(best);
    s.nearest.push_back(nearest);
  }
  return s;
}

struct Errors {
  int sign = 0, inside = 0;
  int sign_beyond = 0;  // sign errors farther than `beyond` from every surface
  double max_outside_error = 0.0;
};

Errors compare(const SignedDistance& sdf, const Sample& s, double beyond = 0.0) {
  std::vector<double> values(s.points.size());
  sdf.query(s.points.data(), s.points.size(), values.data(), nullptr);
  Errors e;
  for (size_t i = 0; i < values.size(); ++i) {
    e.inside += s.truth[i] < 0;
    if ((values[i] < 0) != (s.truth[i] < 0)) {
      ++e.sign;
      e.sign_beyond += s.nearest[i] > beyond;
    }
    if (s.truth[i] > 0)
      e.max_outside_error = std::max(e.max_outside_error, std::abs(values[i] - s.truth[i]));
  }
  return e;
}

Terrain level_terrain(const GeneratedLevel& level) {
  Scene scene = read_mjcf_scene(level.xml_path);
  return terrain_from_solids(std::move(scene.solids), level.xml_path);
}

TEST(SceneLevel, PrimitivesExactAgainstTheAnalyticUnion) {
  const std::string dir = temp_dir("primitives");
  LevelOptions o;
  o.hfield_and_mesh = false;
  const GeneratedLevel level = write_generated_level(dir, o);
  SdfOptions options;
  options.backend = "primitives";
  const auto sdf = make_signed_distance(level_terrain(level), options);
  const Sample sample = sample_level(level.solids);
  const Errors e = compare(*sdf, sample);
  EXPECT_GT(e.inside, kPoints / 20);  // the level is not empty space
  EXPECT_EQ(e.sign, 0);
  EXPECT_LE(e.max_outside_error, 1e-9);
  std::filesystem::remove_all(dir);
}

// The mesh backends get the level as one mesh of overlapping closed solids (curved ones
// inscribed within max_sag = 0.5 mm, under the 1 mm margin): every sign right, outside within
// max_sag of the analytic union for the exact ones; vdb's signs are right beyond a voxel.
class MeshBackendOnLevel : public ::testing::TestWithParam<const char*> {};

TEST_P(MeshBackendOnLevel, SignsTheOverlappingSolids) {
  const std::string backend = GetParam();
  const std::string dir = temp_dir("mesh_" + backend);
  const GeneratedLevel level = write_generated_level(dir);
  const Terrain terrain = level_terrain(level);
  const Sample sample = sample_level(level.solids);
  const double sag = TessellationOptions().max_sag;
  SdfOptions options;
  options.backend = backend;
  const bool vdb = backend == "vdb";
  const auto start = std::chrono::steady_clock::now();
  const auto sdf = make_signed_distance(terrain, options);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const Errors e = compare(*sdf, sample, vdb ? options.voxel_size : 0.0);
  std::printf("%-10s built in %.1f s; sign errors %d (%d beyond %g m) of %d inside; outside "
              "max error %.3g m\n  %s\n",
              backend.c_str(), seconds, e.sign, e.sign_beyond, vdb ? options.voxel_size : 0.0,
              e.inside, e.max_outside_error, sdf->report().c_str());
  EXPECT_GT(e.inside, kPoints / 20);
  EXPECT_EQ(e.sign_beyond, 0);
  if (!vdb) {
    EXPECT_EQ(e.sign, 0);
  }
  // vdb: the scene's grid holds the union's exact value at every node, so outside it is within
  // sqrt(3)/2 voxel (a 1-Lipschitz function interpolated trilinearly); measured 0.40 voxel.
  // (Built from the tessellation by meshToVolume it was 1.26 voxels.)
  EXPECT_LE(e.max_outside_error, vdb ? options.voxel_size : sag + 1e-9);
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Backends, MeshBackendOnLevel,
                         ::testing::Values("embree", "mesh-exact", "vdb"),
                         [](const auto& info) {
                           std::string name = info.param;
                           name.erase(std::remove(name.begin(), name.end(), '-'), name.end());
                           return name;
                         });

TEST(SceneLevel, VdbGridsCachedByContent) {
  const std::string dir = temp_dir("cache");
  const GeneratedLevel level = write_generated_level(dir);
  SdfOptions options;
  options.backend = "vdb";
  options.voxel_size = 0.1;
  options.exterior_band = 0.3;
  options.interior_band = 0.3;
  options.cache_dir = dir + "/cache";
  auto grid = [&] {
    auto sdf = make_signed_distance(level_terrain(level), options);
    const auto* vdb = dynamic_cast<const VdbSignedDistance*>(sdf.get());
    EXPECT_NE(vdb, nullptr);
    return std::make_pair(vdb->loaded_from_cache(), vdb->cache_file());
  };
  const auto first = grid();
  EXPECT_FALSE(first.first);
  const auto second = grid();
  EXPECT_TRUE(second.first);
  EXPECT_EQ(second.second, first.second);
  // One pixel of the hfield's PNG changed: another grid.
  const std::string png = dir + "/assets/level_hfield.png";
  GrayImage image = read_gray_png(png);
  image.pixels[5] = static_cast<std::uint8_t>(image.pixels[5] ^ 0x10);
  write_gray_png(image, png);
  const auto third = grid();
  EXPECT_FALSE(third.first);
  EXPECT_NE(third.second, first.second);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace motionopt
