// Text from a file, made safe to put inside an error message.
#pragma once

#include <string>

namespace motionopt {

// Control bytes (and DEL) become \xNN, so the message stays one readable line and is not cut
// short at a NUL by what().
std::string printable_text(const std::string& text);

}  // namespace motionopt
