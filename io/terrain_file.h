// The terrain alone of a motion file: the terrain_data heightfield of a PARC ms pickle or a
// JSON motion file (or a terrain-only JSON {terrain_data: ...}), read without a character
// model, exactly as read_motion_file reads it.
#pragma once

#include <optional>
#include <string>

#include "geometry/heightfield.h"

namespace motionopt {

// nullopt when the file holds no terrain (terrain_data None or missing; MimicKit motions
// never do). JSON by extension (.json) or content, else a pickle. Throws
// std::invalid_argument naming the file and field for a file that is neither, or a
// terrain_data that is malformed.
std::optional<Heightfield> read_terrain_data(const std::string& path);

}  // namespace motionopt
