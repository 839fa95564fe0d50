// Character meshes read as triangle soups: every face of the file, no half-edge structure.
//
// Sampling a body's surface needs only triangles, and the meshes people publish (CAD exports
// of robot links) are often non-manifold: a half-edge reader (OpenMesh) refuses such faces,
// prints "complex edge" for each and drops them. This reader keeps every face, prints
// nothing, and counts what was wrong so the caller can say it once.
#pragma once

#include <cstdint>
#include <string>

#include "geometry/triangle_mesh.h"

namespace motionopt {

struct MeshSoupStats {
  int64_t faces_in_file = 0;  // triangles after fanning polygons (what the file describes)
  int64_t degenerate = 0;     // zero area (repeated corner or collinear)
  int64_t duplicate = 0;      // same three corner positions as an earlier face
  // Distinct faces of non-zero area (with SoupFaces::kDistinct, the faces kept).
  int64_t kept() const { return faces_in_file - degenerate - duplicate; }
  bool clean() const { return degenerate == 0 && duplicate == 0; }
};

struct MeshSoup {
  TriangleMesh mesh;  // the kept faces, vertices as the file lists them
  MeshSoupStats stats;
};

// Which faces a soup keeps. Sampling wants each surface once (kDistinct: degenerate and
// duplicate faces are counted and left out); a terrain wants the file as it is (kEvery: every
// face is kept and still counted, since the mesh backends read any soup by winding number).
enum class SoupFaces { kDistinct, kEvery };

// Reads STL (binary or ASCII), OBJ, PLY (ASCII or binary) or OFF by extension, with our own
// parsers (OBJ/PLY/OFF first pass the same precheck as load_mesh). A binary STL is one whose
// size is 84 + 50 n for the n triangles its header counts; any other STL must be ASCII.
// Throws std::runtime_error naming the file (and line or facet) when it is missing, empty,
// truncated, has a binary STL size that disagrees with its triangle count, a coordinate that
// is not a finite number, an index naming no vertex, or no face of non-zero area.
MeshSoup read_mesh_soup(const std::string& path, SoupFaces faces = SoupFaces::kDistinct);

// "3 degenerate and 1 duplicate of 120 faces left out" (empty when clean).
std::string describe_soup_problems(const MeshSoupStats& stats);

}  // namespace motionopt
