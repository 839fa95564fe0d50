// The files of tests/common/sloppy_meshes.h by the names the programs give them in their
// tables (the program tests do not build the meshes themselves).
#pragma once

#include <set>
#include <string>
#include <vector>

namespace motionopt::experiments::testing {

// sloppy_meshes() then damaged_meshes(), in order.
inline const std::vector<std::string>& sloppy_file_names() {
  static const std::vector<std::string> names = {
      "two boxes sharing an edge",  "a duplicated face",
      "a dangling triangle",        "a fan of three faces on an edge",
      "a terrain sheet with holes", "a closed mesh with one face missing",
      "duplicated triangles",       "one component with flipped faces"};
  return names;
}

// The ones whose open rims bound solid: vdb refuses them.
inline const std::set<std::string>& open_file_names() {
  static const std::set<std::string> names = {"a terrain sheet with holes",
                                              "a closed mesh with one face missing"};
  return names;
}

}  // namespace motionopt::experiments::testing
