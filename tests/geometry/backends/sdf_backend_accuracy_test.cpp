// Every backend against the exact reference on points within 1 m of the surface: PARC's
// heightfields (reference: the exact heightfield SDF) and our meshes (reference: CGAL).
// Prints max and mean errors of values and gradient directions.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "geometry/cgal/cgal_signed_distance.h"
#include "geometry/embree/embree_signed_distance.h"
#include "geometry/heightfield_mesh.h"
#include "geometry/heightfield_sdf.h"
#include "geometry/procedural_terrain.h"
#include "geometry/sdf_factory.h"
#include "geometry/vdb/vdb_signed_distance.h"
#include "io/motion_file.h"
#include "kinematics/mjcf_loader.h"
#include "tests/common/finite_difference.h"
#include "tests/geometry/backends/backend_test_meshes.h"

namespace motionopt {
namespace {

constexpr double kVoxel = 0.02;

struct Errors {
  int points = 0, gradient_points = 0;
  double max_value = 0.0, sum_value = 0.0;
  double max_angle = 0.0, sum_angle = 0.0;  // degrees
  double mean_value() const { return sum_value / std::max(points, 1); }
  double mean_angle() const { return sum_angle / std::max(gradient_points, 1); }
};

// Points where the reference is smooth (its central difference has unit length and agrees
// with its gradient) count for gradient directions; every point counts for values.
Errors compare(const SignedDistance& backend, const SignedDistance& reference,
               const std::vector<Eigen::Vector3d>& points, const char* label) {
  Errors e;
  const double h = 1e-6;
  for (const Eigen::Vector3d& p : points) {
    double vr, vb;
    Eigen::Vector3d gr, gb;
    reference.query(&p, 1, &vr, &gr);
    backend.query(&p, 1, &vb, &gb);
    ++e.points;
    e.max_value = std::max(e.max_value, std::abs(vb - vr));
    e.sum_value += std::abs(vb - vr);
    const Eigen::Vector3d fd = testing::central_difference_3d(
        [&](const Eigen::Vector3d& x) { return reference.value(x); }, p, h);
    if (std::abs(vr) < 1e-3 || (fd - gr).norm() > 1e-4) continue;
    const double angle =
        std::acos(std::clamp(gb.normalized().dot(gr.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
    ++e.gradient_points;
    e.max_angle = std::max(e.max_angle, angle);
    e.sum_angle += angle;
  }
  std::printf(
      "%-40s %-10s %5d pts: |dphi| max %.2e mean %.2e m; grad angle (%d pts) max %.2e "
      "mean %.2e deg\n",
      label, backend.name().c_str(), e.points, e.max_value, e.mean_value(), e.gradient_points,
      e.max_angle, e.mean_angle());
  return e;
}

// Random points in the box whose reference phi lies in [min_phi, max_phi].
std::vector<Eigen::Vector3d> near_surface_points(const SignedDistance& reference,
                                                 const Eigen::Vector3d& lo,
                                                 const Eigen::Vector3d& hi, int count,
                                                 double min_phi, double max_phi,
                                                 std::uint64_t seed) {
  std::vector<Eigen::Vector3d> out;
  for (const Eigen::Vector3d& p : testing::random_points(lo, hi, 200 * count, seed)) {
    const double v = reference.value(p);
    if (v <= max_phi && v >= min_phi) out.push_back(p);
    if (static_cast<int>(out.size()) == count) break;
  }
  return out;
}

Heightfield crop(const Heightfield& hf, int i0, int j0, int nx, int ny) {
  Heightfield out;
  out.nx = nx;
  out.ny = ny;
  out.dx = hf.dx;
  out.min_point = hf.min_point + Eigen::Vector2d(i0 * hf.dx, j0 * hf.dx);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) out.heights.push_back(hf.height(i0 + i, j0 + j));
  return out;
}

Heightfield parc_heightfield(const std::string& motion) {
  const std::string shared = MOTIONOPT_SHARED_DIR;
  const Model model = load_mjcf(shared + "/parc/humanoid.xml");
  const MotionFile file = read_motion_file(shared + "/parc/motions/" + motion, model);
  if (!file.terrain) throw std::runtime_error(motion + " has no terrain");
  return *file.terrain;
}

void check_heightfield_region(const Heightfield& region, const char* label) {
  const HeightfieldSignedDistance reference(region);
  const double floor_depth = 2.0;
  const TriangleMesh mesh = heightfield_to_mesh(region, floor_depth);
  double lo_h = 1e9, hi_h = -1e9;
  for (double h : region.heights) lo_h = std::min(lo_h, h), hi_h = std::max(hi_h, h);
  const Eigen::Vector3d lo(region.min_point.x() - 0.5 * region.dx - 0.3,
                           region.min_point.y() - 0.5 * region.dx - 0.3, lo_h - 0.5);
  const Eigen::Vector3d hi(lo.x() + region.nx * region.dx + 0.6,
                           lo.y() + region.ny * region.dx + 0.6, hi_h + 1.1);
  // phi >= -0.9: the mesh's floor (2 m below the lowest cell) is never the closest surface.
  const auto points = near_surface_points(reference, lo, hi, 1500, -0.9, 1.0, 31);
  ASSERT_GT(points.size(), 1000u);

  const EmbreeSignedDistance embree(mesh);
  const Errors e = compare(embree, reference, points, label);
  EXPECT_LT(e.max_value, 1e-9);
  EXPECT_LT(e.max_angle, 1e-3);
  const CgalSignedDistance cgal(mesh);
  const Errors c = compare(cgal, reference, points, label);
  EXPECT_LT(c.max_value, 1e-9);
  EXPECT_LT(c.max_angle, 1e-3);

  SdfOptions o;
  o.voxel_size = kVoxel;
  o.exterior_band = 0.1;
  o.interior_band = 0.06;
  const VdbSignedDistance vdb(mesh, o, std::make_shared<HeightfieldSignedDistance>(region));
  const Errors v = compare(vdb, reference, points, label);
  // Within one voxel everywhere (the far field is exact beyond the band).
  EXPECT_LE(v.max_value, kVoxel);
  EXPECT_LT(v.mean_value(), 0.25 * kVoxel);
  EXPECT_LT(v.mean_angle(), 5.0);
  // Near the surface, where the grid itself answers: still within one voxel.
  const auto in_band = near_surface_points(reference, lo, hi, 1000, -0.03, 0.05, 32);
  ASSERT_GT(in_band.size(), 500u);
  const Errors b = compare(vdb, reference, in_band, "  ... |phi| <= 5 cm (grid band)");
  EXPECT_LE(b.max_value, kVoxel);
  EXPECT_LT(b.mean_angle(), 5.0);
}

TEST(SdfBackendAccuracy, ParcTeaserTerrainRegion) {
  // 8 x 8 cells (3.2 m square) of TEASER_TERRAIN with 12 heights over 2.8 m.
  check_heightfield_region(crop(parc_heightfield("TEASER_TERRAIN.pkl"), 24, 44, 8, 8),
                           "TEASER_TERRAIN cells [24,32)x[44,52)");
}

TEST(SdfBackendAccuracy, ParcSfuTerrainRegion) {
  check_heightfield_region(crop(parc_heightfield("sfu.pkl"), 10, 4, 12, 12),
                           "sfu cells [10,22)x[4,16)");
}

void check_mesh(const TriangleMesh& mesh, const char* label) {
  const CgalSignedDistance reference(mesh);
  const EmbreeSignedDistance embree(mesh);  // fast, to pick the sample points
  Eigen::Vector3d lo = mesh.vertices[0], hi = mesh.vertices[0];
  for (const Eigen::Vector3d& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const auto points =
      near_surface_points(embree, lo.array() - 0.5, hi.array() + 1.0, 1000, -1.0, 1.0, 41);
  ASSERT_GT(points.size(), 500u);
  const Errors e = compare(embree, reference, points, label);
  EXPECT_LT(e.max_value, 1e-9);
  EXPECT_LT(e.max_angle, 1e-3);
  SdfOptions o;
  o.voxel_size = kVoxel;
  o.exterior_band = 0.1;
  o.interior_band = 0.06;
  const VdbSignedDistance vdb(mesh, o, std::make_shared<EmbreeSignedDistance>(mesh));
  const Errors v = compare(vdb, reference, points, label);
  EXPECT_LE(v.max_value, kVoxel);
  EXPECT_LT(v.mean_angle(), 5.0);
  const auto in_band =
      near_surface_points(embree, lo.array() - 0.5, hi.array() + 1.0, 500, -0.03, 0.05, 42);
  const Errors b = compare(vdb, reference, in_band, "  ... |phi| <= 5 cm (grid band)");
  EXPECT_LE(b.max_value, kVoxel);
  EXPECT_LT(b.mean_angle(), 5.0);
}

TEST(SdfBackendAccuracy, LPrismMesh) {
  check_mesh(testing::l_prism_mesh(Eigen::Vector3d(-0.3, 0.2, 0.1)), "L prism (concave edge)");
}

TEST(SdfBackendAccuracy, OverhangLedgeMesh) {
  StructureOptions s;
  s.size_x = 3.0;
  s.size_y = 2.0;
  s.slab_depth = 0.3;
  check_mesh(overhang_ledge_mesh(s, 0.8, 0.2), "overhang ledge");
}

TEST(SdfBackendAccuracy, TunnelMesh) {
  StructureOptions s;
  s.size_x = 3.0;
  s.size_y = 3.0;
  s.slab_depth = 0.3;
  check_mesh(tunnel_mesh(s, 1.0, 1.2, 1.6), "tunnel");
}

TEST(SdfBackendAccuracy, BridgeMesh) {
  StructureOptions s;
  s.size_x = 3.0;
  s.size_y = 2.0;
  s.slab_depth = 0.3;
  check_mesh(bridge_mesh(s, 0.8, 0.2, 1.0), "bridge");
}

TEST(SdfBackendAccuracy, SmoothSphere) {
  check_mesh(testing::icosphere_mesh(Eigen::Vector3d(0.2, 0.1, 0.3), 0.6, 4), "icosphere (5120)");
}

}  // namespace
}  // namespace motionopt
