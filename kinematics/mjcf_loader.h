// MJCF (MuJoCo XML) -> ModelSpec -> Model. Errors are std::runtime_error whose message
// starts with the file name and names the body and attribute at fault.
//
// Supported subset (PARC / MimicKit characters):
// - <compiler angle="degree|radian" (degree by default, as MuJoCo) eulerseq meshdir>;
//   coordinate must be local.
// - <default> classes, nested, with class= on elements and childclass= on bodies.
// - <worldbody>: exactly one top body (the root); plane geoms there (floors) are ignored.
// - Body pos and orientation: quat (w x y z), axisangle, euler, xyaxes or zaxis.
// - Joints: the root has one free joint (freejoint or type="free") or none; any other body
//   has none (fixed), one hinge (type defaults to hinge, axis to 0 0 1), three hinges (ONE
//   spherical joint as PARC, axes ignored; limits kept per hinge) or one ball. Ranges are
//   read unless limited="false" (in compiler angle units); with <compiler autolimits="false">
//   a range needs limited="true" (MuJoCo's rule; autolimits defaults to true as in MuJoCo 3).
//   Errors: slide joints, joint pos offsets, 2 or 4+ hinges...
// - Geoms: sphere (the default type), box, capsule, cylinder (fromto or pos/size/
//   orientation), mesh naming an <asset><mesh file scale>: the file is resolved against
//   meshdir and the MJCF folder and must exist (geometry/ loads it; MuJoCo's mesh
//   recentring is not applied). contype, conaffinity and group are kept (defaults 1, 1, 0):
//   geometry/ samples collision geoms only by default.
// - Contact bodies: PARC/MimicKit keep them outside the MJCF, so we read
//   <custom><text name="contact_bodies" data="name1 name2 ..."/></custom>
//   (name "custom_contact_info" is accepted too); without it every body is a contact body.
// - Ignored: inertial, site, camera, light, actuators, and physics attributes.
#pragma once

#include <string>

#include "kinematics/model.h"

namespace motionopt {

ModelSpec parse_mjcf_file(const std::string& path);
// `source_name` is used in messages; `base_dir` resolves mesh files.
ModelSpec parse_mjcf_string(const std::string& xml, const std::string& source_name,
                            const std::string& base_dir);
Model load_mjcf(const std::string& path);

}  // namespace motionopt
