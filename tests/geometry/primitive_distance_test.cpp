// Analytic solid distances against brute force (dense surface samples), their closest points
// on the surface, and their gradients against central differences; the primitives union
// against the minimum over all solids; the tessellation against the analytic surfaces.
#include "geometry/primitive_distance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "geometry/ellipsoid_distance.h"
#include "geometry/mesh_check.h"
#include "geometry/primitives_signed_distance.h"
#include "geometry/solid_tessellation.h"
#include "tests/common/finite_difference.h"

namespace motionopt {
namespace {

using Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

Solid make(SolidType type, Eigen::Vector4d size, Vector3d pos = Vector3d(0.3, -0.2, 0.5),
           Eigen::Quaterniond rot =
               Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()))) {
  Solid s;
  s.type = type;
  s.size = size;
  s.pos = pos;
  s.rot = rot;
  s.name = solid_type_name(type);
  return s;
}

std::vector<Solid> one_of_each() {
  return {make(SolidType::kBox, {0.5, 0.3, 0.2, 0}),
          make(SolidType::kSphere, {0.4, 0, 0, 0}),
          make(SolidType::kCapsule, {0.2, 0.5, 0, 0}),
          make(SolidType::kCylinder, {0.3, 0.4, 0, 0}),
          make(SolidType::kEllipsoid, {0.6, 0.35, 0.2, 0}),
          make(SolidType::kPlane, {0.8, 0.5, 0, 0}),
          make(SolidType::kPlane, {0, 0, 1, 0})};
}

// Points on the solid's surface, in the solid's frame, no two farther apart than ~spacing.
std::vector<Vector3d> surface_samples(const Solid& s, double spacing) {
  std::vector<Vector3d> out;
  auto box_faces = [&](const Vector3d& lo, const Vector3d& hi) {
    for (int axis = 0; axis < 3; ++axis)
      for (double side : {lo[axis], hi[axis]}) {
        const int a = (axis + 1) % 3, b = (axis + 2) % 3;
        const int na = static_cast<int>(std::ceil((hi[a] - lo[a]) / spacing));
        const int nb = static_cast<int>(std::ceil((hi[b] - lo[b]) / spacing));
        for (int i = 0; i <= na; ++i)
          for (int j = 0; j <= nb; ++j) {
            Vector3d q;
            q[axis] = side;
            q[a] = lo[a] + (hi[a] - lo[a]) * i / na;
            q[b] = lo[b] + (hi[b] - lo[b]) * j / nb;
            out.push_back(q);
          }
      }
  };
  const Eigen::Vector4d& z = s.size;
  if (s.type == SolidType::kBox) {
    box_faces(-z.head<3>(), z.head<3>());
  } else if (s.type == SolidType::kPlane) {
    box_faces(Vector3d(-z[0], -z[1], -kPlaneSolidDepth), Vector3d(z[0], z[1], 0.0));
  } else if (s.type == SolidType::kCylinder) {
    const int around = static_cast<int>(std::ceil(2 * kPi * z[0] / spacing));
    const int along = static_cast<int>(std::ceil(2 * z[1] / spacing));
    const int radial = static_cast<int>(std::ceil(z[0] / spacing));
    for (int i = 0; i < around; ++i) {
      const double t = 2 * kPi * i / around;
      for (int j = 0; j <= along; ++j)
        out.push_back(
            Vector3d(z[0] * std::cos(t), z[0] * std::sin(t), -z[1] + 2 * z[1] * j / along));
      for (int k = 0; k <= radial; ++k)
        for (double h : {-z[1], z[1]})
          out.push_back(
              Vector3d(z[0] * k / radial * std::cos(t), z[0] * k / radial * std::sin(t), h));
    }
  } else {
    TessellationOptions o;
    o.max_sag = spacing * spacing / 8;  // vertices on the surface, ~spacing apart
    Solid local = s;
    local.pos.setZero();
    local.rot.setIdentity();
    out = tessellate_solids({local}, o).vertices;
    if (s.type == SolidType::kCapsule) {  // the side between the rings too
      const int around = static_cast<int>(std::ceil(2 * kPi * z[0] / spacing));
      const int along = static_cast<int>(std::ceil(2 * z[1] / spacing));
      for (int i = 0; i < around; ++i)
        for (int j = 0; j <= along; ++j) {
          const double t = 2 * kPi * i / around;
          out.push_back(
              Vector3d(z[0] * std::cos(t), z[0] * std::sin(t), -z[1] + 2 * z[1] * j / along));
        }
    }
  }
  return out;
}

// The point p - d g lies on the surface, the gradient is the surface normal there, and no
// surface sample is closer than |d| (less the sampling error).
void expect_exact_distance(const Solid& s, const std::vector<Vector3d>& samples,
                           const Vector3d& p) {
  Vector3d g;
  const double d = solid_signed_distance(s, p, &g);
  ASSERT_NEAR(g.norm(), 1.0, 1e-12);
  const Vector3d foot = p - d * g;
  EXPECT_NEAR(solid_signed_distance(s, foot, nullptr), 0.0, 1e-9) << s.name;
  const Vector3d local = s.to_local(p);
  double brute = 1e300;
  for (const Vector3d& q : samples) brute = std::min(brute, (q - local).norm());
  EXPECT_LE(std::abs(d), brute + 1e-12) << s.name;  // never farther than a surface point
  EXPECT_GE(std::abs(d), brute - 1e-2) << s.name;   // and as near as the nearest sample
}

TEST(PrimitiveDistance, ExactValuesAgainstBruteForce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  const std::vector<Solid> solids = one_of_each();
  for (const Solid& s : solids) {
    if (!s.bounded_plane() && s.type == SolidType::kPlane) continue;  // below
    const std::vector<Vector3d> samples = surface_samples(s, 0.01);
    for (int i = 0; i < 300; ++i)
      expect_exact_distance(s, samples, s.pos + Vector3d(u(rng), u(rng), u(rng)));
  }
}

TEST(PrimitiveDistance, UnboundedPlaneIsTheHeightAboveIt) {
  const Solid plane = make(SolidType::kPlane, {0, 0, 1, 0});
  const Vector3d p(3.0, -7.0, 2.0);
  Vector3d g;
  const double d = solid_signed_distance(plane, p, &g);
  EXPECT_NEAR(d, (p - plane.pos).dot(plane.rot * Vector3d::UnitZ()), 1e-12);
  EXPECT_NEAR((g - plane.rot * Vector3d::UnitZ()).norm(), 0.0, 1e-15);
}

TEST(PrimitiveDistance, GradientsMatchCentralDifferences) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  testing::FiniteDifferenceOptions fd;
  fd.step = 1e-6;
  fd.rel_tol = 1e-5;
  fd.abs_tol = 1e-6;
  for (const Solid& s : one_of_each()) {
    int tested = 0;
    for (int i = 0; i < 2000 && tested < 100; ++i) {
      const Vector3d p = s.pos + Vector3d(u(rng), u(rng), u(rng));
      Vector3d g;
      const double d = solid_signed_distance(s, p, &g);
      // Outside a convex solid the distance is smooth; inside, only near the surface.
      if (!(d > 0.02 || (d < -0.005 && d > -0.04))) continue;
      auto f = [&](const Eigen::VectorXd& x) {
        return solid_signed_distance(s, Vector3d(x), nullptr);
      };
      EXPECT_TRUE(testing::check_gradient(f, p, g, fd)) << s.name << " at " << p.transpose();
      ++tested;
    }
    EXPECT_GE(tested, 50) << s.name;
  }
}

TEST(EllipsoidDistance, SphereCaseAndAxisPoints) {
  // Equal radii: a sphere. Points on the axes and the symmetry planes take the special
  // branches of the method.
  for (const Vector3d& p : {Vector3d(2, 0, 0), Vector3d(0, 0, 0.1), Vector3d(0.3, 0.2, 0),
                            Vector3d(0, 0, 0), Vector3d(-0.5, 0.5, -0.5)}) {
    Vector3d g;
    EXPECT_NEAR(ellipsoid_signed_distance(Vector3d::Constant(1.0), p, &g), p.norm() - 1.0, 1e-12);
  }
  const Vector3d radii(3.0, 2.0, 1.0);
  EXPECT_NEAR(ellipsoid_signed_distance(radii, Vector3d(0, 0, 0), nullptr), -1.0, 1e-12);
  EXPECT_NEAR(ellipsoid_signed_distance(radii, Vector3d(5, 0, 0), nullptr), 2.0, 1e-12);
  EXPECT_NEAR(ellipsoid_signed_distance(radii, Vector3d(0, -4, 0), nullptr), 2.0, 1e-12);
  EXPECT_NEAR(ellipsoid_signed_distance(radii, Vector3d(0, 0, 0.5), nullptr), -0.5, 1e-12);
  // An inner point on the plane of the two largest axes, off centre: its closest point is
  // off that plane, at depth below e2 = 1.
  const Solid e =
      make(SolidType::kEllipsoid, {3, 2, 1, 0}, Vector3d::Zero(), Eigen::Quaterniond::Identity());
  const std::vector<Vector3d> samples = surface_samples(e, 0.01);
  expect_exact_distance(e, samples, Vector3d(0.4, 0.3, 0.0));
  expect_exact_distance(e, samples, Vector3d(2.9, 0.0, 0.0));
  expect_exact_distance(e, samples, Vector3d(0.0, 1.9, 0.05));
}

TEST(PrimitivesSignedDistance, UnionIsTheMinimumOfTheSolids) {
  std::vector<Solid> solids;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0), r(0.1, 0.6), a(0.0, kPi);
  const SolidType types[] = {SolidType::kBox, SolidType::kSphere, SolidType::kCapsule,
                             SolidType::kCylinder, SolidType::kEllipsoid};
  for (int i = 0; i < 40; ++i)
    solids.push_back(make(
        types[i % 5], {r(rng), r(rng), r(rng), 0}, Vector3d(u(rng), u(rng), u(rng)),
        Eigen::Quaterniond(Eigen::AngleAxisd(a(rng), Vector3d(u(rng), u(rng), 1).normalized()))));
  solids.push_back(
      make(SolidType::kPlane, {0, 0, 1, 0}, Vector3d(0, 0, -1.5), Eigen::Quaterniond::Identity()));
  const PrimitivesSignedDistance sdf(solids, "test");
  EXPECT_EQ(sdf.name(), "primitives");
  std::vector<Vector3d> points;
  for (int i = 0; i < 5000; ++i)
    points.push_back(Vector3d(1.5 * u(rng), 1.5 * u(rng), 1.5 * u(rng)));
  std::vector<double> values(points.size());
  std::vector<Vector3d> gradients(points.size());
  sdf.query(points.data(), points.size(), values.data(), gradients.data());
  int inside = 0;
  for (size_t k = 0; k < points.size(); ++k) {
    double best = 1e300;
    for (const Solid& s : solids)
      best = std::min(best, solid_signed_distance(s, points[k], nullptr));
    ASSERT_EQ(values[k], best) << k;  // pruning by bounding spheres changes nothing
    Vector3d g;
    bool gradient_of_a_minimal_solid = false;
    for (const Solid& s : solids)
      if (solid_signed_distance(s, points[k], &g) == best && g == gradients[k])
        gradient_of_a_minimal_solid = true;
    EXPECT_TRUE(gradient_of_a_minimal_solid) << k;
    inside += best < 0.0;
  }
  EXPECT_GT(inside, 200);
  // One point at a time gives the same bits as the batch.
  for (size_t k = 0; k < 50; ++k) EXPECT_EQ(sdf.value(points[k]), values[k]);
  const Vector3d nan_point(std::nan(""), 0, 0);
  EXPECT_TRUE(std::isnan(sdf.value(nan_point)));
}

TEST(PrimitivesSignedDistance, RefusesMeshesAndHeightfields) {
  Solid mesh = make(SolidType::kMesh, {1, 1, 1, 0});
  mesh.name = "scene.xml: worldbody: geom 'rock'";
  try {
    PrimitivesSignedDistance({make(SolidType::kBox, {1, 1, 1, 0}), mesh}, "scene.xml");
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("geom 'rock' is a mesh"), std::string::npos) << e.what();
  }
}

// The world box holds the whole surface and is tight: each side is touched within the
// sampling's spacing (a box too small would leave vdb's band short of the solid).
TEST(PrimitiveDistance, WorldBoxHoldsTheSolidTightly) {
  for (const Solid& s : one_of_each()) {
    Vector3d lo, hi;
    solid_world_box(s, lo, hi);
    if (s.type == SolidType::kPlane && !s.bounded_plane()) {
      EXPECT_TRUE(std::isinf(lo.x()) && std::isinf(hi.z())) << s.name;
      continue;
    }
    Vector3d seen_lo = Vector3d::Constant(1e300), seen_hi = -seen_lo;
    for (const Vector3d& q : surface_samples(s, 0.005)) {
      const Vector3d w = s.to_world(q);
      ASSERT_TRUE((w.array() >= lo.array() - 1e-12).all() &&
                  (w.array() <= hi.array() + 1e-12).all())
          << s.name;
      seen_lo = seen_lo.cwiseMin(w);
      seen_hi = seen_hi.cwiseMax(w);
    }
    EXPECT_LT((seen_lo - lo).maxCoeff(), 0.01) << s.name;
    EXPECT_LT((hi - seen_hi).maxCoeff(), 0.01) << s.name;
  }
}

TEST(SolidTessellation, ClosedInscribedAndWithinTheSag) {
  TessellationOptions o;
  o.max_sag = 1e-3;
  for (const Solid& s : one_of_each()) {
    const TriangleMesh m = tessellate_solids({s}, o);
    const MeshReport report = check_mesh(m);
    EXPECT_TRUE(report.watertight()) << s.name << ": " << report.summary();
    if (s.type == SolidType::kPlane && !s.bounded_plane()) continue;  // bounded for meshes
    for (const Vector3d& v : m.vertices) {
      ASSERT_NEAR(solid_signed_distance(s, v, nullptr), 0.0, 1e-9) << s.name;
    }
    // Triangle centres: inside the solid (inscribed), within the sag of its surface.
    for (const Eigen::Vector3i& t : m.triangles) {
      const Vector3d c = (m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]]) / 3.0;
      const double d = solid_signed_distance(s, c, nullptr);
      ASSERT_LE(d, 1e-9) << s.name;
      ASSERT_GE(d, -o.max_sag) << s.name;
    }
  }
}

TEST(SolidTessellation, HeightfieldIsClosedWithMujocoDiagonals) {
  auto hf = std::make_shared<SolidHeightfield>();
  hf->nrow = 3;
  hf->ncol = 4;
  hf->elevation = {0, 0.5, 1, 0.2, 0.1, 0.9, 0.3, 0.0, 1, 0.4, 0.6, 0.8};
  Solid s = make(SolidType::kHeightfield, {2.0, 1.0, 0.5, 0.3}, Vector3d::Zero(),
                 Eigen::Quaterniond::Identity());
  s.heightfield = hf;
  const TriangleMesh m = tessellate_solids({s});
  EXPECT_TRUE(check_mesh(m).watertight()) << check_mesh(m).summary();
  // Sample (r, c) = (1, 2) sits at x = -2 + 4 * 2 / 3, y = 0, z = 0.3 * 0.5.
  bool found = false;
  for (const Vector3d& v : m.vertices)
    found = found || (v - Vector3d(-2.0 + 8.0 / 3.0, 0.0, 0.15)).norm() < 1e-12;
  EXPECT_TRUE(found);
  // Triangles of cell (0, 0) share the diagonal (0, 0)-(1, 1).
  EXPECT_EQ(m.triangles[0], Eigen::Vector3i(0, 1, 5));
  EXPECT_EQ(m.triangles[1], Eigen::Vector3i(0, 5, 4));
}

}  // namespace
}  // namespace motionopt
