#include "io/json_motion_file.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "io/numpy_array.h"
#include "io/parc_motion_file.h"
#include "io/pickle_reader.h"
#include "io/printable_text.h"

namespace motionopt {

namespace {

using Json = nlohmann::ordered_json;
constexpr int kMaxJsonDepth = 100;

Json parse_json(const std::string& text, const std::string& what) {
  try {
    return Json::parse(text);
  } catch (const Json::exception& e) {
    throw std::invalid_argument(what + ": invalid JSON: " + e.what());
  }
}

PickleValue value_from_json(const Json& j, const std::string& what, int depth) {
  if (depth > kMaxJsonDepth) {
    throw std::invalid_argument(what + ": JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
  }
  switch (j.type()) {
    case Json::value_t::null: return PickleValue();
    case Json::value_t::boolean: return PickleValue::boolean(j.get<bool>());
    case Json::value_t::number_integer: return PickleValue::integer(j.get<int64_t>());
    case Json::value_t::number_unsigned: {
      const uint64_t u = j.get<uint64_t>();
      if (u > static_cast<uint64_t>(INT64_MAX)) return PickleValue::floating(static_cast<double>(u));
      return PickleValue::integer(static_cast<int64_t>(u));
    }
    case Json::value_t::number_float: return PickleValue::floating(j.get<double>());
    case Json::value_t::string: return PickleValue::string(j.get<std::string>());
    case Json::value_t::array: {
      std::vector<PickleValue> items;
      items.reserve(j.size());
      for (const Json& item : j) items.push_back(value_from_json(item, what, depth + 1));
      return PickleValue::list(std::move(items));
    }
    case Json::value_t::object: {
      PickleValue d = PickleValue::dict();
      for (auto it = j.begin(); it != j.end(); ++it) {
        d.push_entry(PickleValue::string(it.key()), value_from_json(it.value(), what, depth + 1));
      }
      return d;
    }
    default: throw std::invalid_argument(what + ": unsupported JSON value (binary)");
  }
}

Json json_from_value(const PickleValue& v, const std::string& where, int depth) {
  if (depth > kMaxJsonDepth) throw std::invalid_argument(where + ": nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
  switch (v.kind()) {
    case PickleKind::kNone: return nullptr;
    case PickleKind::kBool: return v.as_bool();
    case PickleKind::kInt: return v.as_int();
    case PickleKind::kFloat: {
      const double d = v.as_number();
      if (!std::isfinite(d)) throw std::invalid_argument(where + ": non-finite number cannot be written to JSON");
      return d;
    }
    case PickleKind::kString: return v.as_string();
    case PickleKind::kBytes: throw std::invalid_argument(where + ": bytes cannot be written to JSON");
    case PickleKind::kList:
    case PickleKind::kTuple: {
      Json a = Json::array();
      for (const PickleValue& item : v.items()) a.push_back(json_from_value(item, where, depth + 1));
      return a;
    }
    case PickleKind::kDict: {
      Json o = Json::object();
      for (size_t i = 0; i < v.dict_size(); ++i) {
        const PickleValue& key = v.dict_key(i);
        std::string name;
        if (key.is(PickleKind::kString)) {
          name = key.as_string();
        } else if (key.is(PickleKind::kInt)) {
          name = std::to_string(key.as_int());
        } else {
          throw std::invalid_argument(where + ": dict key of type " + std::string(pickle_kind_name(key.kind())) +
                                      " cannot be written to JSON");
        }
        o[name] = json_from_value(v.dict_value(i), where + "." + printable_text(name), depth + 1);
      }
      return o;
    }
    case PickleKind::kArray: return json_from_value(nested_list_from_ndarray(v.as_array()), where, depth);
    case PickleKind::kObject: return json_from_value(v.object_state(), where, depth);
  }
  return nullptr;
}

std::string dump(const Json& j, int indent) {
  try {
    return j.dump(indent) + "\n";
  } catch (const Json::exception& e) {
    throw std::invalid_argument(std::string("cannot be written to JSON: ") + e.what());
  }
}

const Json& require_list(const Json& j, const std::string& what, const char* expected) {
  if (!j.is_array()) throw std::invalid_argument(what + ": expected " + expected);
  return j;
}

Vec3 vec3_from_json(const Json& j, const std::string& what) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number()) {
    throw std::invalid_argument(what + ": expected [x, y, z]");
  }
  Vec3 v(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
  if (!v.allFinite()) throw std::invalid_argument(what + ": non-finite coordinate");
  return v;
}

Json json_from_vec3(const Vec3& v) { return Json::array({v.x(), v.y(), v.z()}); }

}  // namespace

std::string json_from_motion_file(const MotionFile& file, const Model& model, int indent) {
  const PickleValue sections = parc_sections_from_motion_file(file, model);
  // The layout of PARC's own JSON dumps: misc_data, motion_data, terrain_data.
  Json root = Json::object();
  for (const char* key : {"misc_data", "motion_data", "terrain_data"}) {
    root[key] = json_from_value(*sections.find(key), key, 0);
  }
  return dump(root, indent);
}

MotionFile motion_file_from_json(const std::string& text, const Model& model, const std::string& what) {
  const Json j = parse_json(text, what);
  if (!j.is_object() || !j.contains("motion_data")) {
    throw std::invalid_argument(what + ": motion_data: missing (expected a JSON object with motion_data, "
                                "terrain_data, misc_data)");
  }
  return motion_file_from_parc_sections(value_from_json(j, what, 0), model, what);
}

std::optional<Heightfield> terrain_data_from_json(const std::string& text, const std::string& what) {
  const Json j = parse_json(text, what);
  if (!j.is_object()) throw std::invalid_argument(what + ": terrain_data: expected a JSON object holding it");
  const auto t = j.find("terrain_data");
  if (t == j.end()) return std::nullopt;
  return heightfield_from_terrain_data(value_from_json(*t, what, 1), what);
}

MotionFile read_json_motion_file(const std::string& path, const Model& model) {
  MotionFile f = motion_file_from_json(read_file_bytes(path), model, path);
  f.source = path;
  return f;
}

void write_json_motion_file(const std::string& path, const MotionFile& file, const Model& model,
                            const WriteOptions& options) {
  refuse_overwriting_input(path, options.inputs, options.force);
  write_file_atomically(path, json_from_motion_file(file, model, options.json_indent));
}

BodyPoints read_body_points_json(const std::string& path, const Model* model) {
  const Json j = parse_json(read_file_bytes(path), path);
  require_list(j, path, "a list per body of [x, y, z] points");
  if (model && static_cast<int>(j.size()) != model->num_bodies()) {
    throw std::invalid_argument(path + ": expected one point list per body (" + std::to_string(model->num_bodies()) +
                                "), got " + std::to_string(j.size()));
  }
  BodyPoints points(j.size());
  for (size_t b = 0; b < j.size(); ++b) {
    const std::string where = path + ": body " + std::to_string(b);
    require_list(j[b], where, "a list of [x, y, z] points");
    for (size_t k = 0; k < j[b].size(); ++k) {
      points[b].push_back(vec3_from_json(j[b][k], where + " point " + std::to_string(k)));
    }
  }
  return points;
}

void write_body_points_json(const std::string& path, const BodyPoints& points, const WriteOptions& options) {
  refuse_overwriting_input(path, options.inputs, options.force);
  Json j = Json::array();
  for (const auto& body : points) {
    Json list = Json::array();
    for (const Vec3& p : body) list.push_back(json_from_vec3(p));
    j.push_back(std::move(list));
  }
  write_file_atomically(path, dump(j, options.json_indent));
}

namespace {

// Ours, optional: a sole (kinematics/body_constraint.h) as "sole_points" (indices into the
// body's sample points), "sole_targets" (one [x, y, z] each) and "sole_radius" (metres).
void read_sole(const Json& e, const std::string& entry, BodyConstraint& c) {
  const bool any = e.contains("sole_points") || e.contains("sole_targets") || e.contains("sole_radius");
  if (!any) return;
  for (const char* key : {"sole_points", "sole_targets", "sole_radius"})
    if (!e.contains(key))
      throw std::invalid_argument(entry + ": " + key +
                                  ": missing (a sole needs sole_points, sole_targets and sole_radius)");
  const Json& points = require_list(e.at("sole_points"), entry + ": sole_points",
                                    "a list of sample point indices");
  const Json& targets = require_list(e.at("sole_targets"), entry + ": sole_targets",
                                     "a list of [x, y, z] targets");
  if (points.size() != targets.size() || points.empty())
    throw std::invalid_argument(entry + ": expected as many sole_targets as sole_points (at least "
                                "one), got " + std::to_string(targets.size()) + " and " +
                                std::to_string(points.size()));
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].is_number_integer() || points[i].get<int64_t>() < 0 ||
        points[i].get<int64_t>() > std::numeric_limits<int>::max())
      throw std::invalid_argument(entry + ": sole_points[" + std::to_string(i) +
                                  "]: expected a point index >= 0, got " + points[i].dump());
    c.sole_points.push_back(static_cast<int>(points[i].get<int64_t>()));
    c.sole_targets.push_back(
        vec3_from_json(targets[i], entry + ": sole_targets[" + std::to_string(i) + "]"));
  }
  const Json& radius = e.at("sole_radius");
  if (!radius.is_number() || !std::isfinite(radius.get<double>()) || radius.get<double>() < 0.0)
    throw std::invalid_argument(entry + ": sole_radius: expected a finite radius >= 0, got " +
                                radius.dump());
  c.sole_radius = radius.get<double>();
}

}  // namespace

BodyConstraints read_body_constraints_json(const std::string& path, const Model& model, int num_frames) {
  const Json j = parse_json(read_file_bytes(path), path);
  require_list(j, path, "a list per body of {start_frame, end_frame, point}");
  if (static_cast<int>(j.size()) != model.num_bodies()) {
    throw std::invalid_argument(path + ": expected one constraint list per body (" +
                                std::to_string(model.num_bodies()) + "), got " + std::to_string(j.size()));
  }
  BodyConstraints out(j.size());
  for (size_t b = 0; b < j.size(); ++b) {
    const std::string where = path + ": body " + model.body(static_cast<int>(b)).name;
    require_list(j[b], where, "a list of {start_frame, end_frame, point}");
    for (size_t k = 0; k < j[b].size(); ++k) {
      const Json& e = j[b][k];
      const std::string entry = where + " entry " + std::to_string(k);
      auto get = [&](const char* a, const char* alt) -> const Json& {
        if (e.is_object() && e.contains(a)) return e.at(a);
        if (e.is_object() && e.contains(alt)) return e.at(alt);
        throw std::invalid_argument(entry + ": " + a + ": missing");
      };
      const Json& start = get("start_frame", "start_frame_idx");
      const Json& end = get("end_frame", "end_frame_idx");
      if (!start.is_number_integer() || !end.is_number_integer()) {
        throw std::invalid_argument(entry + ": start_frame and end_frame must be integers");
      }
      // get<int> would wrap a wider number into some other frame.
      auto frame = [&](const Json& v, const char* field) {
        const int64_t value = v.get<int64_t>();
        if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max())
          throw std::invalid_argument(entry + ": " + field + ": expected a frame index, got " +
                                      v.dump());
        return static_cast<int>(value);
      };
      BodyConstraint c;
      c.start_frame = frame(start, "start_frame");
      c.end_frame = frame(end, "end_frame");
      c.point = vec3_from_json(get("point", "constraint_point"), entry + ": point");
      read_sole(e, entry, c);
      out[b].push_back(c);
    }
  }
  validate_body_constraints(model, out, num_frames, path);
  return out;
}

void write_body_constraints_json(const std::string& path, const BodyConstraints& constraints,
                                 const WriteOptions& options) {
  refuse_overwriting_input(path, options.inputs, options.force);
  Json j = Json::array();
  for (const auto& body : constraints) {
    Json list = Json::array();
    for (const BodyConstraint& c : body) {
      Json e = Json::object();
      e["start_frame"] = c.start_frame;
      e["end_frame"] = c.end_frame;
      e["point"] = json_from_vec3(c.point);
      if (!c.sole_points.empty()) {
        e["sole_points"] = c.sole_points;
        Json targets = Json::array();
        for (const Vec3& t : c.sole_targets) targets.push_back(json_from_vec3(t));
        e["sole_targets"] = std::move(targets);
        e["sole_radius"] = c.sole_radius;
      }
      list.push_back(std::move(e));
    }
    j.push_back(std::move(list));
  }
  write_file_atomically(path, dump(j, options.json_indent));
}

}  // namespace motionopt
