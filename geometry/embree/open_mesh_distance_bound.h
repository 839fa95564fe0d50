// Bounds on the signed distance of an open mesh, as embree and mesh-exact sign it
// (geometry/solid_mesh.h): phi = +-d, d the distance to the union surface, negative where the
// winding number w exceeds 0.5 (embree: or behind a face its closest point lies inside, unless
// rim curtains bound the solid). d is 1-Lipschitz but the sign also changes away from the
// faces (across a hole's span, below a curtain), so a node's value alone bounds nothing
// beyond |phi| <= d. Each node n of a coarse grid keeps d(n) and the radius of a ball around
// it proven to lie outside the solid:
// - no face (of any component, on the surface or not) and no curtain meets the ball, so w is
//   harmonic there and changes only through the rim edges left open (holes, missing faces);
// - along any segment from n, |grad w| <= sum over open rim edges e of min(|e| / r^2, pi / r)
//   / (4 pi) at distance r from them (Biot-Savart: the solid angle's gradient is a line
//   integral over the boundary), which keeps w below 0.5 (less 0.01 for the hierarchical
//   evaluation's error) across the ball;
// - with embree, a point behind its closest face is signed by that face unless curtains bound
//   the solid; the factory gives embree this bound only where they do.
// Inside the ball phi = d >= d(n) - |x - n|; elsewhere only -d <= phi <= d is claimed. Proves
// points above a terrain sheet (and above its holes, away from them) outside. w is evaluated
// once per column of nodes and again only below faces, curtains, or where the bound on its
// change has grown: on a 100 m x 100 m sheet of 80k triangles it adds 1 to 3 s on 2 cores.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "geometry/bound_node_grid.h"
#include "geometry/distance_bound.h"
#include "geometry/solid_mesh.h"

namespace motionopt {

struct OpenMeshDistanceBoundOptions {
  double spacing = 0.15;            // metres between nodes; grown to keep max_nodes
  std::size_t max_nodes = 1 << 19;  // 8 MB
  double margin = 1.0;              // metres of nodes beyond the mesh's box on every side
};

class OpenMeshDistanceBound : public DistanceBound {
 public:
  // Throws std::invalid_argument for a solid without surface or winding number, or bad options.
  explicit OpenMeshDistanceBound(const SolidMesh& solid,
                                 const OpenMeshDistanceBoundOptions& options = {});

  double ball_lower_bound(const Eigen::Vector3d& centre, double radius) const override;
  void point_bounds(const Eigen::Vector3d* x, int n, double* lower, double* upper) const override;
  // Reach does not tighten it: the point bounds.
  void lower_bounds_within_reach(const Eigen::Vector3d& centre, double radius, double reach,
                                 const Eigen::Vector3d* x, int n, double* lower) const override;

  double spacing() const { return grid_.spacing; }
  std::size_t num_nodes() const { return distance_.size(); }
  std::size_t proven_outside_nodes() const;  // nodes with a ball proven outside
  std::size_t memory_bytes() const { return 2 * distance_.size() * sizeof(double); }

 private:
  // Lower bound on phi over the ball (x, radius); +inf upper via `upper` when asked.
  double lower_bound(const Eigen::Vector3d& x, double radius, double* upper) const;

  BoundNodeGrid grid_;
  double slack_ = 0.0;
  std::vector<double> distance_;  // d(node), to the union surface
  std::vector<double> outside_;   // radius of the ball around the node proven outside (0: none)
};

}  // namespace motionopt
