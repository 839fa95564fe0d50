// The "vdb" backend as a table of entry points, built into its own loadable module
// (libmotionopt_vdb.so, geometry/vdb/vdb_plugin.cpp) and opened on first use
// (geometry/vdb_backend_loader.h). Why: OpenVDB's shared library makes the dynamic linker
// bind about 57,000 symbols when it is loaded (it is linked with BIND_NOW), about 40 ms on
// this project's machines; linked into the command line, every run paid it, including
// `--help` and runs on other backends. Only OpenVDB-free types cross this boundary.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "geometry/sdf_factory.h"
#include "geometry/signed_distance.h"
#include "geometry/triangle_mesh.h"
#include "geometry/vdb/vdb_signed_distance.h"

namespace motionopt {

// What the loader needs of a grid file opened on its own (VdbSignedDistance's accessors).
struct VdbGridFile {
  std::unique_ptr<SignedDistance> sdf;
  bool has_box = false;  // grid_box: false for an empty grid
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
  double voxel_size = 0.0;
  double background = 0.0;
};

// Each entry is VdbSignedDistance's constructor or factory of the same arguments, and
// throws what it throws.
struct VdbBackend {
  int version = 0;  // kVdbBackendVersion of the module's build
  std::unique_ptr<SignedDistance> (*from_mesh)(const TriangleMesh& mesh, const SdfOptions& options,
                                               std::shared_ptr<const SignedDistance> far_field);
  std::unique_ptr<SignedDistance> (*from_solids)(const std::vector<VdbSolid>& solids,
                                                 std::uint64_t content_key,
                                                 const SdfOptions& options,
                                                 std::shared_ptr<const SignedDistance> far_field);
  VdbGridFile (*open_grid_file)(const std::string& path);
};

// Bumped whenever VdbBackend, VdbGridFile, SdfOptions or VdbSolid change layout: a module of
// another build is refused rather than misread.
constexpr int kVdbBackendVersion = 1;

}  // namespace motionopt

// The module's one exported symbol.
extern "C" const motionopt::VdbBackend* motionopt_vdb_backend();
