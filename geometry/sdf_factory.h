// Chooses a SignedDistance backend by the name used in configs.
#pragma once

#include <memory>
#include <string>

#include "geometry/signed_distance.h"
#include "geometry/terrain.h"

namespace motionopt {

struct SdfOptions {
  std::string backend = "heightfield";  // "heightfield", "vdb", "mesh-exact", "embree"
  double voxel_size = 0.02;             // vdb: metres
  double exterior_band = 1.0;           // vdb: metres of exact-ish distance above the surface
  double interior_band = 0.3;           // vdb: metres below the surface
  std::string cache_dir;                // vdb: where .vdb grids are cached; empty: no cache
};

// Throws std::invalid_argument when the backend is unknown or cannot take this terrain
// (e.g. "heightfield" for a mesh terrain), naming both.
std::unique_ptr<SignedDistance> make_signed_distance(const Terrain& terrain,
                                                     const SdfOptions& options);

}  // namespace motionopt
