// What a mesh file declares, checked before OpenMesh reads it. OpenMesh's readers drop what
// they cannot parse without telling the caller: an OBJ vertex line holding "nan" is skipped,
// which shifts every later vertex index; a face with an invalid index is left out; a PLY or
// OFF header declaring a billion vertices is allocated before the data is read. These
// checks turn each of those into an error naming the file and the line or element.
#pragma once

#include <cstdint>
#include <string>

namespace motionopt {

struct MeshFileDeclared {
  // Vertices the file holds (OBJ: "v" lines; PLY/OFF: the header's count); -1 unknown (STL).
  int64_t vertices = -1;
};

// `extension` lower case without the dot: "obj", "ply", "off" or "stl". Throws
// std::runtime_error naming the file (and line) for: OBJ vertex lines with fewer than three
// numbers or a coordinate that is not finite, face lines with fewer than three vertices or an
// index that names no vertex defined before it; PLY/OFF headers that cannot be read or
// declare more elements than the file has bytes; PLY/OFF bodies whose lists (face corner
// counts) run past their line or the file, OFF face indices beyond the vertex count. Each
// body rule stops an OpenMesh hang, out-of-memory or crash found by fuzzing.
MeshFileDeclared precheck_mesh_file(const std::string& path, const std::string& extension);

}  // namespace motionopt
