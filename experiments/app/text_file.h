// Reading small text inputs (configs, manifests, JSON) with a clear error for the user.
// Writing goes through io/atomic_file.h (write_file_atomically).
#pragma once

#include <string>

namespace motionopt {

// Throws UsageError naming `what` when the file is missing or unreadable.
std::string read_text_file(const std::string& path, const std::string& what);

}  // namespace motionopt
