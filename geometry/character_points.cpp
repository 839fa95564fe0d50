#include "geometry/character_points.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>


namespace motionopt {

Eigen::Matrix3d capsule_sampling_frame(const Eigen::Vector3d& unit_axis, double length,
                                       bool parc_orientation) {
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d d = length * unit_axis;  // PARC's geom dims: to - from
  Eigen::Vector3d axis = z.cross(d);
  if (axis.norm() < 1e-5) {
    // Parallel to z: PARC turns the rings about z by acos(d_z). Any turn about z maps the
    // capsule onto itself (it is symmetric under z -> -z too), so we keep PARC's phase.
    // Clamped: for capsules longer than 1 m PARC's acos would be NaN.
    return Eigen::AngleAxisd(std::acos(std::clamp(d.z(), -1.0, 1.0)), z).toRotationMatrix();
  }
  axis.normalize();
  // PARC: acos(axis . d) = acos(0) = pi/2 whatever the tilt; the true angle is acos(z . d).
  const double angle = parc_orientation ? std::acos(std::clamp(axis.dot(d), -1.0, 1.0))
                                        : std::acos(std::clamp(z.dot(unit_axis), -1.0, 1.0));
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

bool geom_selected(const Geom& geom, const PointSamplingOptions& o) {
  bool kind = false;
  if (o.geoms == "collision") {
    kind = geom.collides();
  } else if (o.geoms == "visual") {
    kind = !geom.collides();
  } else if (o.geoms == "all") {
    kind = true;
  } else {
    throw std::invalid_argument("char_point_samples.geoms: unknown value '" + o.geoms +
                                "' (expected collision, visual or all)");
  }
  return kind && (o.geom_groups.empty() || std::find(o.geom_groups.begin(), o.geom_groups.end(),
                                                     geom.group) != o.geom_groups.end());
}

std::string BodyPointSamplingReport::summary() const {
  if (mesh_faces.clean()) return "";
  std::string line = "character meshes: " + describe_soup_problems(mesh_faces) + " (";
  for (size_t i = 0; i < mesh_problems.size() && i < 3; ++i)
    line += (i ? "; " : "") + mesh_problems[i];
  if (mesh_problems.size() > 3) line += "; " + std::to_string(mesh_problems.size() - 3) + " more";
  return line + ")";
}

std::vector<std::vector<Eigen::Vector3d>> sample_body_points(const Model& model,
                                                             const PointSamplingOptions& o,
                                                             BodyPointSamplingReport* report) {
  BodyPointSamplingReport local_report;
  BodyPointSamplingReport& r = report ? *report : local_report;
  r = BodyPointSamplingReport();
  std::vector<std::vector<Eigen::Vector3d>> all(model.num_bodies());
  for (int b = 0; b < model.num_bodies(); ++b) {
    const Body& body = model.body(b);
    std::vector<Eigen::Vector3d>& out = all[b];
    for (size_t g = 0; g < body.geoms.size(); ++g) {
      const Geom& geom = body.geoms[g];
      if (!geom_selected(geom, o)) {
        ++r.geoms_skipped;
        continue;
      }
      ++r.geoms_sampled;
      const std::string where = (model.source_file().empty() ? model.name() : model.source_file()) +
                                ": body " + body.name + ", geom " +
                                (geom.name.empty() ? "#" + std::to_string(g) : geom.name);
      const Eigen::Matrix3d rotation = geom.quat.normalized().toRotationMatrix();
      std::vector<Eigen::Vector3d> local;
      Eigen::Matrix3d frame = rotation;
      try {
        switch (geom.type) {
          case GeomType::kSphere:
            local = sample_sphere(geom.size[0], o);
            break;
          case GeomType::kBox:
            local = sample_box(geom.size, o);
            break;
          case GeomType::kCapsule:
            local = sample_capsule(geom.size[0], geom.size[1], o);
            frame = capsule_sampling_frame(rotation.col(2), 2.0 * geom.size[1],
                                           o.parc_capsule_orientation);
            break;
          case GeomType::kCylinder:
            local = sample_cylinder(geom.size[0], geom.size[1], o);
            break;
          case GeomType::kMesh: {
            MeshSoup soup = read_mesh_soup(geom.mesh_file);
            ++r.mesh_geoms;
            r.mesh_faces.faces_in_file += soup.stats.faces_in_file;
            r.mesh_faces.degenerate += soup.stats.degenerate;
            r.mesh_faces.duplicate += soup.stats.duplicate;
            if (!soup.stats.clean())
              r.mesh_problems.push_back(geom.mesh_file + ": " + describe_soup_problems(soup.stats));
            TriangleMesh& mesh = soup.mesh;
            for (auto& v : mesh.vertices) v = v.cwiseProduct(geom.mesh_scale);
            const std::uint64_t seed =
                o.seed ^ (0x9E3779B97F4A7C15ull * (static_cast<std::uint64_t>(b) * 1024 + g + 1));
            local = sample_mesh_surface(mesh, mesh_sample_count(mesh, o), seed);
            break;
          }
        }
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(where + ": " + e.what());
      } catch (const std::runtime_error& e) {
        throw std::runtime_error(where + ": " + e.what());
      }
      for (const Eigen::Vector3d& p : local) out.push_back(frame * p + geom.pos);
    }
    if (body.geoms.empty()) out.push_back(Eigen::Vector3d::Zero());
  }
  return all;
}

}  // namespace motionopt
