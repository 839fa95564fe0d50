// An indexed triangle mesh in world coordinates (metres, z up).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace motionopt {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;  // counter-clockwise seen from outside the solid
  std::string source;                       // file name or generator, for messages
};

}  // namespace motionopt
