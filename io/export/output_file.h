// Writes an exported file whole or not at all (temporary file in the same folder, then
// rename), so a viewer never opens half a file.
#pragma once

#include <string>

namespace motionopt {

// Throws std::runtime_error naming `path` when the folder is missing or not writable.
void write_output_file(const std::string& path, const std::string& bytes);

}  // namespace motionopt
