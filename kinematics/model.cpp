#include "kinematics/model.h"

#include <cmath>
#include <stdexcept>
#include <unordered_set>

namespace motionopt {

namespace {

int dofs_of(JointType joint) {
  switch (joint) {
    case JointType::kHinge:
      return 1;
    case JointType::kSpherical:
      return 3;
    case JointType::kRoot:
    case JointType::kFixed:
      return 0;
  }
  return 0;
}

bool finite(const Vec3& v) { return v.allFinite(); }

}  // namespace

void assign_dof_layout(ModelSpec& spec) {
  int offset = 0;
  for (Body& body : spec.bodies) {
    body.num_dofs = dofs_of(body.joint);
    body.dof_offset = offset;
    offset += body.num_dofs;
  }
}

Model::Model(ModelSpec spec) : spec_(std::move(spec)) {
  const std::string where = spec_.source_file.empty() ? std::string("model") : spec_.source_file;
  auto fail = [&](int index, const std::string& field, const std::string& what) {
    const std::string name = spec_.bodies[index].name;
    throw std::invalid_argument(where + ": body " + std::to_string(index) + " '" + name +
                                "': " + field + ": " + what);
  };
  if (spec_.bodies.empty()) throw std::invalid_argument(where + ": the model has no bodies");

  std::unordered_set<std::string> names;
  int offset = 0;
  for (int j = 0; j < num_bodies(); ++j) {
    const Body& body = spec_.bodies[j];
    if (body.name.empty()) fail(j, "name", "expected a non-empty name");
    if (!names.insert(body.name).second) fail(j, "name", "duplicate body name");
    if (j == 0) {
      if (body.parent != -1) fail(j, "parent", "the root (body 0) must have parent -1");
      if (body.joint != JointType::kRoot) fail(j, "joint", "body 0 must have the root joint");
    } else {
      // Parents before children is all forward kinematics needs (depth-first order implies it).
      if (body.parent < 0 || body.parent >= j)
        fail(j, "parent",
             "expected a parent index in [0, " + std::to_string(j - 1) + "], got " +
                 std::to_string(body.parent));
      if (body.joint == JointType::kRoot) fail(j, "joint", "only body 0 may have the root joint");
    }
    if (body.num_dofs != dofs_of(body.joint))
      fail(j, "num_dofs",
           "expected " + std::to_string(dofs_of(body.joint)) + " for its joint type, got " +
               std::to_string(body.num_dofs));
    if (body.dof_offset != offset)
      fail(j, "dof_offset",
           "expected " + std::to_string(offset) + " (bodies in order), got " +
               std::to_string(body.dof_offset));
    offset += body.num_dofs;
    if (!finite(body.local_pos)) fail(j, "local_pos", "expected finite numbers");
    if (!body.local_rot.coeffs().allFinite() || std::abs(body.local_rot.norm() - 1.0) > 1e-9)
      fail(j, "local_rot", "expected a unit quaternion");
    if (body.joint == JointType::kHinge &&
        (!finite(body.hinge_axis) || std::abs(body.hinge_axis.norm() - 1.0) > 1e-9))
      fail(j, "hinge_axis", "expected a unit vector");
    if (body.limits.lower.size() != body.limits.upper.size())
      fail(j, "limits", "lower and upper differ in length");
  }
  num_dofs_ = offset;

  links_.resize(spec_.bodies.size());
  for (int j = 0; j < num_bodies(); ++j) {
    const Body& body = spec_.bodies[j];
    KinematicLink& link = links_[j];
    link.parent = body.parent;
    link.joint = body.joint;
    link.dof_offset = body.dof_offset;
    link.local_pos = body.local_pos;
    link.local_rot = body.local_rot;
    link.hinge_axis = body.hinge_axis;
  }

  if (spec_.contact_bodies.empty()) {
    for (int j = 0; j < num_bodies(); ++j) contact_body_indices_.push_back(j);
  } else {
    for (const std::string& name : spec_.contact_bodies) {
      const int index = body_index(name);
      if (index < 0)
        throw std::invalid_argument(where + ": contact_bodies: no body named '" + name + "'");
      contact_body_indices_.push_back(index);
    }
  }
}

int Model::body_index(const std::string& name) const {
  for (int j = 0; j < num_bodies(); ++j)
    if (spec_.bodies[j].name == name) return j;
  return -1;
}

int Model::require_body(const std::string& name) const {
  const int index = body_index(name);
  if (index < 0) {
    const std::string where = spec_.source_file.empty() ? std::string("model") : spec_.source_file;
    throw std::out_of_range(where + ": no body named '" + name + "'");
  }
  return index;
}

}  // namespace motionopt
