#include "geometry/mesh_file_extension.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace motionopt {

std::string mesh_file_extension(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  const size_t slash = path.find_last_of("/\\");
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string readable_mesh_extension(const std::string& path) {
  const std::string ext = mesh_file_extension(path);
  if (ext != "obj" && ext != "ply" && ext != "stl" && ext != "off")
    throw std::runtime_error(path + ": unsupported mesh file extension '" + ext +
                             "' (expected .obj, .ply, .stl or .off)");
  return ext;
}

}  // namespace motionopt
