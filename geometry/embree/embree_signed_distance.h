// Exact signed distance to the solid a triangle mesh stands for (geometry/solid_mesh.h):
// Embree closest point (refined in double) on the solid's boundary (the union surface:
// faces inside another component are not surface), signed by the side of the closest face
// where the closest point lies inside a face, else by the generalized winding number (inside
// when w > 0.5; and behind a face too where the mesh is open, since a rim's curtain is no face
// and w falls below 0.5 across a hole's span with no face between); the two agree wherever
// the union surface separates solid from air, and on open meshes it is mesh-exact's sign. Overlapping
// components, touching faces, self-intersections, duplicated faces, holes and open terrain sheets
// need no closing; report() says what the mesh held. Gradient: s * (p - c) / |p - c|, exact off the
// surface and the medial axis; on the surface the face's outward normal.
#pragma once

#include <memory>
#include <string>

#include "geometry/signed_distance.h"
#include "geometry/solid_mesh.h"
#include "geometry/triangle_mesh.h"

namespace motionopt {

class EmbreeMeshQuery;

class EmbreeSignedDistance : public SignedDistance {
 public:
  // Throws std::invalid_argument naming the mesh for an empty mesh, an invalid index or a
  // non-finite vertex.
  explicit EmbreeSignedDistance(const TriangleMesh& mesh);
  ~EmbreeSignedDistance() override;

  void query(const Eigen::Vector3d* points, std::size_t count, double* values,
             Eigen::Vector3d* gradients) const override;
  std::string name() const override { return "embree"; }
  std::size_t memory_bytes() const override;
  std::string report() const override { return solid_.report.summary(); }
  // Where the mesh bounds a closed solid; an open mesh's sign may change away from its
  // surface (across a hole, a rim curtain).
  bool exact() const override { return solid_.report.closed_solid(); }
  // Where the mesh bounds a closed solid: closest-point distances (EmbreeMeshQuery::
  // distances_near) without the signs' winding numbers.
  bool unsigned_distances(const Eigen::Vector3d* points, std::size_t count, double cap,
                          double* distances) const override;
  // hints[k]: the closest triangle found for this point before; its distance bounds the
  // search from the start. `hints` may be null (query()).
  void query_with_hints(const Eigen::Vector3d* points, std::size_t count, double* values,
                        Eigen::Vector3d* gradients, int* hints) const override;
  // The solid it signs: its union surface is what the vdb grid is built from.
  const SolidMesh& solid() const { return solid_; }

 private:
  // One point; the distance to `bound_triangle` (-1: none) bounds the search. Returns the
  // closest triangle, -1 when there is none.
  int query_one(const Eigen::Vector3d& p, int bound_triangle, double& value,
                Eigen::Vector3d* gradient) const;

  SolidMesh solid_;
  std::unique_ptr<EmbreeMeshQuery> mesh_query_;  // over solid_.surface
  std::vector<Eigen::Vector3d> face_normals_;    // unit, outward, per surface triangle
  bool open_ = false;  // not a closed solid: "behind a face" asks w
};

}  // namespace motionopt
