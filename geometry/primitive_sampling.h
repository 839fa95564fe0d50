// Sample points on character primitives, in the primitive's own frame (centre at origin,
// capsule/cylinder axis along z), with PARC's layouts where PARC has them.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "geometry/triangle_mesh.h"

namespace motionopt {

struct PointSamplingOptions {  // PARC's char_point_samples keys and defaults
  int sphere_num_subdivisions = 0;
  int box_num_slices = 2;
  int box_dim_x = 3;
  int box_dim_y = 6;
  int capsule_num_circle_points = 4;
  // Icosphere level of the hemisphere points, used only when capsule_hemispheres is set.
  int capsule_num_sphere_subdivisions = 0;
  int capsule_num_cylinder_slices = 4;
  // PARC never samples the hemispheres (its ignore_hemispheres is always true).
  bool capsule_hemispheres = false;
  // Capsule frames as PARC builds them (sample_body_points, character_points.h): its
  // rotation angle is always pi/2, which tilts oblique capsules off their axis. Off: the
  // true rotation. Capsules perpendicular or parallel to z come out the same either way.
  bool parc_capsule_orientation = false;
  // Ours: cylinders and mesh geoms (PARC leaves them out).
  int cylinder_num_circle_points = 8;
  int cylinder_num_slices = 4;
  int mesh_num_points = 64;
  // > 0: a mesh geom gets round(area x this) points (at least 1) instead of mesh_num_points,
  // so a large mesh geom is covered as densely as a small one.
  double mesh_points_per_m2 = 0.0;
  std::uint64_t seed = 0;
  // Which geoms are the body (sample_body_points): "collision" (MuJoCo's rule: contype or
  // conaffinity non-zero; every geom of PARC's humanoid), "visual" (both zero) or "all".
  std::string geoms = "collision";
  // Non-empty: only geoms whose MJCF group is listed.
  std::vector<int> geom_groups;
};

// Icosphere vertices (trimesh's order: subdivisions 0 gives the 12 icosahedron vertices;
// each level appends the edge midpoints, edges sorted by (larger, smaller) vertex index, and
// pushes every vertex out to the sphere).
std::vector<Eigen::Vector3d> sample_sphere(double radius, const PointSamplingOptions& o);
// box_num_slices slices from z = -h to +h; in each a box_dim_x by box_dim_y grid over the
// full x and y extent, x major (PARC's layout).
std::vector<Eigen::Vector3d> sample_box(const Eigen::Vector3d& half_sizes,
                                        const PointSamplingOptions& o);
// Capsule of `radius` whose cylindrical part spans z in [-half_length, half_length]:
// optional hemisphere points (upper, then lower), then capsule_num_circle_points ring
// positions (angle 2 pi k / n from +x), each with capsule_num_cylinder_slices points from
// z = -half_length to +half_length (PARC's order).
std::vector<Eigen::Vector3d> sample_capsule(double radius, double half_length,
                                            const PointSamplingOptions& o);
// Ours: cylinder_num_circle_points x cylinder_num_slices side points in the capsule layout,
// then the two cap centres (-z first).
std::vector<Eigen::Vector3d> sample_cylinder(double radius, double half_length,
                                             const PointSamplingOptions& o);
// Area-weighted surface samples, deterministic for the seed. Throws std::invalid_argument
// when the mesh has no area or count < 0.
std::vector<Eigen::Vector3d> sample_mesh_surface(const TriangleMesh& mesh, int count,
                                                 std::uint64_t seed);
// How many points sample_body_points takes on this (scaled) mesh geom: mesh_num_points, or
// by density when mesh_points_per_m2 > 0. Throws std::invalid_argument above 10 million.
int mesh_sample_count(const TriangleMesh& mesh, const PointSamplingOptions& o);

}  // namespace motionopt
