#include "geometry/terrain.h"

#include <stdexcept>
#include <utility>

#include "geometry/heightfield_mesh.h"
#include "geometry/mesh_check.h"
#include "geometry/solid_tessellation.h"

namespace motionopt {

Terrain terrain_from_heightfield(Heightfield heightfield, double floor_depth, std::string source) {
  if (source.empty()) {
    source =
        "heightfield " + std::to_string(heightfield.nx) + " x " + std::to_string(heightfield.ny);
  }
  heightfield.validate(source.c_str());
  Terrain t;
  t.mesh = heightfield_to_mesh(heightfield, floor_depth);
  t.mesh.source = source;
  t.heightfield = std::move(heightfield);
  t.source = std::move(source);
  return t;
}

Terrain terrain_from_mesh(TriangleMesh mesh) {
  const std::string source = mesh.source.empty() ? "mesh" : mesh.source;
  const MeshReport r = check_mesh(mesh);
  if (mesh.triangles.empty() || r.invalid_indices > 0 || r.non_finite_vertices > 0) {
    throw std::invalid_argument(source +
                                ": a terrain mesh needs triangles with valid indices and "
                                "finite vertices; got " +
                                r.summary());
  }
  Terrain t;
  t.mesh = std::move(mesh);
  t.mesh.source = source;
  t.source = source;
  return t;
}

Terrain terrain_from_solids(std::vector<Solid> solids, std::string source) {
  if (solids.empty())
    throw std::invalid_argument(source + ": the scene has no static solid geoms to make a terrain of");
  Terrain t;
  t.mesh = tessellate_solids(solids);
  t.mesh.source = source + " (tessellated)";
  t.solids = std::move(solids);
  t.source = std::move(source);
  return t;
}

}  // namespace motionopt
