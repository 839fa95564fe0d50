// Generalized winding number of a triangle soup (Jacobson, Kavan, Sorkine-Hornung 2013):
// w(p) = sum over triangles of their signed solid angle seen from p, over 4 pi. For a closed,
// outward-oriented (CCW from outside) surface w is 1 inside and 0 outside; overlapping
// components add up (2 where two solids overlap), self-intersections and duplicated faces
// change w only by whole numbers, and a hole lets w fall off smoothly, so w > 0.5 is a sign
// that survives all of them.
//
// Evaluation is hierarchical (Barill, Dickson, Schmidt, Levin, Jacobson 2018): each node of
// a bounding-volume tree keeps its area-weighted normal sum (the dipole) and the first and
// second moments of its normals about its centre (exact for triangles); a node farther than
// beta times its radius from p is answered by that Taylor expansion (their second order),
// nearer leaves by exact triangle solid angles (Van Oosterom & Strackee 1983). The error
// is far below the 0.5 margin that matters for the sign (winding_number_test prints it).
//
// Rim curtains: a directed edge (a, b) may be closed by a vertical strip from it down to
// z = -infinity, oriented like a face traversing b -> a; its solid angle is the spherical
// triangle (b, a, -z) seen from p, exact. That makes an open terrain sheet solid below
// (geometry/solid_mesh.h chooses the edges). Curtains are summed exactly, one atan2 per edge
// per query: fine for rims of thousands of edges, not for millions.
//
// Why a tree of our own (Eigen only, in the core): Embree's and CGAL's trees expose no
// nodes to hang these expansions on, and one tree gives both mesh backends (and the vdb far
// field) the very same sign. Built once; queries are const, thread-safe and deterministic
// (a fixed traversal order; the result never depends on the batch or the thread).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <vector>

#include "geometry/triangle_mesh.h"

namespace motionopt {

// Signed solid angle (steradians, in (-2 pi, 2 pi)) of triangle (a, b, c) seen from p:
// positive when p sees the triangle's back (p on the side its CCW normal points away from).
double triangle_solid_angle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& b, const Eigen::Vector3d& c);

class WindingNumber {
 public:
  // `mesh`: triangles whose indices are valid (checked: std::invalid_argument naming the
  // mesh). `curtain_edges`: (a, b) vertex index pairs, see the header comment. beta > 0.
  explicit WindingNumber(const TriangleMesh& mesh,
                         std::vector<std::array<int, 2>> curtain_edges = {}, double beta = 2.0);

  // Hierarchical w(p) (within ~1e-4 off the surface; on the surface it is undefined).
  double operator()(const Eigen::Vector3d& p) const;
  // Every triangle's exact solid angle: O(triangles), for tests and references.
  double exact(const Eigen::Vector3d& p) const;
  // The sign rule every mesh backend uses: inside when w > 0.5.
  bool inside(const Eigen::Vector3d& p) const { return (*this)(p) > 0.5; }

  std::size_t num_triangles() const { return corners_.size() / 3; }
  std::size_t num_curtain_edges() const { return curtains_.size() / 2; }
  std::size_t memory_bytes() const;

 private:
  struct Node {
    Eigen::Vector3d center;      // area-weighted centroid of its triangles
    Eigen::Vector3d normal_sum;  // sum of area * unit normal
    Eigen::Matrix3d moment;      // sum of (area * unit normal) (centroid - center)^T
    // Second moments: quad[i] = sum of (area * normal)_i * mean of d d^T over the triangle,
    // d = x - center; quad_u[j] = sum_i quad[i](i, j); quad_t[i] = trace(quad[i]).
    Eigen::Matrix3d quad[3];
    Eigen::Vector3d quad_u, quad_t;
    double radius = 0.0;         // farthest corner from center
    int begin = 0, end = 0;      // triangle range (in corners_ order)
    int left = -1, right = -1;   // children; -1 for a leaf
  };
  int build(std::vector<int>& order, std::vector<Eigen::Vector3d>& centroids, int begin, int end,
            const TriangleMesh& mesh);
  double curtain_sum(const Eigen::Vector3d& p) const;

  std::vector<Eigen::Vector3d> corners_;   // 3 per triangle, in tree order
  std::vector<Eigen::Vector3d> curtains_;  // 2 per curtain edge: b, a
  std::vector<Node> nodes_;                // nodes_[0] is the root
  double beta_;
};

}  // namespace motionopt
