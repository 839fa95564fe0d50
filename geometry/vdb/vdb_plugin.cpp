// libmotionopt_vdb.so: VdbSignedDistance behind the table of geometry/vdb/vdb_backend.h.
#include "geometry/vdb/vdb_backend.h"

namespace motionopt {
namespace {

std::unique_ptr<SignedDistance> from_mesh(const TriangleMesh& mesh, const SdfOptions& options,
                                          std::shared_ptr<const SignedDistance> far_field) {
  return std::make_unique<VdbSignedDistance>(mesh, options, std::move(far_field));
}

std::unique_ptr<SignedDistance> from_solids(const std::vector<VdbSolid>& solids,
                                            std::uint64_t content_key, const SdfOptions& options,
                                            std::shared_ptr<const SignedDistance> far_field) {
  return std::make_unique<VdbSignedDistance>(solids, content_key, options, std::move(far_field));
}

VdbGridFile open_grid_file(const std::string& path) {
  std::unique_ptr<VdbSignedDistance> grid = VdbSignedDistance::open_grid_file(path);
  VdbGridFile file;
  file.has_box = grid->grid_box(&file.lo, &file.hi);
  file.voxel_size = grid->voxel_size();
  file.background = grid->background();
  file.sdf = std::move(grid);
  return file;
}

}  // namespace
}  // namespace motionopt

extern "C" __attribute__((visibility("default"))) const motionopt::VdbBackend*
motionopt_vdb_backend() {
  static const motionopt::VdbBackend backend{motionopt::kVdbBackendVersion, motionopt::from_mesh,
                                             motionopt::from_solids, motionopt::open_grid_file};
  return &backend;
}
