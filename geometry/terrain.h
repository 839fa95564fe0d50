// A terrain is a PARC heightfield, a triangle mesh or a scene of solids; either can be turned
// into another kind where the backends need it (heightfield -> closed blocky mesh, solids ->
// tessellated mesh).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "geometry/heightfield.h"
#include "geometry/solid.h"
#include "geometry/triangle_mesh.h"

namespace motionopt {

struct Terrain {
  std::optional<Heightfield> heightfield;  // set for heightfield terrains
  TriangleMesh mesh;  // set (built from the heightfield if needed) unless grid_file is
  std::string source;
  // A cached vdb SDF grid (.vdb) standing for the terrain: no mesh, no heightfield; only the
  // "vdb" backend can answer for it (VdbSignedDistance::open_grid_file).
  std::string grid_file;
  // A scene terrain (an MJCF file's static geoms): the union of these solids; `mesh` is
  // their tessellation (geometry/solid_tessellation.h) for the mesh backends.
  std::vector<Solid> solids;
};

// A heightfield terrain (validated); its mesh is heightfield_to_mesh(hf, floor_depth), the
// floor floor_depth below the lowest cell. `source` defaults to "heightfield NX x NY".
Terrain terrain_from_heightfield(Heightfield heightfield, double floor_depth = 1.0,
                                 std::string source = "");
// A mesh terrain (no heightfield), its source the mesh's (or "mesh"). Throws
// std::invalid_argument naming the source when the mesh has no triangles, bad indices or
// non-finite vertices. (One parameter only: experiments/ has a two-parameter helper of the
// same name that argument-dependent lookup would otherwise make ambiguous.)
Terrain terrain_from_mesh(TriangleMesh mesh);
// A scene terrain of `solids` (at least one) with their tessellated mesh.
Terrain terrain_from_solids(std::vector<Solid> solids, std::string source);

}  // namespace motionopt
