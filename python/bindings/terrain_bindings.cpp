// motionopt.Terrain: a heightfield, a mesh (file or arrays), any terrain file the command
// line's --terrain takes, with the SDF backend and its options (the config's terrain keys).
#include <pybind11/stl.h>

#include "experiments/app/terrain_input.h"
#include "python/bindings/bound_types.h"

namespace motionopt::python {
namespace {

TerrainConfig terrain_config(const std::string& backend, const py::kwargs& options) {
  Config config;
  config.source = "keyword arguments";
  apply_config_override("terrain.backend=" + backend, config);
  if (options.contains("file"))
    throw std::invalid_argument("terrain.file: give the file as the path argument");
  apply_kwargs(options, config, "terrain.");
  return config.terrain;
}

TerrainHandle build(Terrain terrain, const TerrainConfig& config) {
  py::gil_scoped_release release;
  return make_terrain_handle(std::move(terrain), config);
}

// A terrain file as --terrain reads it (an .xml scene keeps its visual geoms when
// include_visual_geoms=True).
Terrain terrain_file(const std::string& path, const TerrainConfig& config) {
  require_file(path, "terrain");
  py::gil_scoped_release release;
  return load_terrain_file(path, config.include_visual_geoms);
}

Heightfield heightfield_argument(py::handle hf, py::handle min_point, double dx) {
  const py::array h = float_array(hf, "hf", {-1, -1});
  Heightfield out;
  out.nx = static_cast<int>(h.shape(0));
  out.ny = static_cast<int>(h.shape(1));
  out.heights = read_doubles(h, "hf");
  const std::vector<double> mp =
      read_doubles(float_array(min_point, "min_point", {2}), "min_point");
  out.min_point = Eigen::Vector2d(mp[0], mp[1]);
  out.dx = dx;
  out.validate("hf");
  return out;
}

TriangleMesh mesh_arguments(py::handle vertices, py::handle faces) {
  TriangleMesh mesh;
  mesh.vertices = read_vec3s(vertices, "vertices");
  if (faces.is_none()) throw WrongType("faces: expected an (M, 3) integer array, got None");
  const py::array f = py::array::ensure(faces);
  if (!f || (f.dtype().kind() != 'i' && f.dtype().kind() != 'u'))
    throw WrongType("faces: expected an (M, 3) integer array" +
                    (f ? ", got dtype " + std::string(py::str(f.dtype())) : std::string()));
  if (f.ndim() != 2 || f.shape(1) != 3) throw std::invalid_argument("faces: expected shape (M, 3)");
  const py::array_t<long long> idx = py::array_t<long long, py::array::forcecast>::ensure(f);
  const auto r = idx.unchecked<2>();
  const long long n = static_cast<long long>(mesh.vertices.size());
  for (py::ssize_t i = 0; i < r.shape(0); ++i) {
    for (int k = 0; k < 3; ++k)
      if (r(i, k) < 0 || r(i, k) >= n)
        throw std::invalid_argument("faces[" + std::to_string(i) + "]: vertex index " +
                                    std::to_string(r(i, k)) + " outside 0.." +
                                    std::to_string(n - 1));
    mesh.triangles.emplace_back(static_cast<int>(r(i, 0)), static_cast<int>(r(i, 1)),
                                static_cast<int>(r(i, 2)));
  }
  mesh.source = "mesh arrays";
  return mesh;
}

}  // namespace

TerrainHandle make_terrain_handle(Terrain terrain, const TerrainConfig& config) {
  TerrainHandle h;
  auto owned = std::make_shared<Terrain>(std::move(terrain));
  TerrainSdf sdf = make_terrain_sdf(*owned, config);
  h.terrain = owned;
  h.sdf = std::shared_ptr<const SignedDistance>(std::move(sdf.sdf));
  h.backend = sdf.backend;
  return h;
}

void bind_terrain(py::module_& m) {
  py::class_<TerrainHandle>(m, "Terrain",
                            "A terrain and its signed-distance backend. Build one with "
                            "Terrain.heightfield, Terrain.mesh or Terrain.file; options are the "
                            "config's terrain keys (voxel_size, exterior_band, far_field, ...)")
      .def_static(
          "heightfield",
          [](py::handle hf, py::handle min_point, double dx, const std::string& backend,
             const py::kwargs& options) {
            return build(terrain_from_heightfield(heightfield_argument(hf, min_point, dx),
                                                  "heightfield arrays"),
                         terrain_config(backend, options));
          },
          py::arg("hf"), py::arg("min_point"), py::arg("dx"), py::arg("backend") = "auto",
          "PARC's heightfield: hf[i, j] is the height of the cell centred at min_point + "
          "(i, j) * dx.")
      .def_static(
          "mesh",
          [](py::handle path_or_vertices, py::handle faces, const std::string& backend,
             const py::kwargs& options) {
            const TerrainConfig config = terrain_config(backend, options);
            if (py::isinstance<py::str>(path_or_vertices) ||
                py::hasattr(path_or_vertices, "__fspath__")) {
              const std::string path = py::str(path_or_vertices);
              Terrain terrain = terrain_file(path, config);
              if (terrain.heightfield || !terrain.grid_file.empty() || !terrain.solids.empty())
                throw std::invalid_argument("terrain: " + path +
                                            " is not a mesh file (use Terrain.file)");
              return build(std::move(terrain), config);
            }
            return build(terrain_from_mesh(mesh_arguments(path_or_vertices, faces)), config);
          },
          py::arg("path_or_vertices"), py::arg("faces") = py::none(), py::arg("backend") = "auto",
          "A triangle mesh: a file (.obj .ply .stl .off) or vertices (N, 3) and faces (M, 3).")
      .def_static(
          "file",
          [](const std::string& path, const std::string& backend, const py::kwargs& options) {
            const TerrainConfig config = terrain_config(backend, options);
            return build(terrain_file(path, config), config);
          },
          py::arg("path"), py::arg("backend") = "auto",
          "Any terrain the command line's --terrain takes: a motion file's terrain_data "
          "(.pkl .json), a mesh, an MJCF scene (.xml: its static geoms; "
          "include_visual_geoms=True keeps visual-only ones) or a cached .vdb grid.")
      .def_readonly("backend", &TerrainHandle::backend)
      .def_property_readonly("source", [](const TerrainHandle& t) { return t.terrain->source; })
      .def_property_readonly("kind",
                             [](const TerrainHandle& t) {
                               if (t.terrain->heightfield) return "heightfield";
                               if (!t.terrain->grid_file.empty()) return "grid";
                               if (!t.terrain->solids.empty()) return "scene";
                               return "mesh";
                             })
      .def_property_readonly("heightfield_arrays",
                             [](const TerrainHandle& t) -> py::object {
                               if (!t.terrain->heightfield) return py::none();
                               const Heightfield& h = *t.terrain->heightfield;
                               std::vector<double> heights = h.heights;
                               return py::make_tuple(
                                   owning_array(std::move(heights), {h.nx, h.ny}),
                                   py::make_tuple(h.min_point.x(), h.min_point.y()), h.dx);
                             })
      .def_property_readonly("memory_bytes",
                             [](const TerrainHandle& t) { return t.sdf->memory_bytes(); })
      .def(
          "signed_distance",
          [](const TerrainHandle& t, py::handle points, bool gradient) -> py::object {
            const std::vector<Vec3> p = read_vec3s(points, "points");
            std::vector<double> phi(p.size());
            std::vector<Vec3> grad(gradient ? p.size() : 0);
            {
              py::gil_scoped_release release;
              t.sdf->query(p.data(), p.size(), phi.data(), gradient ? grad.data() : nullptr);
            }
            const auto n = static_cast<py::ssize_t>(p.size());
            py::array_t<double> values = owning_array(std::move(phi), {n});
            if (!gradient) return std::move(values);
            return py::make_tuple(values, to_array(grad, {n, 3}));
          },
          py::arg("points"), py::arg("gradient") = false,
          "Signed distance (negative inside) of (N, 3) world points, and its gradient (N, 3) "
          "when asked.")
      .def("__repr__", [](const TerrainHandle& t) {
        return "<motionopt.Terrain '" + t.terrain->source + "', backend " + t.backend + ">";
      });
}

}  // namespace motionopt::python
