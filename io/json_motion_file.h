// JSON motion files: the ms structure and keys (motion_data, terrain_data, misc_data) with
// arrays as nested lists (the layout of parc/cases/*/input.json). Also PARC's side files:
// body sample points (a list per body of local [x, y, z]) and body constraints (a list per
// body of {start_frame, end_frame, point}).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "io/motion_file.h"

namespace motionopt {

MotionFile read_json_motion_file(const std::string& path, const Model& model);
void write_json_motion_file(const std::string& path, const MotionFile& file, const Model& model,
                            const WriteOptions& options = {});
// The JSON text of a motion file, and back ("what" names the source in messages).
std::string json_from_motion_file(const MotionFile& file, const Model& model, int indent = -1);
MotionFile motion_file_from_json(const std::string& text, const Model& model, const std::string& what);

// The terrain_data of a JSON motion file (a terrain-only object {terrain_data: ...} too),
// as read_json_motion_file reads it; nullopt when it is missing or null.
std::optional<Heightfield> terrain_data_from_json(const std::string& text, const std::string& what);

using BodyPoints = std::vector<std::vector<Vec3>>;  // one list per body, body-local
// `model` may be null; then the number of bodies is not checked.
BodyPoints read_body_points_json(const std::string& path, const Model* model = nullptr);
void write_body_points_json(const std::string& path, const BodyPoints& points,
                            const WriteOptions& options = {});

// num_frames < 0: frame ranges are not checked against a motion.
BodyConstraints read_body_constraints_json(const std::string& path, const Model& model,
                                           int num_frames = -1);
void write_body_constraints_json(const std::string& path, const BodyConstraints& constraints,
                                 const WriteOptions& options = {});

}  // namespace motionopt
