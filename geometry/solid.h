// One closed solid of a scene terrain (an MJCF static geom), posed in the world. A scene
// terrain is the union of its solids; they may overlap.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "geometry/triangle_mesh.h"

namespace motionopt {

enum class SolidType {
  kPlane,
  kBox,
  kSphere,
  kCapsule,
  kCylinder,
  kEllipsoid,
  kMesh,
  kHeightfield
};

const char* solid_type_name(SolidType type);  // MJCF's word: "plane", "box", ..., "hfield"

// MuJoCo's height field: nrow x ncol samples, row-major, row r at
// y = -ry + 2 ry r / (nrow - 1), column c at x = -rx + 2 rx c / (ncol - 1), each normalised
// to [0, 1] (the surface is at elevation x top). Each cell is two triangles split along
// the diagonal from (r, c) to (r + 1, c + 1), as MuJoCo's ray and collision code does.
struct SolidHeightfield {
  int nrow = 0, ncol = 0;
  std::vector<double> elevation;
  double at(int row, int col) const { return elevation[static_cast<size_t>(row) * ncol + col]; }
};

// How deep a plane's solid reaches below its surface on the mesh backends (which need a
// closed mesh), and a bounded plane's on every backend. The primitives backend keeps an
// unbounded plane exact: the whole half-space under it.
inline constexpr double kPlaneSolidDepth = 2.0;

struct Solid {
  SolidType type = SolidType::kBox;
  // World pose of the solid's own frame (MuJoCo's geom frame).
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rot = Eigen::Quaterniond::Identity();
  // MuJoCo's geom size in the solid's frame:
  //   box: half sizes x y z; sphere: radius; capsule and cylinder: radius, half length
  //   along z; ellipsoid: radii x y z; plane: half sizes x y of its rectangle, both > 0
  //   for a bounded plane (the box of that rectangle, kPlaneSolidDepth deep), else
  //   unbounded (the half-space z < 0); hfield: (rx, ry, top, base), the solid between
  //   z = -base and the surface.
  Eigen::Vector4d size = Eigen::Vector4d::Zero();
  std::shared_ptr<const TriangleMesh> mesh;  // kMesh: closed, in the solid's frame, scaled
  std::shared_ptr<const SolidHeightfield> heightfield;  // kHeightfield
  std::string name;                                     // file and element, for messages

  bool bounded_plane() const { return size[0] > 0.0 && size[1] > 0.0; }
  Eigen::Vector3d to_local(const Eigen::Vector3d& world) const {
    return rot.conjugate() * (world - pos);
  }
  Eigen::Vector3d to_world(const Eigen::Vector3d& local) const { return pos + rot * local; }
};

// A hash of what the solids are (types, poses, sizes, mesh and hfield data; not names): a
// cache key for grids built from them.
std::uint64_t solids_content_hash(const std::vector<Solid>& solids);

}  // namespace motionopt
