// The character: compiled once from a ModelSpec (usually parsed MJCF), immutable afterwards.
// Per-call scratch lives in workspaces (see forward_kinematics.h), never in the Model.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "kinematics/rotation.h"

namespace motionopt {

enum class JointType { kRoot, kHinge, kSpherical, kFixed };

struct JointLimits {
  // Radians. Hinge: one [lower, upper]. Spherical from three MJCF hinges: one per hinge, in
  // the order written (left empty unless all three are limited); from a ball joint: its one
  // range (MuJoCo's bound on the rotation angle). Empty when the MJCF gives no range.
  std::vector<double> lower, upper;
};

enum class GeomType { kSphere, kBox, kCapsule, kCylinder, kMesh };

// A geom in its body's local frame.
struct Geom {
  std::string name;
  GeomType type = GeomType::kSphere;
  Vec3 pos = Vec3::Zero();        // body-local centre
  Quat quat = Quat::Identity();   // body-local orientation; capsule/cylinder axis is local z
  // sphere: radius in size[0]; box: half sizes; capsule/cylinder: radius, half length (of
  // the cylindrical part); mesh: scale.
  Vec3 size = Vec3::Zero();
  std::string mesh_file;          // absolute or MJCF-relative path resolved by the loader
  Vec3 mesh_scale = Vec3::Ones();
  // MJCF collision bits and visual group (MuJoCo's defaults): a geom collides when contype or
  // conaffinity is non-zero; contype = conaffinity = 0 marks a visual-only geom.
  int contype = 1, conaffinity = 1, group = 0;
  bool collides() const { return contype != 0 || conaffinity != 0; }
};

struct Body {
  std::string name;
  int parent = -1;                      // -1 for the root (body 0)
  Vec3 local_pos = Vec3::Zero();        // t_j: MJCF body pos in the parent frame
  Quat local_rot = Quat::Identity();    // L_j: MJCF body orientation in the parent frame
  JointType joint = JointType::kFixed;
  Vec3 hinge_axis = Vec3::UnitZ();      // unit, body-local; used when joint == kHinge
  int dof_offset = 0;                   // first index of this body's dofs in the dof vector
  int num_dofs = 0;                     // 0 root/fixed, 1 hinge, 3 spherical (exp map)
  JointLimits limits;
  std::vector<Geom> geoms;
};

// Everything needed to compile a Model; tests may build one in code.
struct ModelSpec {
  std::string name;
  std::string source_file;            // for error messages; may be empty
  std::vector<Body> bodies;           // depth-first order, root first, parents before children
  std::vector<std::string> contact_bodies;  // MJCF custom_contact_info; empty: all bodies
};

// Sets dof_offset / num_dofs of every body from its joint type, in body order (helper for
// specs built in code; the MJCF loader calls it).
void assign_dof_layout(ModelSpec& spec);

// The per-body data forward kinematics reads, packed (precomputed once per Model).
struct KinematicLink {
  int parent = -1;
  JointType joint = JointType::kFixed;
  int dof_offset = 0;
  Vec3 local_pos = Vec3::Zero();
  Quat local_rot = Quat::Identity();
  Vec3 hinge_axis = Vec3::UnitZ();
};

class Model {
 public:
  // Validates the spec (tree order, names, dof layout) and computes derived data.
  // Throws std::invalid_argument naming the body and field on inconsistency.
  explicit Model(ModelSpec spec);

  int num_bodies() const { return static_cast<int>(spec_.bodies.size()); }
  int num_dofs() const { return num_dofs_; }
  const Body& body(int index) const { return spec_.bodies[index]; }
  const std::vector<Body>& bodies() const { return spec_.bodies; }
  // -1 when absent.
  int body_index(const std::string& name) const;
  // Throws std::out_of_range naming the body when absent.
  int require_body(const std::string& name) const;
  const std::string& name() const { return spec_.name; }
  const std::string& source_file() const { return spec_.source_file; }
  // Indices of contact bodies (all bodies when the MJCF names none).
  const std::vector<int>& contact_body_indices() const { return contact_body_indices_; }
  const ModelSpec& spec() const { return spec_; }
  // One per body, same order.
  const std::vector<KinematicLink>& links() const { return links_; }

 private:
  ModelSpec spec_;
  int num_dofs_ = 0;
  std::vector<KinematicLink> links_;
  std::vector<int> contact_body_indices_;
};

}  // namespace motionopt
