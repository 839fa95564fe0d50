// Small text outputs of the command line (summaries, JSON results), written atomically:
// a temporary file beside the target, then rename, so a reader never sees half a file.
#pragma once

#include <string>

namespace motionopt {

// Throws std::runtime_error naming the path when it cannot write.
void write_text_file_atomically(const std::string& path, const std::string& text);
// Throws UsageError naming `what` when the file is missing or unreadable.
std::string read_text_file(const std::string& path, const std::string& what);

}  // namespace motionopt
