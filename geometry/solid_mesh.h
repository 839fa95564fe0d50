// The solid a triangle mesh stands for, as the mesh backends sign it: inside where the
// generalized winding number (geometry/winding_number.h) exceeds 0.5, distances to the
// boundary of that solid. Built once at load; it repairs nothing in the input file, it only
// decides how to read it, and reports what it found.
//
// - A face repeated with the same corners in the same turn counts once (a duplicated face of a
//   box would otherwise leave a rim around it, and a column under it).
// - Components (triangles sharing a vertex, vertices welded by position) that are closed but
//   oriented inward (negative volume) are flipped: a person means the solid either way.
// - Open components: each rim loop of the algebraic boundary whose vector area points
//   mostly up (z > half its length; the outer rim of an up-facing terrain sheet) is closed
//   by a curtain down to z = -infinity, so the sheet is solid below. Other loops (holes in a
//   sheet, a missing face of a closed mesh) are left open: w falls from 1 to 0 across them
//   and the solid is cut near the surface w = 0.5 spanning the hole (for a planar hole, its
//   plane). A closed mesh missing a face that faced down has an up-pointing rim: it becomes
//   a column down to -infinity (indistinguishable from a terrain sheet's rim).
// - Union surface: a face lies on the boundary only where w changes from inside to
//   outside across it. Faces with solid on both sides (a box's face inside another box, the
//   touching faces of stairs) or air on both sides (a dangling fin: w is -0.5 in front and
//   0.5 behind, counted as air within 0.05 of 0.5) are dropped, so depths inside overlaps
//   are distances to the union's boundary. A piece with solid on one side and an unclear w
//   (within 0.05 of 0.5) on the other is kept for distances, unjudged (signed by w). A face crossed by other faces is first cut
//   exactly along the other's plane (or, where they are coplanar, along its edges; a piece
//   crossed by more than three is halved first, up to 8 times, so that cuts stay local), then each
//   piece is judged by w a hair (1e-6 of the mesh size) in front of and behind its centroid
//   (where every component is closed, by the other components' w only: see make_solid_mesh). Pieces
//   are at most 16384 per face (beyond, the rest is kept uncut, unjudged, and counted). A mesh of one
//   closed, edge-manifold component that no face crosses is not judged: all its faces are
//   surface.
// Outside the solid, distances to the union surface equal distances to all faces, exactly.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "geometry/mesh_check.h"
#include "geometry/triangle_mesh.h"
#include "geometry/winding_number.h"

namespace motionopt {

struct SolidMeshReport {
  MeshReport topology;  // of the input, vertices welded by position
  std::size_t components = 0, open_components = 0, flipped_components = 0;
  std::size_t rim_loops = 0, curtained_loops = 0;
  bool judged = false;                // faces were judged (more than one closed component)
  std::size_t dropped_triangles = 0;  // whole faces with solid or air on both sides
  std::size_t split_triangles = 0;    // faces split where other faces cross them
  std::size_t capped_triangles = 0;   // split cap reached: remainder kept whole
  std::size_t surface_triangles = 0;  // triangles of the union surface
  std::size_t repeated_triangles = 0;  // same corners, same turn as an earlier face: counted once
  std::size_t unclear_triangles = 0;   // with a piece kept unjudged beside an unclear side
  // Rim edges (with multiplicity) of the faces that have solid on some side: 0 when what is
  // open is only faces with air on both sides (fins), so a flood-filled grid cannot leak.
  std::size_t open_rim_edges = 0;
  // Every component closed: w is then an integer off the faces, the sign changes only across
  // the union's boundary, and the signed distance is 1-Lipschitz (pieces kept unjudged at the
  // split cap only shorten distances on the side whose sign is already right), which lets
  // the optimizer bound values near a known one.
  bool closed_solid() const {
    return open_components == 0 && rim_loops == 0 && curtained_loops == 0 && open_rim_edges == 0;
  }
  // One line, for logs and terrain_report: what is odd about the input (repeated, zero-area
  // faces, edges of more than two faces, open edges), then how it was read.
  std::string summary() const;
};

struct SolidMesh {
  // The input with repeated faces left out and inward closed components flipped.
  TriangleMesh oriented;
  TriangleMesh surface;                          // the union's boundary, faces oriented outward
  std::shared_ptr<const WindingNumber> winding;  // of `oriented` with its rim curtains
  // Per surface triangle: 1 where it was judged to have solid behind and air in front (the
  // side it faces then signs points whose closest point lies inside it), 0 for pieces left
  // uncut at the split cap.
  std::vector<char> judged_faces;
  // The algebraic boundary's edges (start, end), welded: those closed by a curtain, and
  // the rest (holes, missing faces), from which alone w varies away from faces and curtains.
  std::vector<std::array<Eigen::Vector3d, 2>> curtained_rim, open_rim;
  SolidMeshReport report;
};

// Throws std::invalid_argument naming the mesh for no triangles, an invalid index, a
// non-finite vertex, or when no face lies on the solid's boundary.
SolidMesh make_solid_mesh(const TriangleMesh& mesh);

}  // namespace motionopt
