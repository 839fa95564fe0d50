#include "geometry/sdf_factory.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "geometry/cgal/cgal_signed_distance.h"
#include "geometry/embree/embree_signed_distance.h"
#include "geometry/embree/open_mesh_distance_bound.h"
#include "geometry/heightfield_mesh.h"
#include "geometry/heightfield_sdf.h"
#include "geometry/mesh_check.h"
#include "geometry/mesh_hash.h"
#include "geometry/primitive_distance.h"
#include "geometry/primitives_signed_distance.h"
#include "geometry/sampled_distance_bound.h"
#include "geometry/solid_tessellation.h"
#include "geometry/union_signed_distance.h"
#include "geometry/vdb_backend_loader.h"

namespace motionopt {
namespace {

std::string terrain_name(const Terrain& terrain) {
  if (!terrain.source.empty()) return terrain.source;
  if (!terrain.mesh.source.empty()) return terrain.mesh.source;
  return terrain.heightfield ? "<heightfield>" : "<mesh>";
}

// What was refused, in the user's terms: the terrain (its file) and the backend asked for it.
std::string where(const Terrain& terrain, const SdfOptions& options) {
  return "terrain '" + terrain_name(terrain) + "', backend \"" + options.backend + "\"";
}

// The mesh the mesh backends work on: the terrain's own, else the heightfield's.
TriangleMesh terrain_mesh(const Terrain& terrain, const SdfOptions& options) {
  if (!terrain.mesh.triangles.empty()) return terrain.mesh;
  if (!terrain.heightfield)
    throw std::invalid_argument(where(terrain, options) +
                                ": terrain has neither a mesh nor a heightfield");
  TriangleMesh mesh = heightfield_to_mesh(*terrain.heightfield, options.mesh_floor_depth);
  mesh.source = terrain_name(terrain) + " (heightfield mesh)";
  return mesh;
}

bool coarse_far_field(const SdfOptions& o) { return o.vdb_far_field == "coarse"; }

// The coarse grid's settings: the same mesh, its own voxel and bands, no cache of its own
// (it shares cache_dir; its file name hashes its own settings).
SdfOptions coarse_options(const SdfOptions& o) {
  SdfOptions c = o;
  c.voxel_size = o.vdb_far_voxel_size;
  c.exterior_band = o.vdb_far_exterior_band;
  c.interior_band = 3.0 * o.vdb_far_voxel_size;  // the least a grid takes
  return c;
}

void check_vdb_far_field(const Terrain& terrain, const SdfOptions& o) {
  auto fail = [&](const std::string& what) {
    return std::invalid_argument(where(terrain, o) + ": SdfOptions." + what);
  };
  if (o.vdb_far_field != "exact" && !coarse_far_field(o))
    throw fail("vdb_far_field: expected \"exact\" or \"coarse\", got \"" + o.vdb_far_field +
               "\"");
  if (!coarse_far_field(o)) return;
  if (!(o.vdb_far_voxel_size >= o.voxel_size) || !std::isfinite(o.vdb_far_voxel_size))
    throw fail("vdb_far_voxel_size: expected a finite size >= voxel_size (" +
               std::to_string(o.voxel_size) + " m), got " +
               std::to_string(o.vdb_far_voxel_size));
  const double least = std::max(o.exterior_band, 3.0 * o.vdb_far_voxel_size);
  if (!(o.vdb_far_exterior_band >= least * (1.0 - 1e-9)) ||
      !std::isfinite(o.vdb_far_exterior_band))
    throw fail("vdb_far_exterior_band: expected a finite band >= exterior_band and >= 3 "
               "far-field voxels (" +
               std::to_string(least) + " m), got " + std::to_string(o.vdb_far_exterior_band));
}

double band_voxels(double area, const SdfOptions& o) {
  return area * (o.exterior_band + o.interior_band) /
         (o.voxel_size * o.voxel_size * o.voxel_size);
}

void check_vdb_size(const Terrain& terrain, const TriangleMesh& mesh, const SdfOptions& o) {
  // A voxel size of 0 would estimate "inf GB"; VdbSignedDistance names the bad setting.
  if (!(o.voxel_size > 0.0)) return;
  double area = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles)
    area += 0.5 * (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                      .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]])
                      .norm();
  double voxels = band_voxels(area, o);
  if (coarse_far_field(o)) voxels += band_voxels(area, coarse_options(o));
  const double gigabytes = 8.0 * voxels / 1e9;
  if (gigabytes > o.vdb_max_gigabytes)
    throw std::invalid_argument(
        where(terrain, o) + ": the grid would take about " + std::to_string(gigabytes) +
        " GB (surface " + std::to_string(area) + " m^2, voxel_size " +
        std::to_string(o.voxel_size) + " m, bands " + std::to_string(o.exterior_band) + " + " +
        std::to_string(o.interior_band) + " m" +
        (coarse_far_field(o) ? ", plus the coarse far-field grid" : "") +
        "), above vdb_max_gigabytes " +
        std::to_string(o.vdb_max_gigabytes) +
        "; use a coarser voxel_size or thinner bands (beyond the band an exact far field "
        "answers anyway)");
}

// The box of a mesh's vertices (inf, -inf for none).
void vertex_box(const TriangleMesh& mesh, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  hi = -lo;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
}

// A scene on vdb: each solid's own exact signed distance (analytic, or Embree on the
// triangles of one mesh or hfield) fills the grid at the voxel centres, and their union
// answers beyond it. No tessellation of the whole scene, no union-surface mesh.
std::unique_ptr<SignedDistance> make_scene_vdb(const Terrain& terrain, const SdfOptions& options) {
  std::vector<VdbSolid> parts;
  std::vector<Solid> analytic;
  std::vector<std::shared_ptr<const SignedDistance>> members;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> member_boxes;
  std::vector<const Solid*> unbounded_planes;
  Eigen::Vector3d others_lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d others_hi = -others_lo;
  for (const Solid& s : terrain.solids) {
    VdbSolid part;
    if (s.type == SolidType::kPlane && !s.bounded_plane()) {
      unbounded_planes.push_back(&s);
      continue;
    }
    if (is_analytic(s.type)) {
      solid_world_box(s, part.lo, part.hi);
      part.sdf = std::make_shared<PrimitivesSignedDistance>(std::vector<Solid>{s}, s.name);
      analytic.push_back(s);
    } else {
      TriangleMesh mesh = tessellate_solids({s});
      mesh.source = terrain_name(terrain) + ": " + s.name;
      vertex_box(mesh, part.lo, part.hi);
      part.sdf = std::make_shared<EmbreeSignedDistance>(mesh);
      members.push_back(part.sdf);
      member_boxes.emplace_back(part.lo, part.hi);
    }
    others_lo = others_lo.cwiseMin(part.lo);
    others_hi = others_hi.cwiseMax(part.hi);
    parts.push_back(std::move(part));
  }
  // An unbounded plane's grid covers the other solids grown by the tessellation's margin (the
  // slab the mesh backends see); a level one only its bands. Beyond, the far field is exact.
  const double margin = TessellationOptions().plane_margin;
  for (const Solid* plane : unbounded_planes) {
    VdbSolid part;
    if (others_lo.allFinite()) {
      part.lo = others_lo.array() - margin;
      part.hi = others_hi.array() + margin;
    } else {
      part.lo = plane->pos.array() - margin;
      part.hi = plane->pos.array() + margin;
    }
    const Eigen::Vector3d up = plane->rot * Eigen::Vector3d::UnitZ();
    if (std::abs(up.z()) > 1.0 - 1e-12) {  // level: the grid grows the box by the bands
      part.lo.z() = plane->pos.z() - (up.z() > 0 ? options.interior_band : 0.0);
      part.hi.z() = plane->pos.z() + (up.z() > 0 ? 0.0 : options.interior_band);
    }
    part.sdf = std::make_shared<PrimitivesSignedDistance>(std::vector<Solid>{*plane}, plane->name);
    analytic.push_back(*plane);
    parts.push_back(std::move(part));
  }
  if (!analytic.empty()) {
    members.insert(members.begin(), std::make_shared<PrimitivesSignedDistance>(
                                        std::move(analytic), terrain_name(terrain)));
    const Eigen::Vector3d inf = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    member_boxes.insert(member_boxes.begin(), {-inf, inf});
  }
  // Each mesh or hfield is asked only about points its box does not rule out.
  std::shared_ptr<const SignedDistance> far_field = std::make_shared<UnionSignedDistance>(
      std::move(members), std::move(member_boxes), "scene union");
  const std::uint64_t key = solids_content_hash(terrain.solids);
  if (coarse_far_field(options))
    far_field = vdb_backend().from_solids(parts, key, coarse_options(options), far_field);
  return vdb_backend().from_solids(parts, key, options, std::move(far_field));
}

// A closed mesh of overlapping components on vdb (one OBJ of a level): one part per component
// (its vertex box), all answered by the union surface's exact SDF, so the grid holds the
// union's true distances (as meshToVolume of that surface would, within its error) and its
// winding-number signs, where meshToVolume's flood fill missed signs inside overlaps and
// needed twice the memory (the 112-solid overlap scene at 2 cm: 274 -> 134 MiB). Each leaf
// evaluates the shared SDF once (fill_from_solids dedupes parts by SDF). Empty for one
// component, components that neither cross nor bury faces of each other (the bundled overhang:
// its grid stays meshToVolume's, bit for bit), or an open mesh.
std::vector<VdbSolid> component_parts(const EmbreeSignedDistance& union_sdf,
                                      std::shared_ptr<const SignedDistance> shared) {
  const SolidMeshReport& report = union_sdf.solid().report;
  if (!report.closed_solid() || report.components < 2 ||
      (report.dropped_triangles == 0 && report.split_triangles == 0))
    return {};
  const SolidMesh& solid = union_sdf.solid();
  const TriangleMesh& mesh = solid.oriented;
  const std::vector<int> component = triangle_components(mesh, weld_by_position(mesh));
  const Eigen::Vector3d inf = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  std::vector<VdbSolid> parts;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (static_cast<std::size_t>(component[t]) >= parts.size())
      parts.push_back({inf, -inf, shared});
    VdbSolid& part = parts[component[t]];
    for (int k = 0; k < 3; ++k) {
      part.lo = part.lo.cwiseMin(mesh.vertices[mesh.triangles[t][k]]);
      part.hi = part.hi.cwiseMax(mesh.vertices[mesh.triangles[t][k]]);
    }
  }
  return parts;
}

std::uint64_t mesh_components_key(const TriangleMesh& mesh) {
  Fnv1a f;
  f.bytes("motionopt-mesh-components", 25);
  hash_mesh(f, mesh);
  return f.h;
}

}  // namespace

namespace {

std::unique_ptr<SignedDistance> make_backend(const Terrain& terrain, const SdfOptions& options) {
  const std::string& name = options.backend;
  if (name == "heightfield") {
    if (!terrain.heightfield)
      throw std::invalid_argument(
          where(terrain, options) + ": needs a heightfield terrain, but this terrain is " +
          (terrain.solids.empty() ? "a triangle mesh; use \"vdb\", \"embree\" or \"mesh-exact\""
                                  : "an MJCF scene; use \"primitives\", \"vdb\", \"embree\" "
                                    "or \"mesh-exact\""));
    return std::make_unique<HeightfieldSignedDistance>(*terrain.heightfield);
  }
  if (name == "primitives") {
    if (terrain.solids.empty())
      throw std::invalid_argument(where(terrain, options) +
                                  ": needs a scene terrain (an MJCF file of plane, box, sphere, "
                                  "capsule, cylinder and ellipsoid geoms); this terrain is a " +
                                  (terrain.heightfield ? "heightfield; use \"heightfield\""
                                                       : "triangle mesh; use \"vdb\", "
                                                         "\"embree\" or \"mesh-exact\""));
    return std::make_unique<PrimitivesSignedDistance>(terrain.solids, terrain_name(terrain));
  }
  if (name != "vdb" && name != "mesh-exact" && name != "embree")
    throw std::invalid_argument(where(terrain, options) +
                                ": unknown backend; expected one of \"heightfield\", \"vdb\", "
                                "\"mesh-exact\", \"embree\", \"primitives\"");
  const TriangleMesh mesh = terrain_mesh(terrain, options);
  if (name == "embree") return std::make_unique<EmbreeSignedDistance>(mesh);
  if (name == "mesh-exact") return std::make_unique<CgalSignedDistance>(mesh);
  check_vdb_far_field(terrain, options);
  check_vdb_size(terrain, mesh, options);
  if (!terrain.solids.empty()) return make_scene_vdb(terrain, options);
  std::shared_ptr<const SignedDistance> far_field;
  // The grid is built from the union surface: faces inside another component get no band
  // (fewer voxels) and give no false depths inside overlaps.
  const TriangleMesh* grid_mesh = &mesh;
  std::vector<VdbSolid> parts;
  if (terrain.heightfield) {  // exact for the terrain as defined (unbounded columns)
    far_field = std::make_shared<HeightfieldSignedDistance>(*terrain.heightfield);
  } else {
    auto embree = std::make_shared<EmbreeSignedDistance>(mesh);
    // Embree and mesh-exact sign any mesh by winding number; vdb's grid is signed by
    // OpenVDB's flood fill, which leaks through an open rim. Open edges of faces with air on
    // both sides (a dangling fin, left out of the union surface) leak nothing.
    if (embree->solid().report.open_rim_edges > 0) {
      const MeshReport report = check_mesh(mesh);
      if (report.boundary_edges > 0)
        throw std::invalid_argument(
            where(terrain, options) +
            ": needs a closed mesh (OpenVDB signs its grid by flood fill); got " +
            report.summary() +
            ". Close the mesh, or use backend \"embree\" or \"mesh-exact\", which sign open "
            "meshes by winding number.");
    }
    grid_mesh = &embree->solid().surface;
    far_field = embree;
    parts = component_parts(*embree, embree);
  }
  if (!parts.empty()) {
    const std::uint64_t key = mesh_components_key(mesh);
    if (coarse_far_field(options))
      far_field = vdb_backend().from_solids(parts, key, coarse_options(options), far_field);
    return vdb_backend().from_solids(parts, key, options, std::move(far_field));
  }
  if (coarse_far_field(options))
    far_field = vdb_backend().from_mesh(*grid_mesh, coarse_options(options), far_field);
  return vdb_backend().from_mesh(*grid_mesh, options, std::move(far_field));
}

// A cached grid on its own: clamped to its band (background beyond its box), and trusted
// within about a voxel like any vdb grid.
std::unique_ptr<SignedDistance> open_cached_grid(const Terrain& terrain,
                                                 const SdfOptions& options) {
  if (options.backend != "vdb")
    throw std::invalid_argument(where(terrain, options) + ": the terrain is the cached grid '" +
                                terrain.grid_file +
                                "', without mesh or heightfield; only backend \"vdb\" reads it");
  VdbGridFile grid = vdb_backend().open_grid_file(terrain.grid_file);
  if (grid.has_box) {
    SampledDistanceBoundOptions o;
    o.slack = grid.voxel_size;
    o.ceiling = grid.background;
    grid.sdf->set_distance_bound(
        std::make_shared<SampledDistanceBound>(*grid.sdf, grid.lo, grid.hi, o));
  }
  return std::move(grid.sdf);
}

// The bound of the solid the backend answers for: the blocky heightfield's own (vdb on a
// heightfield uses it as its far field), else the backend sampled over its mesh's box (the
// mesh backends on a heightfield terrain answer for its closed mesh, not the columns).
std::shared_ptr<const DistanceBound> make_distance_bound(const Terrain& terrain,
                                                         const SdfOptions& options,
                                                         const SignedDistance& sdf) {
  if (terrain.heightfield && options.backend == "vdb")
    return std::make_shared<HeightfieldDistanceBound>(*terrain.heightfield);
  // Sampled bounds need 1-Lipschitz values. An open mesh's sign also changes away from its
  // faces (across a hole, below a rim's curtain): its bound proves balls outside by the
  // winding number, which signs both backends there.
  if ((options.backend == "embree" || options.backend == "mesh-exact") && !sdf.exact()) {
    const auto* embree = dynamic_cast<const EmbreeSignedDistance*>(&sdf);
    const auto* cgal = dynamic_cast<const CgalSignedDistance*>(&sdf);
    return std::make_shared<OpenMeshDistanceBound>(embree ? embree->solid() : cgal->solid());
  }
  // The backend's mesh (terrain_mesh) without checking it again.
  const TriangleMesh mesh =
      terrain.mesh.triangles.empty() ? terrain_mesh(terrain, options) : TriangleMesh();
  const TriangleMesh& solid = terrain.mesh.triangles.empty() ? mesh : terrain.mesh;
  Eigen::Vector3d lo, hi;
  vertex_box(solid, lo, hi);
  SampledDistanceBoundOptions o;
  // The primitives backend answers for an unbounded plane's whole half-space, beyond the box
  // of its tessellated slab (the mesh backends answer for the slab).
  if (options.backend == "primitives")
    for (const Solid& s : terrain.solids)
      if (s.type == SolidType::kPlane && !s.bounded_plane()) {
        const Eigen::Vector3d up = s.rot * Eigen::Vector3d::UnitZ();
        o.half_spaces.emplace_back(up.x(), up.y(), up.z(), -up.dot(s.pos));
      }
  // vdb's values are trusted within about a voxel (the coarse far field within its own).
  if (options.backend == "vdb")
    o.slack = coarse_far_field(options) ? options.vdb_far_voxel_size : options.voxel_size;
  return std::make_shared<SampledDistanceBound>(sdf, lo, hi, o);
}

}  // namespace

std::unique_ptr<SignedDistance> make_signed_distance(const Terrain& terrain,
                                                     const SdfOptions& options) {
  if (!terrain.grid_file.empty()) return open_cached_grid(terrain, options);
  std::unique_ptr<SignedDistance> sdf = make_backend(terrain, options);
  // A backend that brings its own bound keeps it.
  if (!sdf->distance_bound()) sdf->set_distance_bound(make_distance_bound(terrain, options, *sdf));
  return sdf;
}

}  // namespace motionopt
