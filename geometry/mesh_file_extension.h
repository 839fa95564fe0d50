// Mesh file names: the extension that picks a mesh reader or writer (mesh_io, mesh_soup).
#pragma once

#include <string>

namespace motionopt {

// Lower case, without the dot ("obj" for "a/B.OBJ"); empty when the file name has none.
std::string mesh_file_extension(const std::string& path);

// mesh_file_extension(path) when the mesh readers take it (obj, ply, stl, off); else throws
// std::runtime_error naming the file and the extensions expected.
std::string readable_mesh_extension(const std::string& path);

}  // namespace motionopt
