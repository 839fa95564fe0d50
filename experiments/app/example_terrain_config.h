// The bundled example's configs for a terrain file (example_<name>.yaml): the walk's
// settings and the grid options are the same for every terrain file; only the terrain, its
// backend and the run's name differ.
#pragma once

#include <string>

namespace motionopt {

// `description` follows "# motionopt example: " (continue it on lines starting "# "); the
// command line to run comes after it, then the config for `terrain_file` with `backend`,
// exp_name example_<name>.
std::string example_terrain_config(const std::string& name, const std::string& description,
                                   const std::string& terrain_file, const std::string& backend);

}  // namespace motionopt
