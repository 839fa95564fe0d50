// --terrain everywhere: a PARC ms pickle or JSON motion file (its terrain_data heightfield),
// a triangle mesh (.obj .ply .stl .off), an MJCF scene (.xml: its static geoms,
// geometry/scene/mjcf_scene.h) or a cached .vdb grid; and the SDF backend for it.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "experiments/app/config.h"
#include "geometry/signed_distance.h"
#include "geometry/terrain.h"

namespace motionopt {

// Depth of the floor under a heightfield's blocky mesh (the SDF columns are unbounded).
inline constexpr double kHeightfieldMeshFloorDepth = 1.0;
// Depth of the floor under an open terrain sheet closed by terrain.close_open_mesh.
inline constexpr double kOpenSheetFloorDepth = 1.0;

// A heightfield terrain with its closed blocky mesh.
Terrain terrain_from_heightfield(const Heightfield& heightfield, const std::string& source);

// Throws UsageError for a missing file or an unknown extension, std::runtime_error for a
// file that holds no terrain, std::invalid_argument (io's, naming the field) or
// std::runtime_error for one that cannot be parsed. ms and JSON files are read by io's
// read_terrain_data, so --terrain X gives the heightfield X gives as a motion file. A .vdb file (a grid the vdb backend cached)
// gives a terrain with only grid_file set: no mesh, no heightfield, its SDF the grid's (band
// value beyond the band); the grid is read by make_terrain_sdf.
// An .xml scene keeps its visual-only geoms when include_visual_geoms; what it ignored is
// noted on stderr in one line.
Terrain load_terrain_file(const std::string& path, bool include_visual_geoms = false);

// The terrain of a clip: the file `terrain_path` when not empty, else the motion file's own
// terrain_data (source "<motion_path> (terrain_data)"); nullopt when there is neither.
std::optional<Terrain> clip_terrain(const std::string& terrain_path,
                                    const std::optional<Heightfield>& motion_terrain,
                                    const std::string& motion_path,
                                    bool include_visual_geoms = false);
// Same, but throws UsageError naming the motion file when there is neither.
Terrain require_clip_terrain(const std::string& terrain_path,
                             const std::optional<Heightfield>& motion_terrain,
                             const std::string& motion_path, bool include_visual_geoms = false);
// --terrain when given, else the config's terrain.file (resolved), else empty.
std::string terrain_path_of(const std::string& flag_path, const Config& config);

// Throws UsageError for a .vdb grid terrain, saying that `what` (e.g. "view") needs a mesh.
void require_terrain_mesh(const Terrain& terrain, const std::string& what);

struct TerrainSdf {
  std::unique_ptr<SignedDistance> sdf;
  std::string backend;  // the backend actually used ("auto" resolved)
};
// "auto": the exact heightfield SDF for heightfields, vdb for meshes and .vdb grids,
// primitives for scenes of analytic solids only (vdb for scenes with meshes or hfields);
// embree instead of vdb for a mesh with open edges unless close_open_mesh is set.
TerrainSdf make_terrain_sdf(const Terrain& terrain, const TerrainConfig& config);

}  // namespace motionopt
