#include "experiments/app/text_file.h"

#include <fstream>
#include <sstream>

#include "experiments/app/usage_error.h"

namespace motionopt {

std::string read_text_file(const std::string& path, const std::string& what) {
  require_readable_file(path, what);
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace motionopt
