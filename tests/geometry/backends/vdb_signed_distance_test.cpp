#include "geometry/vdb/vdb_signed_distance.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <vector>

#include "geometry/embree/embree_signed_distance.h"
#include "tests/common/finite_difference.h"
#include "tests/geometry/backends/backend_test_meshes.h"
#include "tests/geometry/backends/sdf_contract.h"

namespace motionopt {
namespace {

using testing::random_points;

const Eigen::Vector3d kLo(0.0, 0.0, -0.3), kHi(1.0, 0.8, 0.2);

SdfOptions vdb_options(double voxel, double exterior, double interior) {
  SdfOptions o;
  o.backend = "vdb";
  o.voxel_size = voxel;
  o.exterior_band = exterior;
  o.interior_band = interior;
  return o;
}

TEST(VdbSignedDistance, StaysWithinOneVoxelOfTheExactDistanceAtTwoCentimetres) {
  const TriangleMesh mesh = testing::box_mesh(kLo, kHi);
  const VdbSignedDistance sdf(mesh, vdb_options(0.02, 0.16, 0.1), nullptr);
  int in_band = 0;
  double max_error = 0.0;
  for (const Eigen::Vector3d& p : random_points(kLo.array() - 0.2, kHi.array() + 0.2, 3000, 21)) {
    const double exact = testing::box_sdf(kLo, kHi, p);
    if (exact > 0.12 || exact < -0.06) continue;  // the trusted band, less a stencil
    ++in_band;
    const double v = sdf.value(p);
    max_error = std::max(max_error, std::abs(v - exact));
  }
  EXPECT_GT(in_band, 1000);
  EXPECT_LE(max_error, 0.02);
}

TEST(VdbSignedDistance, GradientIsTheGradientOfTheInterpolatedValue) {
  const TriangleMesh sphere = testing::icosphere_mesh(Eigen::Vector3d(0.5, 0.4, 0.3), 0.4, 3);
  const VdbSignedDistance sdf(sphere, vdb_options(0.02, 0.1, 0.1), nullptr);
  const EmbreeSignedDistance exact(sphere);
  double min_cos = 1.0, sum_cos = 0.0;
  const double h = 1e-7;
  int checked = 0;
  for (const Eigen::Vector3d& p :
       random_points(Eigen::Vector3d(0, 0, -0.2), Eigen::Vector3d(1, 0.8, 0.8), 2000, 22)) {
    double v;
    Eigen::Vector3d g;
    sdf.query(&p, 1, &v, &g);
    if (std::abs(v) > 0.06) continue;
    const Eigen::Vector3d fd = testing::central_difference_3d(
        [&](const Eigen::Vector3d& x) { return sdf.value(x); }, p, h);
    ++checked;
    // Float voxel values: the difference quotient carries ~1e-9 / 1e-7 of noise.
    EXPECT_NEAR((g - fd).norm(), 0.0, 1e-3) << p.transpose();
    // And it points about like the exact gradient.
    double ve;
    Eigen::Vector3d ge;
    exact.query(&p, 1, &ve, &ge);
    const double c = g.normalized().dot(ge);
    min_cos = std::min(min_cos, c);
    sum_cos += c;
  }
  EXPECT_GT(checked, 100);
  std::printf(
      "vdb gradient vs exact on a sphere of 1280 triangles, 2 cm voxels: mean angle %.2f "
      "deg, max %.2f deg\n",
      std::acos(std::min(1.0, sum_cos / checked)) * 180 / M_PI, std::acos(min_cos) * 180 / M_PI);
  EXPECT_GT(sum_cos / checked, std::cos(3.0 * M_PI / 180));
  EXPECT_GT(min_cos, std::cos(25.0 * M_PI / 180));
}

TEST(VdbSignedDistance, FarFieldAnswersBeyondTheBand) {
  const TriangleMesh mesh = testing::box_mesh(kLo, kHi);
  auto exact = std::make_shared<EmbreeSignedDistance>(mesh);
  const VdbSignedDistance with(mesh, vdb_options(0.02, 0.1, 0.1), exact);
  const VdbSignedDistance without(mesh, vdb_options(0.02, 0.1, 0.1), nullptr);
  EXPECT_NEAR(with.exterior_limit(), 0.08, 1e-6);
  // 1 m above the top face: exact value and gradient from the far field.
  const Eigen::Vector3d high(0.5, 0.4, kHi.z() + 1.0);
  double v;
  Eigen::Vector3d g;
  with.query(&high, 1, &v, &g);
  EXPECT_EQ(v, exact->value(high));
  EXPECT_NEAR((g - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12);
  // Deep inside (0.25 m below the top, interior band 0.1 m): exact too.
  const Eigen::Vector3d deep(0.5, 0.4, kHi.z() - 0.25);
  EXPECT_NEAR(with.value(deep), -0.25, 1e-12);
  // Without a far field the value is clamped at the band and the gradient vanishes.
  without.query(&high, 1, &v, &g);
  EXPECT_NEAR(v, 0.1, 1e-6);
  EXPECT_EQ(g.norm(), 0.0);
  // Across the switch the two agree within a voxel.
  for (double z = kHi.z() + 0.05; z < kHi.z() + 0.12; z += 0.001) {
    const Eigen::Vector3d p(0.37, 0.41, z);
    EXPECT_NEAR(with.value(p), z - kHi.z(), 0.02) << z;
  }
}

TEST(VdbSignedDistance, WithoutAFarFieldFarPointsGetTheBandAndNonFiniteOnesNaN) {
  const VdbSignedDistance sdf(testing::box_mesh(kLo, kHi), vdb_options(0.02, 0.1, 0.1), nullptr);
  // A few metres away and a billion voxels away: the same clamped band value.
  const Eigen::Vector3d points[] = {{5.0, 0.4, 0.3}, {1e12, 0.4, -4e11}, {-3e10, 2e11, 7e9}};
  double values[3];
  Eigen::Vector3d gradients[3];
  sdf.query(points, 3, values, gradients);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(values[k], 0.1, 1e-6) << points[k].transpose();
    EXPECT_EQ(gradients[k].norm(), 0.0) << points[k].transpose();
  }
  testing::expect_nan_at_non_finite_points(sdf, Eigen::Vector3d(0.5, 0.4, 0.3));
}

TEST(VdbSignedDistance, NonFinitePointsGetNaNWithAFarFieldToo) {
  const TriangleMesh mesh = testing::box_mesh(kLo, kHi);
  const VdbSignedDistance sdf(mesh, vdb_options(0.02, 0.1, 0.1),
                              std::make_shared<EmbreeSignedDistance>(mesh));
  testing::expect_nan_at_non_finite_points(sdf, Eigen::Vector3d(0.5, 0.4, 0.3));
}

TEST(VdbSignedDistance, CachesGridsKeyedByMeshAndSettings) {
  const std::filesystem::path dir =
      std::filesystem::path(MOTIONOPT_BINARY_DIR) / "test-vdb-cache" /
      std::to_string(::testing::UnitTest::GetInstance()->random_seed());
  std::filesystem::remove_all(dir);
  const TriangleMesh mesh = testing::box_mesh(kLo, kHi);
  SdfOptions o = vdb_options(0.04, 0.2, 0.12);
  o.cache_dir = dir.string();
  const VdbSignedDistance first(mesh, o, nullptr);
  EXPECT_FALSE(first.loaded_from_cache());
  ASSERT_TRUE(std::filesystem::exists(first.cache_file())) << first.cache_file();
  const VdbSignedDistance second(mesh, o, nullptr);
  EXPECT_TRUE(second.loaded_from_cache());
  EXPECT_EQ(first.cache_file(), second.cache_file());
  for (const Eigen::Vector3d& p : random_points(kLo.array() - 0.2, kHi.array() + 0.2, 500, 23)) {
    double v1, v2;
    Eigen::Vector3d g1, g2;
    first.query(&p, 1, &v1, &g1);
    second.query(&p, 1, &v2, &g2);
    EXPECT_EQ(v1, v2);
    EXPECT_EQ(g1, g2);
  }
  SdfOptions finer = o;
  finer.voxel_size = 0.03;
  const VdbSignedDistance third(mesh, finer, nullptr);
  EXPECT_FALSE(third.loaded_from_cache());
  EXPECT_NE(third.cache_file(), first.cache_file());
  TriangleMesh moved = mesh;
  moved.vertices[0].x() -= 0.01;
  const VdbSignedDistance fourth(moved, o, nullptr);
  EXPECT_FALSE(fourth.loaded_from_cache());
  std::filesystem::remove_all(dir);
}

TEST(VdbSignedDistance, OpensItsCachedGridFileWithoutTheMesh) {
  const std::filesystem::path dir =
      std::filesystem::path(MOTIONOPT_BINARY_DIR) / "test-vdb-open" /
      std::to_string(::testing::UnitTest::GetInstance()->random_seed());
  std::filesystem::remove_all(dir);
  // Off the origin, so a file that lost the mesh's placement would read shifted values.
  const Eigen::Vector3d lo(3.1, -2.2, 0.7), hi(4.0, -1.5, 1.1);
  const TriangleMesh mesh = testing::box_mesh(lo, hi);
  SdfOptions o = vdb_options(0.03, 0.15, 0.12);
  o.cache_dir = dir.string();
  const VdbSignedDistance built(mesh, o, std::make_shared<EmbreeSignedDistance>(mesh));
  const VdbSignedDistance clamped(mesh, o, nullptr);  // the cache entry, no far field
  const std::unique_ptr<VdbSignedDistance> opened =
      VdbSignedDistance::open_grid_file(built.cache_file());
  EXPECT_TRUE(opened->loaded_from_cache());
  EXPECT_EQ(opened->cache_file(), built.cache_file());
  EXPECT_EQ(opened->exterior_limit(), built.exterior_limit());
  EXPECT_EQ(opened->interior_limit(), built.interior_limit());
  EXPECT_EQ(opened->active_voxel_count(), built.active_voxel_count());
  int in_band = 0;
  for (const Eigen::Vector3d& p : random_points(lo.array() - 0.4, hi.array() + 0.4, 4000, 24)) {
    double v, vb, vc;
    Eigen::Vector3d g, gb, gc;
    opened->query(&p, 1, &v, &g);
    built.query(&p, 1, &vb, &gb);
    clamped.query(&p, 1, &vc, &gc);
    // Everywhere as the backend without a far field; in the band as the one with it.
    EXPECT_EQ(v, vc) << p.transpose();
    EXPECT_EQ(g, gc) << p.transpose();
    // Trusted band less a stencil diagonal (2 voxels): the grid answers for both.
    if (v < built.exterior_limit() - 0.06 && v > -built.interior_limit() + 0.06) {
      ++in_band;
      EXPECT_EQ(v, vb) << p.transpose();
      EXPECT_EQ(g, gb) << p.transpose();
    }
  }
  EXPECT_GT(in_band, 200);
  // Beyond the band: the band value, gradient zero.
  double far;
  Eigen::Vector3d far_gradient;
  const Eigen::Vector3d far_point(20.0, 0.0, 0.0);
  opened->query(&far_point, 1, &far, &far_gradient);
  EXPECT_NEAR(far, 0.15, 1e-6);
  EXPECT_NEAR(far_gradient.norm(), 0.0, 1e-12);
  testing::expect_nan_at_non_finite_points(*opened, (lo + hi) / 2);
  std::filesystem::remove_all(dir);
}

TEST(VdbSignedDistance, OpenGridFileNamesAFileThatIsNoGrid) {
  const std::filesystem::path file = std::filesystem::path(MOTIONOPT_BINARY_DIR) /
                                     ("test-vdb-not-a-grid-" + std::to_string(::getpid()) + ".vdb");
  { std::ofstream(file) << "not an OpenVDB file\n"; }
  try {
    VdbSignedDistance::open_grid_file(file.string());
    ADD_FAILURE() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
  EXPECT_THROW(VdbSignedDistance::open_grid_file(file.string() + ".missing"), std::runtime_error);
  std::filesystem::remove(file);
}

TEST(VdbSignedDistance, RejectsBadSettings) {
  const TriangleMesh mesh = testing::box_mesh(kLo, kHi);
  EXPECT_THROW(VdbSignedDistance(mesh, vdb_options(0.0, 0.1, 0.1), nullptr), std::invalid_argument);
  EXPECT_THROW(VdbSignedDistance(mesh, vdb_options(0.02, 0.05, 0.1), nullptr),
               std::invalid_argument);
  EXPECT_THROW(VdbSignedDistance(TriangleMesh{}, vdb_options(0.02, 0.1, 0.1), nullptr),
               std::invalid_argument);
}

TEST(VdbSignedDistance, NameAndMemory) {
  const VdbSignedDistance sdf(testing::box_mesh(kLo, kHi), vdb_options(0.05, 0.2, 0.2), nullptr);
  EXPECT_EQ(sdf.name(), "vdb");
  EXPECT_GT(sdf.active_voxel_count(), 1000u);
  EXPECT_GE(sdf.grid_memory_bytes(), 4 * sdf.active_voxel_count());
}

}  // namespace
}  // namespace motionopt

namespace motionopt {
namespace {

// A grid filled from solids' own SDFs (two overlapping boxes, Embree on each): the union's
// value at every node, so within sqrt(3)/2 voxel of min(box SDFs) wherever the grid answers;
// deep inside a box the leaves are inside tiles; cached by content key and boxes.
TEST(VdbSignedDistance, FilledFromSolidsHoldsTheUnionWithinHalfADiagonal) {
  const Eigen::Vector3d a_lo(0.0, 0.0, -0.6), a_hi(1.0, 0.8, 0.2);
  const Eigen::Vector3d b_lo(0.7, 0.5, -0.2), b_hi(1.4, 1.1, 0.5);
  auto part = [](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    return VdbSolid{lo, hi, std::make_shared<EmbreeSignedDistance>(testing::box_mesh(lo, hi))};
  };
  const std::vector<VdbSolid> solids = {part(a_lo, a_hi), part(b_lo, b_hi)};
  const std::filesystem::path dir =
      std::filesystem::path(MOTIONOPT_BINARY_DIR) / "test-vdb-solids" /
      std::to_string(::testing::UnitTest::GetInstance()->random_seed());
  std::filesystem::remove_all(dir);
  SdfOptions o = vdb_options(0.03, 0.15, 0.12);
  o.cache_dir = dir.string();
  const VdbSignedDistance sdf(solids, 17, o, nullptr);
  EXPECT_FALSE(sdf.loaded_from_cache());
  const double bound = 0.5 * std::sqrt(3.0) * o.voxel_size + 1e-6;
  int outside = 0, inside = 0;
  double max_error = 0.0;
  for (const Eigen::Vector3d& p : random_points(a_lo.array() - 0.2, b_hi.array() + 0.2, 4000, 31)) {
    const double exact = std::min(testing::box_sdf(a_lo, a_hi, p), testing::box_sdf(b_lo, b_hi, p));
    // Where all 8 nodes lie in the trusted band (less a voxel each side).
    if (exact > o.exterior_band - 2.8 * o.voxel_size ||
        exact < -(o.interior_band - 2.8 * o.voxel_size))
      continue;
    (exact > 0 ? outside : inside) += 1;
    max_error = std::max(max_error, std::abs(sdf.value(p) - exact));
  }
  EXPECT_GT(outside, 400);
  EXPECT_GT(inside, 100);
  EXPECT_LE(max_error, bound);
  // Deep inside box a (0.4 m below its top, beyond the interior band): an inside tile.
  EXPECT_LT(sdf.value(Eigen::Vector3d(0.3, 0.3, -0.3)), 0.0);

  const VdbSignedDistance cached(solids, 17, o, nullptr);
  EXPECT_TRUE(cached.loaded_from_cache());
  EXPECT_EQ(cached.cache_file(), sdf.cache_file());
  for (const Eigen::Vector3d& p : random_points(a_lo, b_hi, 300, 32))
    EXPECT_EQ(cached.value(p), sdf.value(p));
  EXPECT_FALSE(VdbSignedDistance(solids, 18, o, nullptr).loaded_from_cache());
  std::vector<VdbSolid> moved = solids;
  moved[1].hi.x() += 0.01;
  EXPECT_FALSE(VdbSignedDistance(moved, 17, o, nullptr).loaded_from_cache());
  std::filesystem::remove_all(dir);
}

// Forwards to another SDF, counting the points asked; can hide its unsigned distances.
class ForwardingSdf : public SignedDistance {
 public:
  ForwardingSdf(std::shared_ptr<const SignedDistance> inner, bool with_unsigned)
      : inner_(std::move(inner)), with_unsigned_(with_unsigned) {}
  void query(const Eigen::Vector3d* points, std::size_t count, double* values,
             Eigen::Vector3d* gradients) const override {
    asked_ += count;
    inner_->query(points, count, values, gradients);
  }
  bool unsigned_distances(const Eigen::Vector3d* points, std::size_t count, double cap,
                          double* distances) const override {
    if (!with_unsigned_) return false;
    asked_ += count;
    return inner_->unsigned_distances(points, count, cap, distances);
  }
  std::string name() const override { return "forwarding"; }
  std::size_t memory_bytes() const override { return 0; }
  bool exact() const override { return inner_->exact(); }
  std::size_t asked() const { return asked_; }

 private:
  std::shared_ptr<const SignedDistance> inner_;
  bool with_unsigned_;
  mutable std::atomic<std::size_t> asked_{0};
};

// Every value of the grid, read at the voxel centres of a box (no far field: the grid's own).
std::vector<double> grid_values(const VdbSignedDistance& sdf, const Eigen::Vector3d& lo,
                                const Eigen::Vector3d& hi, double voxel) {
  std::vector<double> out;
  const Eigen::Vector3i n = ((hi - lo) / voxel).array().ceil().cast<int>();
  for (int x = 0; x <= n.x(); ++x)
    for (int y = 0; y <= n.y(); ++y)
      for (int z = 0; z <= n.z(); ++z)
        out.push_back(
            sdf.value(voxel * (Eigen::Vector3d(x, y, z) + (lo / voxel).array().floor().matrix())));
  return out;
}

// A mesh of rotated, overlapping closed boxes (no face on the grid's planes), with the parts the
// mesh path fills from: one per box, all answered by the union surface's SDF.
struct RotatedBoxes {
  TriangleMesh mesh;
  std::vector<Eigen::Vector3d> lo, hi;  // per box, vertex boxes
};
RotatedBoxes rotated_boxes() {
  RotatedBoxes out;
  const Eigen::Vector3d centres[3] = {{0.3, 0.3, 0.2}, {0.6, 0.4, 0.35}, {0.45, 0.7, 0.1}};
  for (int b = 0; b < 3; ++b) {
    TriangleMesh box =
        testing::box_mesh(Eigen::Vector3d(-0.25, -0.15, -0.1), Eigen::Vector3d(0.25, 0.15, 0.1));
    const Eigen::Matrix3d rotation =
        Eigen::AngleAxisd(0.4 + b, Eigen::Vector3d(1, 2 - b, 3).normalized()).toRotationMatrix();
    const int base = static_cast<int>(out.mesh.vertices.size());
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
    for (const Eigen::Vector3d& v : box.vertices) {
      out.mesh.vertices.push_back(centres[b] + rotation * v);
      lo = lo.cwiseMin(out.mesh.vertices.back());
      hi = hi.cwiseMax(out.mesh.vertices.back());
    }
    for (const Eigen::Vector3i& t : box.triangles)
      out.mesh.triangles.push_back(t + Eigen::Vector3i::Constant(base));
    out.lo.push_back(lo);
    out.hi.push_back(hi);
  }
  return out;
}

// Parts sharing one SDF evaluate it once per leaf; the grid is bit for bit the grid of parts
// with an SDF each (the same one behind distinct objects), which evaluate it once per part.
TEST(VdbSignedDistance, PartsSharingAnSdfEvaluateItOncePerLeafWithTheSameGrid) {
  const RotatedBoxes boxes = rotated_boxes();
  const auto union_sdf = std::make_shared<EmbreeSignedDistance>(boxes.mesh);
  const auto shared = std::make_shared<ForwardingSdf>(union_sdf, true);
  std::vector<VdbSolid> one_sdf, own_sdfs;
  std::vector<std::shared_ptr<ForwardingSdf>> owns;
  for (std::size_t b = 0; b < boxes.lo.size(); ++b) {
    one_sdf.push_back({boxes.lo[b], boxes.hi[b], shared});
    owns.push_back(std::make_shared<ForwardingSdf>(union_sdf, true));
    own_sdfs.push_back({boxes.lo[b], boxes.hi[b], owns.back()});
  }
  const SdfOptions o = vdb_options(0.02, 0.1, 0.08);
  const VdbSignedDistance deduped(one_sdf, 1, o, nullptr), separate(own_sdfs, 1, o, nullptr);
  const Eigen::Vector3d lo(-0.2, -0.2, -0.3), hi(1.1, 1.1, 0.7);
  EXPECT_EQ(grid_values(deduped, lo, hi, o.voxel_size),
            grid_values(separate, lo, hi, o.voxel_size));
  EXPECT_EQ(deduped.active_voxel_count(), separate.active_voxel_count());
  std::size_t separate_asked = 0;
  for (const auto& s : owns) separate_asked += s->asked();
  std::printf("points asked: %zu with one shared SDF, %zu with one per part\n", shared->asked(),
              separate_asked);
  EXPECT_LT(shared->asked(), separate_asked * 3 / 4);
}

// Unsigned distances signed by spreading give the grid of signed values at every voxel (here
// no voxel centre lies on a face, where the winding number is undefined).
TEST(VdbSignedDistance, SpreadSignsGiveTheGridOfSignedValues) {
  const RotatedBoxes boxes = rotated_boxes();
  const auto union_sdf = std::make_shared<EmbreeSignedDistance>(boxes.mesh);
  std::vector<VdbSolid> spread, signed_values;
  for (std::size_t b = 0; b < boxes.lo.size(); ++b) {
    spread.push_back({boxes.lo[b], boxes.hi[b], union_sdf});
    signed_values.push_back(
        {boxes.lo[b], boxes.hi[b], std::make_shared<ForwardingSdf>(union_sdf, false)});
  }
  const SdfOptions o = vdb_options(0.02, 0.1, 0.08);
  const VdbSignedDistance a(spread, 1, o, nullptr), b(signed_values, 1, o, nullptr);
  const Eigen::Vector3d lo(-0.2, -0.2, -0.3), hi(1.1, 1.1, 0.7);
  const std::vector<double> va = grid_values(a, lo, hi, o.voxel_size);
  const std::vector<double> vb = grid_values(b, lo, hi, o.voxel_size);
  EXPECT_EQ(va, vb);
  EXPECT_GT(a.active_voxel_count(), 10000u);
  EXPECT_GT(std::count_if(va.begin(), va.end(), [](double v) { return v < 0.0; }), 1000);
}

// Boxes touching face to face on a grid plane (stairs): voxel centres on the buried face
// are inside, though the winding number is undefined there.
TEST(VdbSignedDistance, VoxelsOnAFaceBuriedBetweenTouchingBoxesAreInside) {
  TriangleMesh mesh = testing::box_mesh(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.3, 0.6, 0.3));
  testing::append_box(mesh, Eigen::Vector3d(0.3, 0, 0), Eigen::Vector3d(0.6, 0.6, 0.5));
  const auto union_sdf = std::make_shared<EmbreeSignedDistance>(mesh);
  const std::vector<VdbSolid> parts = {
      {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.3, 0.6, 0.3), union_sdf},
      {Eigen::Vector3d(0.3, 0, 0), Eigen::Vector3d(0.6, 0.6, 0.5), union_sdf}};
  const SdfOptions o = vdb_options(0.02, 0.1, 0.1);
  const VdbSignedDistance sdf(parts, 1, o, nullptr);
  int checked = 0;
  for (double y = 0.04; y < 0.57; y += 0.02)
    for (double z = 0.04; z < 0.27; z += 0.02) {
      const Eigen::Vector3d p(0.3, y, z);  // on the buried face x = 0.3
      // The nearest boundary: the sides y = 0, 0.6, the floor z = 0 or the step's edge above.
      const double exact = -std::min({y, 0.6 - y, z, 0.3 - z});
      if (exact < -0.08) continue;  // the trusted interior band, less a voxel
      EXPECT_LT(sdf.value(p), 0.0) << p.transpose();
      EXPECT_NEAR(sdf.value(p), exact, o.voxel_size) << p.transpose();
      ++checked;
    }
  EXPECT_GT(checked, 50);
}

TEST(VdbSignedDistance, FilledFromSolidsRejectsBadSolids) {
  const SdfOptions o = vdb_options(0.05, 0.2, 0.2);
  auto box = std::make_shared<EmbreeSignedDistance>(testing::box_mesh(kLo, kHi));
  EXPECT_THROW(VdbSignedDistance({}, 0, o, nullptr), std::invalid_argument);
  EXPECT_THROW(VdbSignedDistance({VdbSolid{kLo, kHi, nullptr}}, 0, o, nullptr),
               std::invalid_argument);
  const Eigen::Vector3d inf = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  EXPECT_THROW(VdbSignedDistance({VdbSolid{-inf, inf, box}}, 0, o, nullptr), std::invalid_argument);
  EXPECT_THROW(VdbSignedDistance({VdbSolid{kHi, kLo, box}}, 0, o, nullptr), std::invalid_argument);
  EXPECT_THROW(
      VdbSignedDistance({VdbSolid{kLo, kHi, box}}, 0, vdb_options(0.05, 0.1, 0.2), nullptr),
      std::invalid_argument);
}

}  // namespace
}  // namespace motionopt
