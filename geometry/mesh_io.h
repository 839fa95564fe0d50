// Triangle mesh files: terrain and geom meshes read as they are, and written.
#pragma once

#include <string>

#include "geometry/mesh_soup.h"
#include "geometry/triangle_mesh.h"

namespace motionopt {

// Reads OBJ, PLY, STL (ASCII or binary) or OFF, chosen by extension, with our own parsers
// (geometry/mesh_soup.h); polygons are fanned into triangles, coordinates read in double
// precision where the format has them. Every face of the file is kept as it is: duplicated,
// degenerate and non-manifold ones too (the mesh backends read any soup by winding number,
// geometry/solid_mesh.h); `notes`, when given, counts what was odd. OBJ, PLY and OFF keep their
// vertices as listed; STL corners at equal positions are welded into shared vertices.
// Throws std::runtime_error naming the file (and line) when it cannot be read, is malformed,
// holds no faces, no face of non-zero area, or a vertex that is not finite. Nothing is
// printed. Character meshes read the same files with SoupFaces::kDistinct instead.
struct MeshLoadNotes {
  MeshSoupStats faces;  // degenerate and duplicate faces (kept) among the file's faces
};
TriangleMesh load_mesh(const std::string& path, MeshLoadNotes* notes = nullptr);

// Writes OBJ or PLY (ASCII, 17 significant digits) or binary STL (float32, as CAD tools
// export), any connectivity, chosen by extension. Throws std::runtime_error naming the file
// on an unknown extension or a write failure.
void save_mesh(const TriangleMesh& mesh, const std::string& path);
void save_binary_stl(const TriangleMesh& mesh, const std::string& path);

}  // namespace motionopt
