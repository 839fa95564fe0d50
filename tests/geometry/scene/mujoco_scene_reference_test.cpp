// MuJoCo 2.2.2 (Debian's libmujoco-dev) as the reference for MJCF scenes: the same files
// are compiled by MuJoCo and by read_mjcf_scene, and
//   (1) every static, collidable geom's world pose after mj_kinematics (geom_xpos,
//       geom_xmat) and size equals our Solid's, geoms matched by name;
//   (2) the hfield's surface height, by mj_rayHfield straight down (the geom's own id, so
//       nothing else is hit), equals the height of our tessellated hfield solid.
// Poses are compared modulo each solid's symmetries, since fromto and zaxis fix only the
// geom's z axis (MuJoCo 2.2.2 even points a fromto geom's z from the second point to the
// first, its documentation the other way): sphere, position only; capsule, cylinder and a
// box or ellipsoid square across (fromto gives both the first size across), the z axis up
// to sign; other boxes and ellipsoids, the frame up to a half turn about any axis; plane,
// the z axis (and x, y up to a half turn about z when bounded); hfield, the full frame.
// How many frames equal without a symmetry is printed. Mesh geoms are
// compared by their world vertices, since MuJoCo 2.2 moves a mesh geom's frame to the
// mesh's centre of mass and principal axes (its vertices are floats: 1e-6).
// MuJoCo 2.2.2 knows neither <frame> nor an hfield's `elevation` (MuJoCo 3 additions; its
// errors, printed below, are "unrecognized element" and "unrecognized attribute"): MuJoCo
// reads <frame> as a jointless <body> (the same composition of poses), and the hfield is
// the generated level's PNG.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <regex>
#include <string>

#include "geometry/scene/generated_level.h"
#include "geometry/scene/mjcf_scene.h"
#include "geometry/solid_tessellation.h"
#include "tests/common/temp_dir.h"

#if MOTIONOPT_HAVE_MUJOCO
#include <mujoco/mujoco.h>
#endif

namespace motionopt {
namespace {

namespace fs = std::filesystem;
using Eigen::Matrix3d;
using Eigen::Vector3d;

#if MOTIONOPT_HAVE_MUJOCO

std::string temp_dir(const std::string& name) {
  return testing::fresh_temp_dir("mujoco_scene_" + name);
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// The geom's name from our Solid::name ("<file>: <owner>: geom 'NAME'"); "" when unnamed.
std::string geom_name(const Solid& s) {
  const size_t at = s.name.rfind("geom '");
  if (at == std::string::npos || s.name.back() != '\'') return "";
  return s.name.substr(at + 6, s.name.size() - at - 7);
}

// A scene with every orientation form, default classes, a <frame> and nested static
// bodies, at the given <compiler angle eulerseq>; angles are written in that unit.
std::string small_scene(bool degrees, const std::string& eulerseq) {
  auto deg = [&](double d) {
    return std::to_string(degrees ? d : d * 3.14159265358979323846 / 180.0);
  };
  std::string xml = "<mujoco model=\"orientation forms\">\n  <compiler angle=\"" +
                    std::string(degrees ? "degree" : "radian") + "\" eulerseq=\"" + eulerseq +
                    "\"/>\n";
  xml += R"(  <default>
    <geom contype="1" conaffinity="1"/>
    <default class="slab"><geom type="box" size="0.3 0.2 0.1"/>
      <default class="tilted"><geom euler=")" +
         deg(10) + " " + deg(-25) + " " + deg(40) + R"("/></default>
    </default>
    <default class="rod"><geom type="capsule" size="0.05 0.4"/></default>
    <default class="ghost"><geom contype="0" conaffinity="0"/></default>
  </default>
  <worldbody>
    <geom name="floor" type="plane" size="0 0 1"/>
    <geom name="tile" type="plane" size="0.5 0.3 0.1" pos="1 2 0.2" axisangle="1 1 0 )" +
         deg(20) + R"("/>
    <geom name="q_box" class="slab" pos="0.1 0.2 0.3" quat="0.3 -0.5 0.7 0.2"/>
    <geom name="aa_ellipsoid" type="ellipsoid" size="0.3 0.2 0.1" pos="-1 0 0.1" axisangle="0.2 -0.4 1 )" +
         deg(-130) + R"("/>
    <geom name="eu_box" class="slab" pos="0 1 0" euler=")" +
         deg(30) + " " + deg(60) + " " + deg(-45) + R"("/>
    <geom name="class_euler_box" class="tilted" pos="0.5 -1 0.2"/>
    <geom name="xy_box" type="box" size="0.25 0.15 0.05" pos="2 0 0" xyaxes="1 1 0 -1 1 0.5"/>
    <geom name="z_cylinder" type="cylinder" size="0.1 0.3" pos="0 -2 0.3" zaxis="0.3 -1 0.2"/>
    <geom name="z_down_capsule" class="rod" pos="1 -2 0.3" zaxis="0 0 -1"/>
    <geom name="ft_capsule" type="capsule" size="0.05" fromto="0 0 0 1 0.5 0.3"/>
    <geom name="ft_cylinder" type="cylinder" size="0.08" fromto="1 1 1 0.2 0.1 -0.4"/>
    <geom name="ft_box" type="box" size="0.1 0.2" fromto="-1 -1 0 -1.5 -0.5 0.6"/>
    <geom name="ft_ellipsoid" type="ellipsoid" size="0.1 0.15" fromto="0 2 0 0 2 -0.8"/>
    <geom name="ft_down_box" type="box" size="0.1 0.2" fromto="3 0 1 3 0 0"/>
    <geom name="sphere" size="0.2" pos="3 3 0"/>
    <geom name="visual" class="ghost" type="sphere" size="0.3" pos="0 0 2"/>
    <body name="base" pos="1 1 0.5" quat="0.9 0.1 -0.3 0.2" childclass="slab">
      <geom name="base_box" pos="0.1 0 0"/>
      <body name="arm" pos="0.3 -0.2 0.4" axisangle="0 1 0 )" +
         deg(35) + R"(">
        <geom name="arm_rod" class="rod" pos="0 0 0.2" euler=")" +
         deg(5) + " " + deg(15) + " " + deg(25) + R"("/>
        <frame pos="0.2 0.1 0" euler=")" +
         deg(90) + " " + deg(-10) + " " + deg(20) + R"(">
          <geom name="framed_box" pos="0.05 0 0.1" quat="0.6 0.2 0.4 -0.3"/>
          <body name="hand" pos="0 0 0.3" xyaxes="0 1 0 -1 0 0">
            <geom name="hand_ft" type="cylinder" size="0.04" fromto="0 0 0 0.2 0.1 0.3"/>
          </body>
        </frame>
      </body>
    </body>
    <body name="robot" pos="0 0 1">
      <joint name="slide" type="slide"/>
      <geom name="robot_box" type="box" size="0.1 0.1 0.1"/>
      <body name="robot_child"><geom name="robot_child_box" type="box" size="0.1 0.1 0.1"/></body>
    </body>
  </worldbody>
</mujoco>
)";
  return xml;
}

// MuJoCo's warnings, gathered instead of printed.
std::string& mujoco_chatter() {
  static std::string text;
  return text;
}
void gather_warning(const char* message) { mujoco_chatter() += std::string(message) + "\n"; }

struct MujocoScene {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  std::string error;
  explicit MujocoScene(const std::string& path) {
    mju_user_warning = gather_warning;
    char buffer[1000] = "";
    m = mj_loadXML(path.c_str(), nullptr, buffer, sizeof buffer);
    error = buffer;
    std::replace(error.begin(), error.end(), '\n', ' ');  // one line in the log
    if (!m) return;
    d = mj_makeData(m);
    mj_kinematics(m, d);
  }
  ~MujocoScene() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
  MujocoScene(const MujocoScene&) = delete;
  MujocoScene& operator=(const MujocoScene&) = delete;
};

double max_abs(const Eigen::MatrixXd& a) { return a.cwiseAbs().maxCoeff(); }

// The smallest difference between our rotation and MuJoCo's among the rotations that map
// the solid onto itself.
double rotation_error(SolidType type, bool bounded_plane, bool square, const Matrix3d& ours,
                      const Matrix3d& theirs) {
  auto up_to_sign = [&](int axis) {
    return std::min(max_abs(ours.col(axis) - theirs.col(axis)),
                    max_abs(ours.col(axis) + theirs.col(axis)));
  };
  auto up_to_flips = [&](bool keep_z) {  // diagonal +-1 frames of determinant +1
    double best = 1e300;
    for (const Vector3d& signs :
         {Vector3d(1, 1, 1), Vector3d(-1, -1, 1), Vector3d(-1, 1, -1), Vector3d(1, -1, -1)}) {
      if (keep_z && signs.z() < 0) continue;
      best = std::min(best, max_abs(ours * signs.asDiagonal() - theirs));
    }
    return best;
  };
  switch (type) {
    case SolidType::kSphere:
      return 0.0;
    case SolidType::kCapsule:
    case SolidType::kCylinder:
      return up_to_sign(2);
    case SolidType::kBox:
    case SolidType::kEllipsoid:  // square across (fromto): any turn about z
      return square ? up_to_sign(2) : up_to_flips(false);
    case SolidType::kPlane:
      return bounded_plane ? up_to_flips(true) : max_abs(ours.col(2) - theirs.col(2));
    default:
      return max_abs(ours - theirs);
  }
}

struct PoseErrors {
  int compared = 0;
  int exact_frames = 0;  // frames equal without using a symmetry
  double position = 0.0, rotation = 0.0, size = 0.0, mesh_vertex = 0.0;
};

// Our solids against MuJoCo's static collidable geoms, matched by name; every such geom is
// in both.
PoseErrors compare_poses(const Scene& ours, const MujocoScene& mj) {
  const mjModel* m = mj.m;
  const mjData* d = mj.d;
  std::map<std::string, int> theirs;  // static, collidable, named
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->body_weldid[m->geom_bodyid[g]] != 0) continue;  // moves with a joint
    if (m->geom_contype[g] == 0 && m->geom_conaffinity[g] == 0) continue;
    const char* name = mj_id2name(m, mjOBJ_GEOM, g);
    EXPECT_NE(name, nullptr) << "an unnamed static geom #" << g << " cannot be matched";
    if (name) theirs[name] = g;
  }
  EXPECT_EQ(theirs.size(), ours.solids.size()) << ours.ignored;
  PoseErrors e;
  for (const Solid& s : ours.solids) {
    const std::string name = geom_name(s);
    const auto it = theirs.find(name);
    if (it == theirs.end()) {
      ADD_FAILURE() << s.name << ": not a static collidable geom of MuJoCo's";
      continue;
    }
    const int g = it->second;
    const Vector3d p(d->geom_xpos + 3 * g);
    const Matrix3d r =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * g);
    static const std::map<int, SolidType> kTypes = {{mjGEOM_PLANE, SolidType::kPlane},
                                                    {mjGEOM_HFIELD, SolidType::kHeightfield},
                                                    {mjGEOM_SPHERE, SolidType::kSphere},
                                                    {mjGEOM_CAPSULE, SolidType::kCapsule},
                                                    {mjGEOM_ELLIPSOID, SolidType::kEllipsoid},
                                                    {mjGEOM_CYLINDER, SolidType::kCylinder},
                                                    {mjGEOM_BOX, SolidType::kBox},
                                                    {mjGEOM_MESH, SolidType::kMesh}};
    EXPECT_EQ(kTypes.at(m->geom_type[g]), s.type) << s.name;
    ++e.compared;
    if (s.type == SolidType::kMesh) {
      // MuJoCo's frame is the mesh's inertial frame: compare the world vertices both ways.
      const int mesh = m->geom_dataid[g];
      std::vector<Vector3d> world;
      for (int v = 0; v < m->mesh_vertnum[mesh]; ++v) {
        const float* f = m->mesh_vert + 3 * (m->mesh_vertadr[mesh] + v);
        world.push_back(p + r * Vector3d(f[0], f[1], f[2]));
      }
      auto nearest = [](const Vector3d& q, const std::vector<Vector3d>& set) {
        double best = 1e300;
        for (const Vector3d& v : set) best = std::min(best, (q - v).norm());
        return best;
      };
      std::vector<Vector3d> mine;
      for (const Vector3d& v : s.mesh->vertices) mine.push_back(s.to_world(v));
      for (const Vector3d& v : mine) e.mesh_vertex = std::max(e.mesh_vertex, nearest(v, world));
      for (const Vector3d& v : world) e.mesh_vertex = std::max(e.mesh_vertex, nearest(v, mine));
      continue;
    }
    const Matrix3d mine = s.rot.toRotationMatrix();
    const double rot = rotation_error(s.type, s.bounded_plane(), s.size[0] == s.size[1], mine, r);
    EXPECT_LT(rot, 1e-9) << s.name << "\nours\n" << mine << "\nMuJoCo's\n" << r;
    e.rotation = std::max(e.rotation, rot);
    if (max_abs(mine - r) < 1e-9) ++e.exact_frames;
    const double pos = (s.pos - p).cwiseAbs().maxCoeff();
    EXPECT_LT(pos, 1e-9) << s.name;
    e.position = std::max(e.position, pos);
    double size = 0.0;
    if (s.type == SolidType::kHeightfield) {
      for (int k = 0; k < 4; ++k)
        size = std::max(size, std::abs(s.size[k] - m->hfield_size[4 * m->geom_dataid[g] + k]));
    } else {
      const int n = s.type == SolidType::kSphere ? 1
                    : s.type == SolidType::kPlane || s.type == SolidType::kCapsule ||
                            s.type == SolidType::kCylinder
                        ? 2
                        : 3;
      for (int k = 0; k < n; ++k)
        size = std::max(size, std::abs(s.size[k] - m->geom_size[3 * g + k]));
    }
    EXPECT_LT(size, 1e-9) << s.name;
    e.size = std::max(e.size, size);
  }
  return e;
}

// Our surface: the first hit of the ray on the tessellated solid (Moller-Trumbore), -1
// when it misses.
double ray_on_mesh(const TriangleMesh& mesh, const Vector3d& from, const Vector3d& dir) {
  double best = -1.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Vector3d a = mesh.vertices[t[0]], e1 = mesh.vertices[t[1]] - a,
                   e2 = mesh.vertices[t[2]] - a;
    const Vector3d h = dir.cross(e2);
    const double det = e1.dot(h);
    if (std::abs(det) < 1e-14) continue;
    const Vector3d s = from - a;
    const double u = s.dot(h) / det;
    if (u < -1e-12 || u > 1 + 1e-12) continue;
    const Vector3d q = s.cross(e1);
    const double v = dir.dot(q) / det;
    if (v < -1e-12 || u + v > 1 + 1e-12) continue;
    const double dist = e2.dot(q) / det;
    if (dist > 0 && (best < 0 || dist < best)) best = dist;
  }
  return best;
}

TEST(SceneMujocoReference, SmallSceneGeomPosesMatchMjKinematics) {
  const std::string dir = temp_dir("small");
  PoseErrors worst;
  for (const auto& [degrees, eulerseq] : std::vector<std::pair<bool, std::string>>{
           {true, "xyz"}, {true, "zyx"}, {false, "XYZ"}, {true, "zXy"}}) {
    SCOPED_TRACE("angle " + std::string(degrees ? "degree" : "radian") + ", eulerseq " + eulerseq);
    const std::string xml = small_scene(degrees, eulerseq);
    const std::string ours_path = dir + "/scene.xml";
    write_text(ours_path, xml);
    // MuJoCo 2.2.2 refuses <frame> (its error printed once): a jointless body composes
    // the same poses. A MuJoCo that reads <frame> gets the file itself.
    std::string mujoco_path = ours_path;
    if (const MujocoScene first(ours_path); !first.m) {
      if (eulerseq == "xyz") std::cout << "  MuJoCo on <frame>: " << first.error << "\n";
      mujoco_path = dir + "/scene_frame_as_body.xml";
      write_text(mujoco_path, std::regex_replace(xml, std::regex("<(/?)frame"), "<$1body"));
    }
    const MujocoScene mj(mujoco_path);
    ASSERT_NE(mj.m, nullptr) << mj.error;
    const Scene ours = read_mjcf_scene(ours_path);
    const PoseErrors e = compare_poses(ours, mj);
    EXPECT_EQ(e.compared, 19);
    worst.compared += e.compared;
    worst.exact_frames += e.exact_frames;
    worst.position = std::max(worst.position, e.position);
    worst.rotation = std::max(worst.rotation, e.rotation);
    worst.size = std::max(worst.size, e.size);
  }
  std::cout << "  small scene, 4 compiler settings: " << worst.compared << " geoms, worst position "
            << worst.position << " m, rotation " << worst.rotation << " (modulo symmetry; "
            << worst.exact_frames << " frames equal without one), size " << worst.size << "\n";
  if (!HasFailure()) fs::remove_all(dir);  // kept for a look when it fails
}

TEST(SceneMujocoReference, GeneratedLevelGeomPosesAndHfieldHeightsMatch) {
  const std::string dir = temp_dir("level");
  const GeneratedLevel level = write_generated_level(dir);
  const MujocoScene mj(level.xml_path);
  ASSERT_NE(mj.m, nullptr) << mj.error;
  const Scene ours = read_mjcf_scene(level.xml_path);
  const PoseErrors e = compare_poses(ours, mj);
  EXPECT_GE(e.compared, 110);
  EXPECT_LT(e.mesh_vertex, 1e-6);  // MuJoCo's mesh vertices are floats

  // (2) hfield heights: straight down along the geom's -z onto MuJoCo's hfield alone, and
  // onto our tessellated hfield solid, from 1 m above its top.
  const int g = mj_name2id(mj.m, mjOBJ_GEOM, "hills");
  ASSERT_GE(g, 0);
  const auto hills = std::find_if(ours.solids.begin(), ours.solids.end(),
                                  [](const Solid& s) { return geom_name(s) == "hills"; });
  ASSERT_NE(hills, ours.solids.end());
  const TriangleMesh surface = tessellate_solids({*hills});
  const Eigen::Vector4d& size = hills->size;
  const SolidHeightfield& hf = *hills->heightfield;
  const Vector3d down = hills->rot * -Vector3d::UnitZ();
  auto from_above = [&](const Eigen::Vector2d& xy) {
    return Vector3d(hills->to_world(Vector3d(xy[0], xy[1], size[2] + 1.0)));
  };
  auto node = [&](int r, int c, double dx, double dy) {  // dx, dy in cells
    return Eigen::Vector2d(-size[0] + 2 * size[0] * (c + dx) / (hf.ncol - 1),
                           -size[1] + 2 * size[1] * (r + dy) / (hf.nrow - 1));
  };
  // A ray exactly through a grid node can miss all six triangles there in MuJoCo and stop
  // on its base box (z = 0): the nodes are sampled 1e-7 of a cell inside the triangle
  // (r, c) (r, c + 1) (r + 1, c + 1), and how often the exact node falls through is
  // printed. Exactly on the rim MuJoCo's bounding box misses; samples stay inside it.
  std::vector<Eigen::Vector2d> samples;  // in the geom's frame
  int node_rays = 0, node_fall_through = 0;
  for (int r = 1; r + 1 < hf.nrow; ++r)
    for (int c = 1; c + 1 < hf.ncol; ++c) {
      samples.push_back(node(r, c, 1e-7, 0.5e-7));
      const Vector3d from = from_above(node(r, c, 0, 0));
      const double exact = mj_rayHfield(mj.m, mj.d, g, from.data(), down.data());
      ++node_rays;
      if (std::abs(exact - ray_on_mesh(surface, from, down)) > 1e-7) ++node_fall_through;
    }
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.999, 0.999);
  for (int i = 0; i < 400; ++i) samples.emplace_back(u(rng) * size[0], u(rng) * size[1]);
  double worst_height = 0.0, highest = -1e300, lowest = 1e300;
  int hits = 0;
  for (const Eigen::Vector2d& xy : samples) {
    const Vector3d from = from_above(xy);
    const double theirs = mj_rayHfield(mj.m, mj.d, g, from.data(), down.data());
    const double mine = ray_on_mesh(surface, from, down);
    if (theirs < 0 || mine < 0) {
      ADD_FAILURE() << "a miss at local (" << xy.transpose() << "): MuJoCo " << theirs << ", ours "
                    << mine;
      continue;
    }
    ++hits;
    worst_height = std::max(worst_height, std::abs(theirs - mine));
    highest = std::max(highest, size[2] + 1.0 - mine);
    lowest = std::min(lowest, size[2] + 1.0 - mine);
  }
  // MuJoCo stores the normalised elevation as float (0.4 m x 2^-24 is 2.4e-8 m), and the
  // nodes' 1e-7-cell offset moves the height by at most 4e-8 m at this field's slopes.
  EXPECT_LT(worst_height, 1e-7);
  EXPECT_GT(highest - lowest, 0.2);  // the field is not flat
  std::cout << "  generated level: " << e.compared << " geoms, worst position " << e.position
            << " m, rotation " << e.rotation << " (modulo symmetry; " << e.exact_frames
            << " frames equal without one), size " << e.size << ", mesh vertices " << e.mesh_vertex
            << " m\n  hfield: " << hits << " rays, worst height difference " << worst_height
            << " m (heights " << lowest << " to " << highest
            << " m); rays exactly through a node: " << node_fall_through << " of " << node_rays
            << " differ\n";

  // An hfield by `elevation` (MuJoCo 3): 2.2.2 refuses it (so the PNG above), we read it.
  const std::string elevation = dir + "/elevation.xml";
  write_text(elevation, R"(<mujoco><asset><hfield name="h" nrow="2" ncol="2" size="1 1 1 0.1"
    elevation="0 1 2 3"/></asset><worldbody><geom type="hfield" hfield="h"/></worldbody></mujoco>)");
  const MujocoScene with_elevation(elevation);
  std::cout << "  MuJoCo on an hfield's elevation: "
            << (with_elevation.m ? "read" : with_elevation.error) << "\n";
  EXPECT_EQ(read_mjcf_scene(elevation).solids.size(), 1u);
  if (!mujoco_chatter().empty()) std::cout << "  MuJoCo warned: " << mujoco_chatter();
  if (!HasFailure()) fs::remove_all(dir);  // kept for a look when it fails
}

#else

TEST(SceneMujocoReference, SmallSceneGeomPosesMatchMjKinematics) {
  GTEST_SKIP() << "MuJoCo (mujoco/mujoco.h, libmujoco) not found at configure time: "
                  "install libmujoco-dev (.ci/install-deps)";
}
TEST(SceneMujocoReference, GeneratedLevelGeomPosesAndHfieldHeightsMatch) {
  GTEST_SKIP() << "MuJoCo (mujoco/mujoco.h, libmujoco) not found at configure time: "
                  "install libmujoco-dev (.ci/install-deps)";
}

#endif

}  // namespace
}  // namespace motionopt
