#include "io/parc_motion_file.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "io/atomic_file.h"
#include "io/numpy_array.h"
#include "io/pickle_reader.h"
#include "io/pickle_writer.h"

namespace motionopt {

namespace {

const char* const kSections[] = {"motion_data", "terrain_data", "misc_data"};
const char* const kConstraintsKey = "opt:body_constraints";

[[noreturn]] void fail(const std::string& what, const std::string& field, const std::string& problem) {
  throw std::invalid_argument(what + ": " + field + ": " + problem);
}

const PickleValue& require_key(const PickleValue& dict, const char* key, const std::string& what,
                               const std::string& section) {
  const PickleValue* v = dict.find(key);
  if (!v) fail(what, section + "." + key, "missing");
  return *v;
}

double number(const PickleValue& v, const std::string& what, const std::string& field) {
  if (v.is(PickleKind::kArray) && v.as_array().num_elements() == 1) return v.as_array().to_doubles()[0];
  if (!(v.is(PickleKind::kFloat) || v.is(PickleKind::kInt))) {
    fail(what, field, std::string("expected a number, got a ") + pickle_kind_name(v.kind()));
  }
  return v.as_number();
}

int64_t integer(const PickleValue& v, const std::string& what, const std::string& field) {
  if (v.is(PickleKind::kArray) && v.as_array().num_elements() == 1 &&
      v.as_array().dtype != DType::kFloat32 && v.as_array().dtype != DType::kFloat64) {
    return v.as_array().to_int64()[0];
  }
  if (!v.is(PickleKind::kInt)) fail(what, field, std::string("expected an int, got a ") + pickle_kind_name(v.kind()));
  return v.as_int();
}

// A frame index: an int that fits in int (a wider one would wrap into some other frame).
int frame_index(const PickleValue& v, const std::string& what, const std::string& field) {
  const int64_t value = integer(v, what, field);
  if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max()) {
    fail(what, field, "expected a frame index, got " + std::to_string(value));
  }
  return static_cast<int>(value);
}

std::vector<Vec3> vec3_rows(const NdArray& a) {
  std::vector<double> d = a.to_doubles();
  std::vector<Vec3> out(d.size() / 3);
  for (size_t i = 0; i < out.size(); ++i) out[i] = Vec3(d[3 * i], d[3 * i + 1], d[3 * i + 2]);
  return out;
}

// Quaternion from x, y, z, w (PARC order) without any normalisation.
Quat quat_xyzw(const double* p) { return Quat(p[3], p[0], p[1], p[2]); }

void parse_motion(const PickleValue& m, const Model& model, const std::string& what, MotionFile& out) {
  if (!m.is(PickleKind::kDict)) fail(what, "motion_data", std::string("expected a dict, got a ") + pickle_kind_name(m.kind()));
  const int bodies = model.num_bodies();
  NdArray root_pos = ndarray_from_value(require_key(m, "root_pos", what, "motion_data"), DType::kFloat32, what + ": motion_data.root_pos");
  require_shape(root_pos, {-1, 3}, what + ": motion_data.root_pos", "frames, xyz");
  const int64_t frames = root_pos.shape[0];
  if (frames == 0) fail(what, "motion_data.root_pos", "zero-length motion (no frames)");
  NdArray root_rot = ndarray_from_value(require_key(m, "root_rot", what, "motion_data"), DType::kFloat32, what + ": motion_data.root_rot");
  require_shape(root_rot, {frames, 4}, what + ": motion_data.root_rot", "frames, xyzw");
  NdArray joint_rot = ndarray_from_value(require_key(m, "joint_rot", what, "motion_data"), DType::kFloat32, what + ": motion_data.joint_rot");
  require_shape(joint_rot, {frames, bodies - 1, 4}, what + ": motion_data.joint_rot",
                "frames, one quaternion per non-root body of " + std::to_string(bodies) + "-body model " + model.name());
  out.array_dtype = root_pos.dtype;

  MotionFrames& motion = out.motion;
  motion.root_pos = vec3_rows(root_pos);
  const std::vector<double> rr = root_rot.to_doubles();
  const std::vector<double> jr = joint_rot.to_doubles();
  motion.root_rot.resize(frames);
  motion.joint_rot.assign(frames, std::vector<Quat>(bodies - 1));
  for (int64_t t = 0; t < frames; ++t) {
    motion.root_rot[t] = quat_xyzw(&rr[4 * t]);
    for (int j = 0; j < bodies - 1; ++j) motion.joint_rot[t][j] = quat_xyzw(&jr[(t * (bodies - 1) + j) * 4]);
  }
  motion.contacts.clear();
  const PickleValue* contacts = m.find("body_contacts");
  if (contacts && !contacts->is_none()) {
    NdArray c = ndarray_from_value(*contacts, DType::kFloat32, what + ": motion_data.body_contacts");
    require_shape(c, {frames, -1}, what + ": motion_data.body_contacts", "frames, bodies");
    const std::vector<double> cv = c.to_doubles();
    const int64_t width = c.shape[1];
    motion.contacts.resize(frames);
    for (int64_t t = 0; t < frames; ++t) {
      motion.contacts[t].assign(cv.begin() + t * width, cv.begin() + (t + 1) * width);
    }
  }
  motion.fps = number(require_key(m, "fps", what, "motion_data"), what, "motion_data.fps");
  const PickleValue* loop = m.find("loop_mode");
  motion.loop_mode = LoopMode::kClamp;
  if (loop && loop->is(PickleKind::kString)) {
    motion.loop_mode = loop_mode_from_string(loop->as_string(), what + ": motion_data.loop_mode");
  } else if (loop && !loop->is_none()) {
    motion.loop_mode = loop_mode_from_int(integer(*loop, what, "motion_data.loop_mode"), what + ": motion_data.loop_mode");
  }
}

}  // namespace

std::optional<Heightfield> heightfield_from_terrain_data(const PickleValue& t, const std::string& what) {
  if (t.is_none()) return std::nullopt;
  if (!t.is(PickleKind::kDict)) fail(what, "terrain_data", std::string("expected a dict, got a ") + pickle_kind_name(t.kind()));
  Heightfield hf;
  NdArray h = ndarray_from_value(require_key(t, "hf", what, "terrain_data"), DType::kFloat32, what + ": terrain_data.hf");
  require_shape(h, {-1, -1}, what + ": terrain_data.hf", "nx, ny");
  if (h.shape[0] == 0 || h.shape[1] == 0) fail(what, "terrain_data.hf", "empty heightfield " + shape_string(h.shape));
  hf.nx = static_cast<int>(h.shape[0]);
  hf.ny = static_cast<int>(h.shape[1]);
  hf.heights = h.to_doubles();
  if (const PickleValue* mm = t.find("hf_maxmin"); mm && !mm->is_none()) {
    NdArray a = ndarray_from_value(*mm, DType::kFloat32, what + ": terrain_data.hf_maxmin");
    require_shape(a, {hf.nx, hf.ny, 2}, what + ": terrain_data.hf_maxmin", "nx, ny, max/min as hf");
    hf.maxmin = a.to_doubles();
  }
  NdArray mp = ndarray_from_value(require_key(t, "min_point", what, "terrain_data"), DType::kFloat32, what + ": terrain_data.min_point");
  require_shape(mp, {2}, what + ": terrain_data.min_point", "x, y");
  const std::vector<double> mpv = mp.to_doubles();
  hf.min_point = Eigen::Vector2d(mpv[0], mpv[1]);
  hf.dx = number(require_key(t, "dx", what, "terrain_data"), what, "terrain_data.dx");
  hf.validate((what + ": terrain_data").c_str());
  return hf;
}

namespace {

const PickleValue* find_either(const PickleValue& d, const char* a, const char* b) {
  const PickleValue* v = d.find(a);
  return v ? v : d.find(b);
}

void parse_constraints(const PickleValue& v, const Model& model, const std::string& what, MotionFile& out) {
  const std::string field = std::string("misc_data.") + kConstraintsKey;
  if (!v.is(PickleKind::kList)) fail(what, field, std::string("expected a list per body, got a ") + pickle_kind_name(v.kind()));
  if (static_cast<int>(v.items().size()) != model.num_bodies()) {
    fail(what, field, "expected one list per body (" + std::to_string(model.num_bodies()) +
                          "), got " + std::to_string(v.items().size()));
  }
  out.body_constraints.assign(model.num_bodies(), {});
  for (int b = 0; b < model.num_bodies(); ++b) {
    const PickleValue& list = v.items()[b];
    const std::string body_field = field + "[" + std::to_string(b) + "] (" + model.body(b).name + ")";
    if (!list.is(PickleKind::kList)) fail(what, body_field, std::string("expected a list, got a ") + pickle_kind_name(list.kind()));
    for (size_t k = 0; k < list.items().size(); ++k) {
      const PickleValue* entry = &list.items()[k];
      if (entry->is(PickleKind::kObject)) entry = &entry->object_state();
      const std::string entry_field = body_field + "[" + std::to_string(k) + "]";
      if (!entry->is(PickleKind::kDict)) fail(what, entry_field, std::string("expected a dict, got a ") + pickle_kind_name(entry->kind()));
      // PARC's writer turns its dataclass into an empty dict: nothing to read there.
      if (entry->dict_size() == 0) continue;
      const PickleValue* start = find_either(*entry, "start_frame_idx", "start_frame");
      const PickleValue* end = find_either(*entry, "end_frame_idx", "end_frame");
      const PickleValue* point = find_either(*entry, "constraint_point", "point");
      if (!start || !end || !point) fail(what, entry_field, "expected start_frame_idx, end_frame_idx and constraint_point");
      BodyConstraint c;
      c.start_frame = frame_index(*start, what, entry_field + ".start_frame_idx");
      c.end_frame = frame_index(*end, what, entry_field + ".end_frame_idx");
      NdArray p = ndarray_from_value(*point, DType::kFloat32, what + ": " + entry_field + ".constraint_point");
      require_shape(p, {3}, what + ": " + entry_field + ".constraint_point", "x, y, z");
      const std::vector<double> pv = p.to_doubles();
      c.point = Vec3(pv[0], pv[1], pv[2]);
      out.body_constraints[b].push_back(c);
    }
  }
  out.has_body_constraints = true;
}

void parse_misc(const PickleValue& m, const Model& model, const std::string& what, MotionFile& out) {
  out.misc_extra = PickleValue::dict();
  out.misc_is_none = m.is_none();
  if (m.is_none()) return;
  if (!m.is(PickleKind::kDict)) fail(what, "misc_data", std::string("expected a dict, got a ") + pickle_kind_name(m.kind()));
  for (size_t i = 0; i < m.dict_size(); ++i) {
    const PickleValue& key = m.dict_key(i);
    const PickleValue& value = m.dict_value(i);
    const std::string name = key.is(PickleKind::kString) ? key.as_string() : "";
    if (name == kConstraintsKey) {
      parse_constraints(value, model, what, out);
    } else if (name == "path_nodes") {
      NdArray a = ndarray_from_value(value, DType::kFloat32, what + ": misc_data.path_nodes");
      require_shape(a, {-1, 3}, what + ": misc_data.path_nodes", "nodes, xyz");
      out.path_nodes = vec3_rows(a);
      out.has_path_nodes = true;
    } else if (name == kExactFramesKey) {
      NdArray a = ndarray_from_value(value, DType::kFloat64, what + ": misc_data." + kExactFramesKey);
      require_shape(a, {out.motion.num_frames(), 6 + model.num_dofs()}, what + ": misc_data." + kExactFramesKey,
                    "frames, 6 + dofs");
      const std::vector<double> d = a.to_doubles();
      const int w = 6 + model.num_dofs();
      MotionParams p = MotionParams::zeros(out.motion.num_frames(), model.num_dofs());
      for (int t = 0; t < out.motion.num_frames(); ++t) {
        for (int k = 0; k < 3; ++k) p.root_pos(t, k) = d[t * w + k];
        for (int k = 0; k < 3; ++k) p.root_exp_map(t, k) = d[t * w + 3 + k];
        for (int k = 0; k < model.num_dofs(); ++k) p.joint_dof(t, k) = d[t * w + 6 + k];
      }
      out.exact_frames = std::move(p);
    } else {
      out.misc_extra.push_entry(key, value);
    }
  }
}

// A value beyond float32's range would silently become inf in a float32 file.
NdArray checked_array(DType dtype, std::vector<int64_t> shape, const std::vector<double>& values,
                      const char* field) {
  if (dtype == DType::kFloat32) {
    for (size_t i = 0; i < values.size(); ++i) {
      if (std::isfinite(values[i]) && std::fabs(values[i]) > std::numeric_limits<float>::max()) {
        throw std::invalid_argument(std::string("write_parc_motion_file: ") + field + ": value " +
                                    std::to_string(values[i]) + " at index " + std::to_string(i) +
                                    " does not fit in float32");
      }
    }
  }
  return NdArray::from_doubles(dtype, std::move(shape), values);
}

NdArray rows_array(DType dtype, const std::vector<Vec3>& rows, const char* field) {
  std::vector<double> flat;
  flat.reserve(rows.size() * 3);
  for (const Vec3& r : rows) flat.insert(flat.end(), {r.x(), r.y(), r.z()});
  return checked_array(dtype, {static_cast<int64_t>(rows.size()), 3}, flat, field);
}

PickleValue number_value(double v) {
  if (std::floor(v) == v && std::fabs(v) < 1e15) return PickleValue::integer(static_cast<int64_t>(v));
  return PickleValue::floating(v);
}

}  // namespace

bool is_parc_ms_root(const PickleValue& root) {
  return root.is(PickleKind::kDict) && root.find("motion_data") != nullptr;
}

PickleValue parc_sections_from_ms_bytes(const std::string& data, const std::string& what) {
  return parc_sections_from_ms_root(read_pickle(data, what), what);
}

PickleValue parc_sections_from_ms_root(const PickleValue& root, const std::string& what) {
  if (!is_parc_ms_root(root)) fail(what, "motion_data", "missing: not a PARC ms file (expected keys motion_data, terrain_data, misc_data)");
  PickleValue sections = PickleValue::dict();
  for (const char* key : kSections) {
    const PickleValue* v = root.find(key);
    if (!v || v->is_none()) {
      sections.set(key, PickleValue());
      continue;
    }
    // Each section is itself a pickle; bytes as PARC writes them (a dict is accepted too).
    if (v->is(PickleKind::kBytes)) {
      sections.set(key, read_pickle(v->as_bytes(), what + ": " + key));
    } else if (v->is(PickleKind::kDict)) {
      sections.set(key, *v);
    } else {
      fail(what, key, std::string("expected the bytes of a pickle, got a ") + pickle_kind_name(v->kind()));
    }
  }
  return sections;
}

std::string parc_ms_bytes_from_sections(const PickleValue& sections) {
  PickleValue root = PickleValue::dict();
  for (const char* key : kSections) {
    const PickleValue* v = sections.find(key);
    root.set(key, (!v || v->is_none()) ? PickleValue() : PickleValue::bytes(write_pickle(*v)));
  }
  return write_pickle(root);
}

MotionFile motion_file_from_parc_sections(const PickleValue& sections, const Model& model,
                                          const std::string& what) {
  MotionFile out;
  out.source = what;
  const PickleValue* motion = sections.find("motion_data");
  if (!motion || motion->is_none()) fail(what, "motion_data", "missing");
  parse_motion(*motion, model, what, out);
  const PickleValue* terrain = sections.find("terrain_data");
  out.terrain = heightfield_from_terrain_data(terrain ? *terrain : PickleValue(), what);
  const PickleValue* misc = sections.find("misc_data");
  parse_misc(misc ? *misc : PickleValue(), model, what, out);
  validate_loaded_motion(model, out.motion, what);
  if (out.has_body_constraints) validate_body_constraints(model, out.body_constraints, out.motion.num_frames(), what);
  return out;
}

PickleValue parc_sections_from_motion_file(const MotionFile& file, const Model& model) {
  const MotionFrames& m = file.motion;
  validate_motion(model, m, file.source.empty() ? "motion" : file.source);
  const DType dtype = file.array_dtype;
  const int64_t frames = m.num_frames();
  const int bodies = model.num_bodies();
  PickleValue motion = PickleValue::dict();
  motion.set("root_pos", PickleValue::array(rows_array(dtype, m.root_pos, "motion_data.root_pos")));
  std::vector<double> rr, jr;
  for (int64_t t = 0; t < frames; ++t) {
    const Quat& q = m.root_rot[t];
    rr.insert(rr.end(), {q.x(), q.y(), q.z(), q.w()});
    for (const Quat& j : m.joint_rot[t]) jr.insert(jr.end(), {j.x(), j.y(), j.z(), j.w()});
  }
  motion.set("root_rot", PickleValue::array(checked_array(dtype, {frames, 4}, rr, "motion_data.root_rot")));
  motion.set("joint_rot", PickleValue::array(checked_array(dtype, {frames, bodies - 1, 4}, jr, "motion_data.joint_rot")));
  if (m.contacts.empty()) {
    motion.set("body_contacts", PickleValue());
  } else {
    std::vector<double> c;
    for (const auto& row : m.contacts) c.insert(c.end(), row.begin(), row.end());
    motion.set("body_contacts", PickleValue::array(checked_array(dtype, {frames, bodies}, c, "motion_data.body_contacts")));
  }
  motion.set("fps", number_value(m.fps));
  motion.set("loop_mode", PickleValue::string(loop_mode_string(m.loop_mode)));

  PickleValue terrain;
  if (file.terrain) {
    const Heightfield& hf = *file.terrain;
    hf.validate("write_parc_motion_file: terrain");
    terrain = PickleValue::dict();
    terrain.set("hf", PickleValue::array(checked_array(dtype, {hf.nx, hf.ny}, hf.heights, "terrain_data.hf")));
    if (!hf.maxmin.empty()) {
      terrain.set("hf_maxmin", PickleValue::array(checked_array(dtype, {hf.nx, hf.ny, 2}, hf.maxmin, "terrain_data.hf_maxmin")));
    }
    terrain.set("min_point", PickleValue::array(checked_array(dtype, {2}, {hf.min_point.x(), hf.min_point.y()}, "terrain_data.min_point")));
    terrain.set("dx", PickleValue::floating(hf.dx));
  }

  PickleValue misc;
  const bool exact = file.exact_frames && exact_frames_match(model, file);
  if (!file.misc_is_none || file.has_path_nodes || file.has_body_constraints || exact ||
      file.misc_extra.dict_size() > 0) {
    misc = PickleValue::dict();
    if (file.has_path_nodes) misc.set("path_nodes", PickleValue::array(rows_array(dtype, file.path_nodes, "misc_data.path_nodes")));
    if (file.has_body_constraints) {
      if (static_cast<int>(file.body_constraints.size()) != bodies) {
        throw std::invalid_argument("write_parc_motion_file: body constraints hold " +
                                    std::to_string(file.body_constraints.size()) + " lists, expected one per body (" +
                                    std::to_string(bodies) + ")");
      }
      PickleValue per_body = PickleValue::list();
      for (const auto& list : file.body_constraints) {
        PickleValue entries = PickleValue::list();
        for (const BodyConstraint& c : list) {
          PickleValue e = PickleValue::dict();
          e.set("start_frame_idx", PickleValue::integer(c.start_frame));
          e.set("end_frame_idx", PickleValue::integer(c.end_frame));
          e.set("constraint_point", PickleValue::array(checked_array(dtype, {3}, {c.point.x(), c.point.y(), c.point.z()}, "misc_data.opt:body_constraints")));
          entries.append(std::move(e));
        }
        per_body.append(std::move(entries));
      }
      misc.set(kConstraintsKey, std::move(per_body));
    }
    if (exact) {
      const MotionParams& p = *file.exact_frames;
      const int w = 6 + model.num_dofs();
      std::vector<double> d(static_cast<size_t>(frames) * w);
      for (int64_t t = 0; t < frames; ++t) {
        for (int k = 0; k < 3; ++k) d[t * w + k] = p.root_pos(t, k);
        for (int k = 0; k < 3; ++k) d[t * w + 3 + k] = p.root_exp_map(t, k);
        for (int k = 0; k < model.num_dofs(); ++k) d[t * w + 6 + k] = p.joint_dof(t, k);
      }
      misc.set(kExactFramesKey, PickleValue::array(NdArray::from_doubles(DType::kFloat64, {frames, w}, d)));
    }
    for (size_t i = 0; i < file.misc_extra.dict_size(); ++i) {
      misc.set(file.misc_extra.dict_key(i), file.misc_extra.dict_value(i));
    }
  }
  PickleValue sections = PickleValue::dict();
  sections.set("motion_data", std::move(motion));
  sections.set("terrain_data", std::move(terrain));
  sections.set("misc_data", std::move(misc));
  return sections;
}

MotionFile read_parc_motion_file(const std::string& path, const Model& model) {
  return motion_file_from_parc_sections(parc_sections_from_ms_bytes(read_file_bytes(path), path), model, path);
}

void write_parc_motion_file(const std::string& path, const MotionFile& file, const Model& model,
                            const WriteOptions& options) {
  refuse_overwriting_input(path, options.inputs, options.force);
  write_file_atomically(path, parc_ms_bytes_from_sections(parc_sections_from_motion_file(file, model)));
}

}  // namespace motionopt
