// Body-local sample points of a character, from each body's geoms (the one place geometry
// reads the character Model). PARC's get_char_point_samples, with its capsule fix optional.
#pragma once

#include <Eigen/Core>
#include <vector>

#include <string>

#include "geometry/mesh_soup.h"
#include "geometry/primitive_sampling.h"
#include "kinematics/model.h"

namespace motionopt {

// Per body (Model order), the points of its geoms in geom order, each geom's samples moved
// by the geom's pos and quat into the body frame. A body without geoms gets one point at its
// origin (as PARC does). Capsules: the sampling frame maps z to the geom's axis (quat * z);
// its ring phase follows PARC's construction, and with o.parc_capsule_orientation PARC's
// pi/2 angle for oblique axes too (those points then lie off the true capsule).
// Cylinders and mesh geoms (PARC puts a single zero point there) are sampled for real; a
// mesh geom's file is loaded (mesh_io.h), scaled by mesh_scale and sampled with
// o.mesh_num_points points (or o.mesh_points_per_m2 per square metre) from a seed derived
// from o.seed and the geom's position.
// Mesh files are read as triangle soups (mesh_soup.h): every face is kept and nothing is
// printed; degenerate and duplicate faces get no samples and are counted in `report`.
// Only the geoms o.geoms and o.geom_groups select are sampled; a body with geoms of which
// none is selected gets no points (a body without any geom keeps PARC's origin point).
// Throws std::runtime_error / std::invalid_argument naming the body and geom on bad geoms
// (and the file for an unusable mesh), std::invalid_argument for an unknown o.geoms.
struct BodyPointSamplingReport {
  int geoms_sampled = 0, geoms_skipped = 0;  // skipped: not selected by o.geoms / o.geom_groups
  int mesh_geoms = 0;
  MeshSoupStats mesh_faces;                  // summed over the sampled mesh geoms
  std::vector<std::string> mesh_problems;    // "file: 2 degenerate of 80 faces left out"
  // One line for the user when a mesh had degenerate or duplicate faces, else empty.
  std::string summary() const;
};
std::vector<std::vector<Eigen::Vector3d>> sample_body_points(
    const Model& model, const PointSamplingOptions& o, BodyPointSamplingReport* report = nullptr);

// Whether sample_body_points samples `geom` under `o` (throws on an unknown o.geoms).
bool geom_selected(const Geom& geom, const PointSamplingOptions& o);

// The rotation PARC or we use for a capsule whose axis (from -> to) is `axis`, of total
// cylinder length `length`: local ring points p map to R * p.
Eigen::Matrix3d capsule_sampling_frame(const Eigen::Vector3d& unit_axis, double length,
                                       bool parc_orientation);

}  // namespace motionopt
