// Sample points on character primitives, in the primitive's own frame (centre at origin,
// capsule/cylinder axis along z), with PARC's layouts where PARC has them.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "geometry/triangle_mesh.h"

namespace motionopt {

struct PointSamplingOptions {  // PARC's char_point_samples keys and defaults
  int sphere_num_subdivisions = 0;
  int box_num_slices = 2;
  int box_dim_x = 3;
  int box_dim_y = 6;
  int capsule_num_circle_points = 4;
  int capsule_num_sphere_subdivisions = 0;  // 0: no hemisphere points (PARC default)
  int capsule_num_cylinder_slices = 4;
  // Ours: cylinders and mesh geoms (PARC leaves them out).
  int cylinder_num_circle_points = 8;
  int cylinder_num_slices = 4;
  int mesh_num_points = 64;
  std::uint64_t seed = 0;
};

std::vector<Eigen::Vector3d> sample_sphere(double radius, const PointSamplingOptions& o);
std::vector<Eigen::Vector3d> sample_box(const Eigen::Vector3d& half_sizes,
                                        const PointSamplingOptions& o);
// Capsule of `radius` whose cylindrical part spans z in [-half_length, half_length].
std::vector<Eigen::Vector3d> sample_capsule(double radius, double half_length,
                                            const PointSamplingOptions& o);
std::vector<Eigen::Vector3d> sample_cylinder(double radius, double half_length,
                                             const PointSamplingOptions& o);
// Area-weighted surface samples, deterministic for o.seed.
std::vector<Eigen::Vector3d> sample_mesh_surface(const TriangleMesh& mesh, int count,
                                                 std::uint64_t seed);

}  // namespace motionopt
