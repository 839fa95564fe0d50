// MuJoCo (Debian's libmujoco-dev 2.2.2) as the reference for scenes: the generated level
// compiled by MuJoCo and read by us give the same static geoms (type, size, world pose from
// mj_kinematics), and the same hfield heights (mj_ray straight down against our
// triangulated surface). MuJoCo's headers stay in this one file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "geometry/scene/generated_level.h"
#include "geometry/scene/mjcf_scene.h"
#include "geometry/solid_tessellation.h"

#if MOTIONOPT_HAVE_MUJOCO
#include <mujoco/mujoco.h>
#endif

namespace motionopt {
namespace {

#if MOTIONOPT_HAVE_MUJOCO

using Eigen::Vector3d;

std::string temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("motionopt_mujoco_scene_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

// MuJoCo's model of `path`; when 2.2.2 refuses the file, a copy without the second
// </mujoco> (which newer MuJoCo accepts) is tried. `cleaned` says whether that was needed.
mjModel* load(const std::string& path, bool& cleaned) {
  char error[1000] = "";
  cleaned = false;
  if (mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof(error))) return m;
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  const size_t last = xml.rfind("</mujoco>");
  if (last != std::string::npos) xml.erase(last, 9);
  const std::string copy = path + ".cleaned.xml";
  std::ofstream(copy) << xml;
  cleaned = true;
  mjModel* m = mj_loadXML(copy.c_str(), nullptr, error, sizeof(error));
  EXPECT_NE(m, nullptr) << "MuJoCo refuses " << copy << ": " << error;
  return m;
}

int mujoco_type(SolidType t) {
  switch (t) {
    case SolidType::kPlane:
      return mjGEOM_PLANE;
    case SolidType::kBox:
      return mjGEOM_BOX;
    case SolidType::kSphere:
      return mjGEOM_SPHERE;
    case SolidType::kCapsule:
      return mjGEOM_CAPSULE;
    case SolidType::kCylinder:
      return mjGEOM_CYLINDER;
    case SolidType::kEllipsoid:
      return mjGEOM_ELLIPSOID;
    case SolidType::kMesh:
      return mjGEOM_MESH;
    case SolidType::kHeightfield:
      return mjGEOM_HFIELD;
  }
  return -1;
}

// Height of our triangulated surface straight below (x, y, z0), or NaN when missed.
double ray_down(const TriangleMesh& mesh, double x, double y, double z0) {
  double best = std::nan("");
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Vector3d &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    // Barycentric coordinates of (x, y) in the triangle seen from above.
    const double det = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
    if (std::abs(det) < 1e-15) continue;  // a wall
    const double u = ((x - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (y - a[1])) / det;
    const double v = ((b[0] - a[0]) * (y - a[1]) - (x - a[0]) * (b[1] - a[1])) / det;
    if (u < -1e-12 || v < -1e-12 || u + v > 1 + 1e-12) continue;
    const double z = a[2] + u * (b[2] - a[2]) + v * (c[2] - a[2]);
    if (z <= z0 && (std::isnan(best) || z > best)) best = z;
  }
  return best;
}

// Our hfield surface against mj_ray at random points of its footprint.
void expect_same_heights(const mjModel* m, const mjData* d, const Solid& ours, int geom_id,
                         int samples) {
  const TriangleMesh mesh = tessellate_solids({ours});
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.999, 0.999);
  int compared = 0;
  for (int i = 0; i < samples; ++i) {
    const Vector3d p = ours.to_world(Vector3d(u(rng) * ours.size[0], u(rng) * ours.size[1], 0.0));
    const mjtNum start[3] = {p[0], p[1], 5.0}, down[3] = {0, 0, -1};
    int hit = -1;
    const mjtNum distance = mj_ray(m, d, start, down, nullptr, 1, -1, &hit);
    if (hit != geom_id) continue;  // another geom above it
    const double theirs = 5.0 - distance;
    EXPECT_NEAR(ray_down(mesh, p[0], p[1], 5.0), theirs, 1e-6) << "at " << p[0] << " " << p[1];
    ++compared;
  }
  EXPECT_GT(compared, samples / 2);
}

TEST(SceneMujocoReference, StaticGeomPosesAndHeightfieldHeights) {
  const std::string dir = temp_dir("level");
  const GeneratedLevel level = write_generated_level(dir);
  bool cleaned = false;
  mjModel* m = load(level.xml_path, cleaned);
  ASSERT_NE(m, nullptr);
  if (cleaned) std::cout << "note: MuJoCo 2.2.2 needed the doubled </mujoco> removed\n";
  mjData* d = mj_makeData(m);
  mj_kinematics(m, d);
  const Scene scene = read_mjcf_scene(level.xml_path);
  ASSERT_EQ(scene.solids.size(), level.solids.size());

  // The same static, colliding geoms: MuJoCo's geoms welded to the world (no joint above).
  int static_geoms = 0;
  for (int g = 0; g < m->ngeom; ++g)
    static_geoms += m->body_weldid[m->geom_bodyid[g]] == 0 &&
                    (m->geom_contype[g] != 0 || m->geom_conaffinity[g] != 0);
  EXPECT_EQ(static_geoms, static_cast<int>(scene.solids.size()));

  int heightfields = 0;
  for (size_t i = 0; i < scene.solids.size(); ++i) {
    const Solid& ours = scene.solids[i];
    const std::string& name = level.solids[i].name;
    SCOPED_TRACE(ours.name);
    ASSERT_NE(ours.name.find("'" + name + "'"), std::string::npos);
    const int id = mj_name2id(m, mjOBJ_GEOM, name.c_str());
    ASSERT_GE(id, 0) << name;
    EXPECT_EQ(m->geom_type[id], mujoco_type(ours.type));
    if (ours.type == SolidType::kMesh) continue;  // MuJoCo recentres mesh geoms
    const Eigen::Map<const Eigen::Vector3d> pos(d->geom_xpos + 3 * id);
    EXPECT_LT((pos - ours.pos).norm(), 1e-9);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> rot(d->geom_xmat + 9 * id);
    EXPECT_LT((rot - ours.rot.toRotationMatrix()).norm(), 1e-9);
    if (ours.type == SolidType::kHeightfield) {
      const int h = m->geom_dataid[id];
      for (int k = 0; k < 4; ++k) EXPECT_NEAR(m->hfield_size[4 * h + k], ours.size[k], 1e-12);
      EXPECT_EQ(m->hfield_nrow[h], ours.heightfield->nrow);
      EXPECT_EQ(m->hfield_ncol[h], ours.heightfield->ncol);
      expect_same_heights(m, d, ours, id, 400);
      ++heightfields;
    } else {
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(m->geom_size[3 * id + k], ours.size[k], 1e-12) << k;
    }
  }
  EXPECT_EQ(heightfields, 1);
  mj_deleteData(d);
  mj_deleteModel(m);
  std::filesystem::remove_all(dir);
}

// The elevation attribute: row order and normalisation as MuJoCo's.
TEST(SceneMujocoReference, ElevationAttributeHeights) {
  const std::string dir = temp_dir("elevation");
  const std::string path = dir + "/hfield.xml";
  std::ofstream(path) << "<mujoco><asset><hfield name='h' nrow='3' ncol='4' size='2 1.5 0.8 0.3' "
                         "elevation='1 2 3 4 9 1 0 2 5 7 3 8'/></asset><worldbody>"
                         "<geom name='h' type='hfield' hfield='h' pos='0.5 -0.2 0.1' "
                         "euler='0 0 25'/></worldbody></mujoco>";
  bool cleaned = false;
  mjModel* m = load(path, cleaned);
  ASSERT_NE(m, nullptr);
  EXPECT_FALSE(cleaned);
  mjData* d = mj_makeData(m);
  mj_kinematics(m, d);
  const Scene scene = read_mjcf_scene(path);
  ASSERT_EQ(scene.solids.size(), 1u);
  expect_same_heights(m, d, scene.solids[0], 0, 400);
  mj_deleteData(d);
  mj_deleteModel(m);
  std::filesystem::remove_all(dir);
}

#else

TEST(SceneMujocoReference, Skipped) {
  GTEST_SKIP() << "libmujoco-dev (mujoco/mujoco.h, libmujoco) was not found when configuring; "
                  "install it (.ci/install-deps) to compare scenes with MuJoCo";
}

#endif

}  // namespace
}  // namespace motionopt
