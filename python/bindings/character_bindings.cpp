// Character, Motion, MotionFile and BodyConstraint; motion files, forward kinematics, params
// and body points.
#include <pybind11/stl.h>

#include <filesystem>

#include "experiments/app/character_input.h"
#include "experiments/app/clip_input.h"
#include "experiments/app/terrain_input.h"
#include "kinematics/forward_kinematics.h"
#include "kinematics/mjcf_loader.h"
#include "python/bindings/bound_types.h"

namespace motionopt::python {
namespace {

MotionFileFormat format_from_name(const std::string& name) {
  if (name == "auto") return MotionFileFormat::kAuto;
  if (name == "ms" || name == "parc") return MotionFileFormat::kParcMs;
  if (name == "mimickit") return MotionFileFormat::kMimicKit;
  if (name == "json") return MotionFileFormat::kJson;
  throw std::invalid_argument("format: expected 'auto', 'ms', 'mimickit' or 'json', got '" + name +
                              "'");
}

MotionFrames make_motion(py::handle root_pos, py::handle root_rot, py::handle joint_rot,
                         py::handle contacts, double fps, const std::string& loop_mode) {
  MotionFrames m;
  m.root_pos = read_vec3s(root_pos, "root_pos");
  const int T = m.num_frames();
  if (T == 0) throw std::invalid_argument("root_pos: a motion needs at least one frame");
  m.root_rot = read_quats(float_array(root_rot, "root_rot", {T, 4}), "root_rot");
  const py::array jr = float_array(joint_rot, "joint_rot", {T, -1, 4});
  const std::vector<double> j = read_doubles(jr, "joint_rot");
  const int J = static_cast<int>(jr.shape(1));
  m.joint_rot.assign(T, std::vector<Quat>(J));
  for (int t = 0; t < T; ++t)
    for (int k = 0; k < J; ++k) {
      const double* q = &j[(static_cast<std::size_t>(t) * J + k) * 4];
      m.joint_rot[t][k] = Quat(q[3], q[0], q[1], q[2]);
    }
  if (!contacts.is_none()) {
    const py::array c = float_array(contacts, "contacts", {T, -1});
    const std::vector<double> v = read_doubles(c, "contacts");
    const int C = static_cast<int>(c.shape(1));
    m.contacts.assign(T, std::vector<double>(C));
    for (int t = 0; t < T; ++t)
      std::copy(v.begin() + static_cast<std::ptrdiff_t>(t) * C,
                v.begin() + static_cast<std::ptrdiff_t>(t + 1) * C, m.contacts[t].begin());
  }
  if (!(fps > 0.0) || !std::isfinite(fps))
    throw std::invalid_argument("fps: expected a positive number, got " + std::to_string(fps));
  m.fps = fps;
  m.loop_mode = loop_mode_from_string(loop_mode, "loop_mode");
  return m;
}

py::object joint_rot_array(const MotionFrames& m) {
  const int T = m.num_frames();
  const int J = T > 0 ? static_cast<int>(m.joint_rot[0].size()) : 0;
  std::vector<Quat> flat;
  flat.reserve(static_cast<std::size_t>(T) * J);
  for (const auto& frame : m.joint_rot) flat.insert(flat.end(), frame.begin(), frame.end());
  return to_array(flat, {T, J, 4});
}

py::object contacts_array(const MotionFrames& m) {
  if (m.contacts.empty()) return py::none();
  const int T = m.num_frames();
  const int C = static_cast<int>(m.contacts[0].size());
  std::vector<double> flat;
  flat.reserve(static_cast<std::size_t>(T) * C);
  for (const auto& frame : m.contacts) flat.insert(flat.end(), frame.begin(), frame.end());
  return owning_array(std::move(flat), {T, C});
}

py::tuple states_tuple(const BodyStates& s) {
  return py::make_tuple(to_array(s.pos, {s.num_frames, s.num_bodies, 3}),
                        to_array(s.rot, {s.num_frames, s.num_bodies, 4}));
}

py::list points_list(const BodyPoints& points) {
  py::list out;
  for (const auto& body : points)
    out.append(to_array(body, {static_cast<py::ssize_t>(body.size()), 3}));
  return out;
}

}  // namespace

bool is_params_tuple(py::handle obj) {
  return (py::isinstance<py::tuple>(obj) || py::isinstance<py::list>(obj)) && py::len(obj) == 3;
}

MotionParams params_argument(py::handle obj, const Model& model, const std::string& name) {
  if (!is_params_tuple(obj))
    throw WrongType(name + ": expected (root_pos, root_exp_map, joint_dof) arrays");
  const py::sequence s = py::reinterpret_borrow<py::sequence>(obj);
  MotionParams p;
  p.root_pos = read_matrix(s[0], name + " root_pos", 3);
  const int T = p.num_frames();
  p.root_exp_map =
      read_matrix(float_array(s[1], name + " root_exp_map", {T, 3}), name + " root_exp_map", 3);
  p.joint_dof = read_matrix(float_array(s[2], name + " joint_dof", {T, model.num_dofs()}),
                            name + " joint_dof", model.num_dofs());
  if (T == 0) throw std::invalid_argument(name + ": a motion needs at least one frame");
  validate_params(model, p, name.c_str());
  return p;
}

MotionFile motion_file_argument(py::handle obj, const Model& model, const std::string& name) {
  MotionFile file;
  if (py::isinstance<MotionFile>(obj)) {
    file = obj.cast<MotionFile>();
  } else if (py::isinstance<MotionFrames>(obj)) {
    file.motion = obj.cast<MotionFrames>();
    file.source = name;
  } else {
    throw WrongType(name + ": expected a motionopt.Motion or motionopt.MotionFile, got " +
                    std::string(py::str(py::type::handle_of(obj).attr("__name__"))));
  }
  validate_loaded_motion(model, file.motion, name);
  return file;
}

void bind_character(py::module_& m) {
  py::class_<Model, std::shared_ptr<Model>>(m, "Character",
                                            "A character: an MJCF model (bodies, joints, geoms)")
      .def(py::init([](const std::string& mjcf) {
             require_file(mjcf, "character");
             py::gil_scoped_release release;
             return std::make_shared<Model>(load_character_model(mjcf));
           }),
           py::arg("mjcf"))
      .def_static(
          "from_mjcf_string",
          [](const std::string& xml, const std::string& source_name, const std::string& base_dir) {
            return std::make_shared<Model>(parse_mjcf_string(xml, source_name, base_dir));
          },
          py::arg("xml"), py::arg("source_name") = "<string>", py::arg("base_dir") = "",
          "A character from MJCF text; mesh files resolve against base_dir.")
      .def_property_readonly("name", &Model::name)
      .def_property_readonly("source", &Model::source_file)
      .def_property_readonly("num_bodies", &Model::num_bodies)
      .def_property_readonly("num_dofs", &Model::num_dofs)
      .def_property_readonly("body_names",
                             [](const Model& model) {
                               std::vector<std::string> names;
                               for (const Body& b : model.bodies()) names.push_back(b.name);
                               return names;
                             })
      .def_property_readonly("contact_body_names",
                             [](const Model& model) {
                               std::vector<std::string> names;
                               for (int b : model.contact_body_indices())
                                 names.push_back(model.body(b).name);
                               return names;
                             })
      .def("body_index", &Model::require_body, py::arg("name"))
      .def("__repr__", [](const Model& model) {
        return "<motionopt.Character '" + model.name() +
               "': " + std::to_string(model.num_bodies()) + " bodies, " +
               std::to_string(model.num_dofs()) + " dofs>";
      });

  py::class_<MotionFrames>(m, "Motion",
                           "Frames of a motion: root position, root rotation (x, y, z, w), one "
                           "local rotation per non-root body, contacts per body")
      .def(py::init(&make_motion), py::arg("root_pos"), py::arg("root_rot"), py::arg("joint_rot"),
           py::arg("contacts") = py::none(), py::arg("fps") = 30.0, py::arg("loop_mode") = "CLAMP")
      .def_property_readonly("num_frames", &MotionFrames::num_frames)
      .def_property_readonly("root_pos",
                             [](const MotionFrames& f) {
                               return to_array(f.root_pos, {f.num_frames(), 3});
                             })
      .def_property_readonly("root_rot",
                             [](const MotionFrames& f) {
                               return to_array(f.root_rot, {f.num_frames(), 4});
                             })
      .def_property_readonly("joint_rot", &joint_rot_array)
      .def_property_readonly("contacts", &contacts_array)
      .def_readonly("fps", &MotionFrames::fps)
      .def_property_readonly(
          "loop_mode",
          [](const MotionFrames& f) { return std::string(loop_mode_string(f.loop_mode)); })
      .def("__repr__", [](const MotionFrames& f) {
        return "<motionopt.Motion: " + std::to_string(f.num_frames()) + " frames at " +
               std::to_string(f.fps) + " fps>";
      });

  py::class_<BodyConstraint>(m, "BodyConstraint",
                             "Body b stays at `point` (world) over frames start_frame..end_frame "
                             "(inclusive)")
      .def(py::init([](int start_frame, int end_frame, py::handle point) {
             const std::vector<Vec3> p =
                 read_vec3s(float_array(point, "point", {3}).reshape({1, 3}), "point");
             return BodyConstraint{start_frame, end_frame, p[0]};
           }),
           py::arg("start_frame"), py::arg("end_frame"), py::arg("point"))
      .def_readwrite("start_frame", &BodyConstraint::start_frame)
      .def_readwrite("end_frame", &BodyConstraint::end_frame)
      .def_property_readonly(
          "point",
          [](const BodyConstraint& c) { return to_array(std::vector<Vec3>{c.point}, {3}); })
      .def("__repr__", [](const BodyConstraint& c) {
        return "<motionopt.BodyConstraint frames " + std::to_string(c.start_frame) + ".." +
               std::to_string(c.end_frame) + ">";
      });

  py::class_<MotionFile>(m, "MotionFile",
                         "A motion file's contents: the motion, its terrain_data heightfield and "
                         "body constraints when present, and what else it held (kept on rewrite)")
      .def_property(
          "motion", [](const MotionFile& f) { return f.motion; },
          [](MotionFile& f, const MotionFrames& motion) {
            f.motion = motion;
            f.exact_frames.reset();
          })
      .def_property_readonly(
          "terrain",
          [](const MotionFile& f) -> py::object {
            if (!f.terrain) return py::none();
            return py::cast(make_terrain_handle(
                terrain_from_heightfield(*f.terrain, f.source + " (terrain_data)"),
                TerrainConfig{}));
          })
      .def_property(
          "body_constraints",
          [](const MotionFile& f) -> py::object {
            if (!f.has_body_constraints) return py::none();
            return body_constraints_list(f.body_constraints);
          },
          [](MotionFile& f, py::handle constraints) {
            f.has_body_constraints = !constraints.is_none();
            f.body_constraints =
                constraints.is_none() ? BodyConstraints{} : read_body_constraints(constraints);
          })
      .def_readonly("path", &MotionFile::source)
      .def("__repr__", [](const MotionFile& f) {
        return "<motionopt.MotionFile '" + f.source +
               "': " + std::to_string(f.motion.num_frames()) + " frames" +
               (f.terrain ? ", terrain_data" : "") +
               (f.has_body_constraints ? ", body constraints" : "") + ">";
      });

  m.def(
      "read_motion",
      [](const std::string& path, const Model& character, const std::string& format) {
        require_file(path, "motion");
        const MotionFileFormat f = format_from_name(format);
        py::gil_scoped_release release;
        if (f == MotionFileFormat::kAuto) return load_motion(path, character);
        return read_motion_file(path, character, f);
      },
      py::arg("path"), py::arg("character"), py::arg("format") = "auto",
      "Reads a PARC ms .pkl, MimicKit .pkl or .json motion file, checked against the character.");

  m.def(
      "write_motion",
      [](const std::string& path, py::handle data, const Model& character,
         const std::string& format, bool force, py::handle terrain, py::handle body_constraints) {
        MotionFile file = motion_file_argument(data, character, "motion");
        if (!terrain.is_none()) {
          const TerrainHandle& t = terrain.cast<const TerrainHandle&>();
          if (!t.terrain->heightfield)
            throw std::invalid_argument(
                "terrain: only a heightfield terrain can go into a motion file");
          file.terrain = *t.terrain->heightfield;
        }
        if (!body_constraints.is_none()) {
          file.body_constraints = read_body_constraints(body_constraints);
          file.has_body_constraints = true;
        }
        WriteOptions options;
        options.force = force;
        if (!file.source.empty() && file.source != "motion") options.inputs = {file.source};
        const MotionFileFormat f = format_from_name(format);
        const std::string ext = std::filesystem::path(path).extension().string();
        if (f == MotionFileFormat::kAuto && ext != ".pkl" && ext != ".json")
          throw std::invalid_argument(path +
                                      ": unknown extension (expected .pkl or .json, or give "
                                      "format='ms', 'mimickit' or 'json')");
        py::gil_scoped_release release;
        write_motion_file(path, file, character, f, options);
      },
      py::arg("path"), py::arg("motion"), py::arg("character"), py::arg("format") = "auto",
      py::arg("force") = false, py::arg("terrain") = py::none(),
      py::arg("body_constraints") = py::none(),
      "Writes a Motion or MotionFile (atomically; overwriting the file it was read from needs "
      "force=True). The format follows the extension unless given.");

  m.def(
      "fk",
      [](const Model& character, py::handle motion) {
        BodyStates states;
        if (is_params_tuple(motion)) {
          const MotionParams p = params_argument(motion, character, "params");
          py::gil_scoped_release release;
          forward_kinematics(character, p, states);
        } else {
          const MotionFile file = motion_file_argument(motion, character, "motion");
          py::gil_scoped_release release;
          forward_kinematics(character, file.motion, states);
        }
        return states_tuple(states);
      },
      py::arg("character"), py::arg("motion"),
      "World body positions (T, B, 3) and rotations (T, B, 4) of a Motion, a MotionFile or "
      "(root_pos, root_exp_map, joint_dof) params.");

  m.def(
      "params",
      [](const Model& character, py::handle motion) {
        const MotionFile file = motion_file_argument(motion, character, "motion");
        const MotionParams p = params_from_motion(character, file.motion);
        return py::make_tuple(to_array(p.root_pos), to_array(p.root_exp_map),
                              to_array(p.joint_dof));
      },
      py::arg("character"), py::arg("motion"),
      "The optimized variables of a motion: (root_pos, root_exp_map, joint_dof).");

  m.def(
      "motion_from_params",
      [](const Model& character, py::handle params, py::handle like) {
        const MotionParams p = params_argument(params, character, "params");
        MotionFrames base;
        if (!like.is_none()) base = motion_file_argument(like, character, "like").motion;
        if (!base.contacts.empty() && base.num_frames() != p.num_frames())
          throw std::invalid_argument("like: " + std::to_string(base.num_frames()) +
                                      " frames, the params " + std::to_string(p.num_frames()));
        return motion_from_params(character, p, base);
      },
      py::arg("character"), py::arg("params"), py::arg("like") = py::none(),
      "A Motion from (root_pos, root_exp_map, joint_dof); fps, loop mode and contacts from "
      "`like` when given.");

  m.def(
      "body_points",
      [](const Model& character, const py::kwargs& config) {
        const Config c = config_from_kwargs(config);
        BodyPoints points;
        {
          py::gil_scoped_release release;
          points = character_body_points(character, c);
        }
        return points_list(points);
      },
      py::arg("character"),
      "Body-local sample points, one (N, 3) array per body; keyword arguments are config keys "
      "(char_point_samples={...}, body_points_file=...).");
}

}  // namespace motionopt::python
