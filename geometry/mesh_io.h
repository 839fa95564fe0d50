// Triangle mesh files (OpenMesh readers and writers behind a small interface).
#pragma once

#include <string>

#include "geometry/triangle_mesh.h"

namespace motionopt {

// Reads OBJ, PLY, STL (ASCII or binary) or OFF, chosen by extension; polygons are fanned into
// triangles. Coordinates are read in double precision where the format has them.
// OpenMesh keeps only edge-manifold connectivity: a face that would make an edge
// non-manifold is added with duplicated vertices (check_mesh then reports boundary edges).
// Throws std::runtime_error naming the file when it cannot be read, holds no faces or has
// a vertex that is not finite, and (geometry/mesh_file_precheck.h) naming the line when an
// OBJ vertex or face is malformed or a PLY/OFF header declares more than the file holds.
// OpenMesh's own messages (omerr/omlog/omout: "complex edge", ...) never reach the terminal:
// they are captured, counted into `notes` when given, and dropped. Character meshes are read
// as triangle soups instead (mesh_soup.h), which keeps every face.
struct MeshLoadNotes {
  int library_lines = 0;           // lines OpenMesh printed while reading
  std::string first_library_line;  // the first of them (empty when none)
};
TriangleMesh load_mesh(const std::string& path, MeshLoadNotes* notes = nullptr);

// Writes OBJ or PLY (ASCII, 17 significant digits) or binary STL (float32, as CAD tools
// export), any connectivity, chosen by extension. Throws std::runtime_error naming the file
// on an unknown extension or a write failure.
void save_mesh(const TriangleMesh& mesh, const std::string& path);
void save_binary_stl(const TriangleMesh& mesh, const std::string& path);

}  // namespace motionopt
