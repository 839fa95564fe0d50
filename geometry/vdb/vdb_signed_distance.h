// "vdb": an OpenVDB narrow-band level set of a closed triangle mesh (heightfields through
// their closed blocky mesh), built with meshToVolume(DISABLE_RENORMALIZATION) so the band
// holds near-exact distances; or of a union of solids, filled from their signed distances at
// the voxel centres: a scene's solids each with its own, or a mesh of several closed
// components (one OBJ of a level; make_signed_distance) each over its own box, all with the
// union surface's exact SDF (evaluated once per leaf). Where an SDF gives unsigned distances
// cheaply (Embree on a closed solid), a leaf takes those and carries signs from voxel to
// voxel, asking the SDF only where no sign reaches. A query reads the 8 voxels around the
// point and returns the trilinear interpolant and that same interpolant's gradient, so value
// and gradient agree (the gradient jumps across voxel faces).
//
// Reach: a point is answered by the grid when all 8 voxel values lie inside the trusted
// band, |v| < band - 1 voxel (exterior_band above, interior_band below the surface);
// otherwise (far above, deep inside, outside the grid) the far-field backend answers
// (exact: Embree or the heightfield SDF, chosen by make_signed_distance; with SdfOptions
// vdb_far_field "coarse" a coarser VdbSignedDistance of the same mesh, itself backed by the
// exact one). Without a far field such points get the clamped grid value (+-band) and a
// gradient that fades to zero.
// Values switch from grid to far field with a jump below the grid's error (~1 voxel).
//
// Cache: with options.cache_dir set, grids are stored as <cache_dir>/sdf-<hash>.vdb, the
// hash covering the mesh (vertices, triangles) or the solids (content key and boxes) and
// voxel size and band widths. The file holds
// one float grid "sdf" in world units whose transform maps voxels to world positions, plus
// the band widths as metadata (motionopt_exterior_band, motionopt_interior_band, metres), so
// open_grid_file can answer from it without the mesh.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "geometry/sdf_factory.h"
#include "geometry/signed_distance.h"
#include "geometry/triangle_mesh.h"

namespace motionopt {

// One solid of a union a grid is filled from (the solids constructor).
struct VdbSolid {
  // World box holding the part of the solid the grid covers (for an unbounded plane, the
  // caller's choice of extent; beyond the grid the far field answers).
  Eigen::Vector3d lo, hi;
  // The solid's own signed distance, or one shared by several parts (evaluated once per leaf).
  std::shared_ptr<const SignedDistance> sdf;
};

class VdbSignedDistance : public SignedDistance {
 public:
  // Uses options.voxel_size, exterior_band, interior_band and cache_dir. Throws
  // std::invalid_argument for an empty mesh, voxel_size <= 0 or a band under 3 voxels.
  VdbSignedDistance(const TriangleMesh& mesh, const SdfOptions& options,
                    std::shared_ptr<const SignedDistance> far_field);
  // The union of `solids` (the minimum of their signed distances, as UnionSignedDistance;
  // parts may share one SDF), its value computed at every voxel centre within the bands of
  // some solid's box: the band holds exact values at the nodes, so outside the union a
  // trilinear value is within sqrt(3)/2 voxel of the exact distance (the minimum is
  // 1-Lipschitz, which the leaf skipping relies on). Voxel centres lie at
  // integer multiples of voxel_size in the world. Deep inside (beyond the interior band) the
  // leaves the boxes reach are inside tiles; elsewhere untouched space reads as outside.
  // content_key names the solids in the cache (the caller's hash of their content; the boxes
  // and options are hashed here). Throws std::invalid_argument for no solids, a null sdf, a
  // non-finite or empty box, and the bad options the mesh constructor refuses.
  VdbSignedDistance(const std::vector<VdbSolid>& solids, std::uint64_t content_key,
                    const SdfOptions& options, std::shared_ptr<const SignedDistance> far_field);
  ~VdbSignedDistance() override;

  void query(const Eigen::Vector3d* points, std::size_t count, double* values,
             Eigen::Vector3d* gradients) const override;
  std::string name() const override { return "vdb"; }
  // Grid plus far field.
  std::size_t memory_bytes() const override;
  std::string report() const override;  // the far field's (how it read the mesh)

  // A grid file the cache wrote, on its own: no mesh, no far field. Inside the trusted band it
  // answers exactly as the backend that wrote it; beyond the band, deep inside or outside the
  // grid a point gets the clamped grid value (+-band) and a gradient that fades to zero, as
  // the backend without a far field does. Throws std::runtime_error naming the file when it
  // cannot be read or is not such a grid (no float grid "sdf", or no band metadata, as in
  // cache files written before the cache stored it).
  static std::unique_ptr<VdbSignedDistance> open_grid_file(const std::string& path);

  std::size_t grid_memory_bytes() const;
  std::size_t active_voxel_count() const;
  bool loaded_from_cache() const;  // also true for open_grid_file
  std::string cache_file() const;  // empty without cache_dir; the file for open_grid_file
  // Values the grid answers for itself: -interior_limit < phi < exterior_limit (metres).
  double exterior_limit() const;
  double interior_limit() const;
  double voxel_size() const;
  double background() const;  // the grid's value where nothing was stored (outside): +band
  // World box beyond which the grid holds only its background (leaves and tiles, grown by the
  // voxel interpolation reaches); false for an empty grid.
  bool grid_box(Eigen::Vector3d* lo, Eigen::Vector3d* hi) const;

 private:
  VdbSignedDistance();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace motionopt
