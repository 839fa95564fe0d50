#include "experiments/app/config.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <functional>
#include <sstream>

#include "experiments/app/nearest_key.h"
#include "experiments/app/text_file.h"
#include "experiments/app/usage_error.h"

namespace motionopt {
namespace {

// Where a value came from, for messages: "cfg.yaml:12: num_iters".
struct Location {
  std::string source;
  std::string key;
  int line = -1;  // 1-based; -1 when unknown (--set)
  std::string str() const {
    std::ostringstream out;
    out << source;
    if (line > 0) out << ":" << line;
    out << ": " << key;
    return out.str();
  }
};

[[noreturn]] void fail_type(const Location& where, const YAML::Node& node, const char* expected) {
  std::string got = node.IsScalar() ? "'" + node.Scalar() + "'"
                    : node.IsSequence() ? std::string("a list")
                    : node.IsMap()      ? std::string("a mapping")
                                        : std::string("nothing");
  throw UsageError(where.str() + ": expected " + expected + ", got " + got);
}

template <class T>
T read_scalar(const YAML::Node& node, const Location& where, const char* expected) {
  if (!node.IsScalar()) fail_type(where, node, expected);
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    fail_type(where, node, expected);
  }
}

void read_into(const YAML::Node& node, const Location& where, int& out) {
  out = read_scalar<int>(node, where, "an integer");
}
void read_into(const YAML::Node& node, const Location& where, std::uint64_t& out) {
  out = read_scalar<std::uint64_t>(node, where, "a non-negative integer");
}
void read_into(const YAML::Node& node, const Location& where, double& out) {
  out = read_scalar<double>(node, where, "a number");
}
void read_into(const YAML::Node& node, const Location& where, bool& out) {
  out = read_scalar<bool>(node, where, "true or false");
}
void read_into(const YAML::Node& node, const Location& where, std::vector<int>& out) {
  if (!node.IsSequence()) fail_type(where, node, "a list of integers");
  out.clear();
  for (const YAML::Node& item : node) out.push_back(read_scalar<int>(item, where, "a list of integers"));
}
void read_into(const YAML::Node& node, const Location& where,
               std::map<std::string, std::string>& out) {
  if (!node.IsMap()) fail_type(where, node, "a mapping of names to names");
  out.clear();
  for (const auto& entry : node)
    out[entry.first.as<std::string>()] =
        read_scalar<std::string>(entry.second, where, "a mapping of names to names");
}
void read_into(const YAML::Node& node, const Location& where, std::string& out) {
  if (node.IsNull()) {
    out.clear();
    return;
  }
  out = read_scalar<std::string>(node, where, "a string");
}

struct Field {
  std::string key;
  std::function<void(Config&, const YAML::Node&, const Location&)> read;
  // Checked after every key is read, so an override can fix what the file got wrong.
  std::function<std::string(const Config&)> check;  // "" when fine
};

template <class T>
Field field(std::string key, std::function<T&(Config&)> access,
            std::function<std::string(const Config&)> check = nullptr) {
  return Field{std::move(key),
               [access](Config& c, const YAML::Node& node, const Location& where) {
                 read_into(node, where, access(c));
               },
               std::move(check)};
}

std::function<std::string(const Config&)> at_least(std::function<double(const Config&)> get,
                                                   double lower, const char* key) {
  return [get, lower, key](const Config& c) -> std::string {
    if (get(c) >= lower) return "";
    std::ostringstream out;
    out << key << ": expected a value >= " << lower << ", got " << get(c);
    return out.str();
  };
}

// A string key whose value must be one of `names` ("what": the word for it in the message).
std::function<std::string(const Config&)> one_of(std::function<std::string(const Config&)> get,
                                                 std::vector<std::string> names, const char* key,
                                                 const char* what) {
  return [get, names, key, what](const Config& c) -> std::string {
    const std::string value = get(c);
    for (const auto& n : names)
      if (value == n) return "";
    std::string expected;
    for (size_t i = 0; i < names.size(); ++i)
      expected += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
    const std::string hint = nearest_key(value, names);
    return std::string(key) + ": unknown " + what + " '" + value + "' (expected " + expected +
           (hint.empty() ? "" : "; did you mean '" + hint + "'?") + ")";
  };
}

#define MOTIONOPT_FIELD_ONE_OF(key, member, what, ...)                                    \
  field<std::string>(key, [](Config& c) -> std::string& { return c.member; },               \
                     one_of([](const Config& c) { return c.member; }, {__VA_ARGS__}, key, what))

#define MOTIONOPT_FIELD(T, key, member) \
  field<T>(key, [](Config& c) -> T& { return c.member; })
#define MOTIONOPT_FIELD_MIN(T, key, member, lower)                              \
  field<T>(key, [](Config& c) -> T& { return c.member; },                      \
           at_least([](const Config& c) { return static_cast<double>(c.member); }, \
                    lower, key))

const std::vector<Field>& fields() {
  static const std::vector<Field> table = {
      MOTIONOPT_FIELD(std::string, "motions_yaml_path", motions_yaml_path),
      MOTIONOPT_FIELD(std::string, "char_model", char_model),
      MOTIONOPT_FIELD(std::string, "output_folder_path", output_folder_path),
      MOTIONOPT_FIELD_MIN(int, "num_iters", num_iters, 0),
      MOTIONOPT_FIELD_MIN(double, "step_size", step_size, 0),
      MOTIONOPT_FIELD(double, "w_root_pos", weights.w_root_pos),
      MOTIONOPT_FIELD(double, "w_root_rot", weights.w_root_rot),
      MOTIONOPT_FIELD(double, "w_joint_rot", weights.w_joint_rot),
      MOTIONOPT_FIELD(double, "w_smoothness", weights.w_smoothness),
      MOTIONOPT_FIELD(double, "w_penetration", weights.w_penetration),
      MOTIONOPT_FIELD(double, "w_contact", weights.w_contact),
      MOTIONOPT_FIELD(double, "w_sliding", weights.w_sliding),
      MOTIONOPT_FIELD(double, "w_body_constraints", weights.w_body_constraints),
      MOTIONOPT_FIELD(double, "w_jerk", weights.w_jerk),
      MOTIONOPT_FIELD(double, "w_joint_limits", weights.w_joint_limits),
      MOTIONOPT_FIELD_MIN(double, "max_jerk", weights.max_jerk, 0),
      MOTIONOPT_FIELD_ONE_OF("contact_model", contact_model, "contact model", "parc", "plant"),
      MOTIONOPT_FIELD(double, "w_plant", weights.w_plant),
      MOTIONOPT_FIELD_MIN(int, "plant_blend_frames", plant_blend_frames, 0),
      MOTIONOPT_FIELD_ONE_OF("plant_target", plant_target, "plant target", "anchor", "step"),
      MOTIONOPT_FIELD_MIN(double, "plant_huber_scale", plant_huber_scale, 1e-9),
      MOTIONOPT_FIELD_MIN(int, "contact_gap_fill", contact_gap_fill, 0),
      MOTIONOPT_FIELD_MIN(int, "min_contact_run", min_contact_run, 1),
      MOTIONOPT_FIELD(bool, "use_wandb", use_wandb),
      MOTIONOPT_FIELD_MIN(int, "frame_stride", frame_stride, 1),
      MOTIONOPT_FIELD(bool, "auto_compute_body_constraints", auto_compute_body_constraints),
      MOTIONOPT_FIELD_ONE_OF("body_constraint_projection", body_constraint_projection, "projection",
                             "closest", "parc"),
      MOTIONOPT_FIELD_MIN(double, "body_constraint_sole_height", body_constraint_sole_height, 0.0),
      MOTIONOPT_FIELD_MIN(double, "body_constraint_sole_radius", body_constraint_sole_radius, 0.0),
      MOTIONOPT_FIELD_ONE_OF("optimizer", optimizer, "optimizer", "adam", "lbfgs"),
      MOTIONOPT_FIELD(double, "stop_at_total", stop_at_total),
      MOTIONOPT_FIELD_MIN(double, "lbfgs_smoothing", lbfgs_smoothing, 0.0),
      MOTIONOPT_FIELD_MIN(int, "char_point_samples.sphere_num_subdivisions",
                          char_point_samples.sphere_num_subdivisions, 0),
      MOTIONOPT_FIELD_MIN(int, "char_point_samples.box_num_slices",
                          char_point_samples.box_num_slices, 1),
      MOTIONOPT_FIELD_MIN(int, "char_point_samples.box_dim_x", char_point_samples.box_dim_x, 1),
      MOTIONOPT_FIELD_MIN(int, "char_point_samples.box_dim_y", char_point_samples.box_dim_y, 1),
      MOTIONOPT_FIELD_MIN(int, "char_point_samples.capsule_num_circle_points",
                          char_point_samples.capsule_num_circle_points, 1),
      MOTIONOPT_FIELD_MIN(int, "char_point_samples.capsule_num_sphere_subdivisions",
                          char_point_samples.capsule_num_sphere_subdivisions, 0),
      MOTIONOPT_FIELD_MIN(int, "char_point_samples.capsule_num_cylinder_slices",
                          char_point_samples.capsule_num_cylinder_slices, 1),
      MOTIONOPT_FIELD_MIN(int, "char_point_samples.cylinder_num_circle_points",
                          char_point_samples.cylinder_num_circle_points, 1),
      MOTIONOPT_FIELD_MIN(int, "char_point_samples.cylinder_num_slices",
                          char_point_samples.cylinder_num_slices, 1),
      MOTIONOPT_FIELD_MIN(int, "char_point_samples.mesh_num_points",
                          char_point_samples.mesh_num_points, 0),
      MOTIONOPT_FIELD_MIN(double, "char_point_samples.mesh_points_per_m2",
                          char_point_samples.mesh_points_per_m2, 0.0),
      MOTIONOPT_FIELD(std::uint64_t, "char_point_samples.seed", char_point_samples.seed),
      MOTIONOPT_FIELD(bool, "char_point_samples.parc_capsule_orientation",
                      char_point_samples.parc_capsule_orientation),
      MOTIONOPT_FIELD_ONE_OF("char_point_samples.geoms", char_point_samples.geoms, "geom kind",
                             "collision", "visual", "all"),
      MOTIONOPT_FIELD(std::vector<int>, "char_point_samples.geom_groups",
                      char_point_samples.geom_groups),
      MOTIONOPT_FIELD(std::string, "char_point_samples.skin", skin_file),
      field<std::map<std::string, std::string>>(
          "char_point_samples.skin_body_map",
          [](Config& c) -> std::map<std::string, std::string>& { return c.skin_body_map; }),
      MOTIONOPT_FIELD(bool, "char_point_samples.skin_y_up", skin_y_up),
      MOTIONOPT_FIELD_MIN(int, "char_point_samples.skin_num_points", skin_num_points, 1),
      MOTIONOPT_FIELD(std::string, "terrain.file", terrain.file),
      MOTIONOPT_FIELD_ONE_OF("terrain.backend", terrain.backend, "backend", "auto", "heightfield",
                             "vdb", "mesh-exact", "embree", "primitives"),
      MOTIONOPT_FIELD_MIN(double, "terrain.voxel_size", terrain.voxel_size, 1e-6),
      MOTIONOPT_FIELD_MIN(double, "terrain.exterior_band", terrain.exterior_band, 0),
      MOTIONOPT_FIELD_MIN(double, "terrain.interior_band", terrain.interior_band, 0),
      MOTIONOPT_FIELD_ONE_OF("terrain.far_field", terrain.far_field, "far field", "exact",
                             "coarse"),
      MOTIONOPT_FIELD_MIN(double, "terrain.far_voxel_size", terrain.far_voxel_size, 1e-6),
      MOTIONOPT_FIELD_MIN(double, "terrain.far_exterior_band", terrain.far_exterior_band, 0),
      MOTIONOPT_FIELD(std::string, "terrain.cache_dir", terrain.cache_dir),
      MOTIONOPT_FIELD(bool, "terrain.close_open_mesh", terrain.close_open_mesh),
      MOTIONOPT_FIELD(bool, "terrain.include_visual_geoms", terrain.include_visual_geoms),
      MOTIONOPT_FIELD(std::string, "body_points_file", body_points_file),
      MOTIONOPT_FIELD(std::string, "body_constraints_file", body_constraints_file),
      MOTIONOPT_FIELD_MIN(int, "threads", threads, 0),
      MOTIONOPT_FIELD(std::string, "log_file", log_file),
      MOTIONOPT_FIELD(std::string, "exp_name", exp_name),
      MOTIONOPT_FIELD(std::uint64_t, "seed", seed),
  };
  return table;
}

#undef MOTIONOPT_FIELD
#undef MOTIONOPT_FIELD_MIN

// PARC keys that mean nothing here; accepted so PARC's configs load unchanged.
struct IgnoredKey {
  const char* key;
  const char* note;
};
const std::vector<IgnoredKey>& ignored_keys() {
  static const std::vector<IgnoredKey> keys = {
      {"device", "runs on the CPU with TBB threads (see 'threads')"},
      {"make_looping", "PARC's run_optimize_motions.py does not read it either"},
  };
  return keys;
}

const std::vector<std::string>& section_names() {
  static const std::vector<std::string> names = {"terrain", "char_point_samples"};
  return names;
}

std::vector<std::string> all_names_for_suggestions() {
  std::vector<std::string> names = known_config_keys();
  for (const auto& k : ignored_keys()) names.push_back(k.key);
  for (const auto& s : section_names()) names.push_back(s);
  return names;
}

const Field* find_field(const std::string& key) {
  for (const Field& f : fields())
    if (f.key == key) return &f;
  return nullptr;
}

[[noreturn]] void fail_unknown_key(const Location& where) {
  std::string message = where.str() + ": unknown key";
  // Suggest by the full dotted name, and by the last part alone (a nested key at top level).
  std::string hint = nearest_key(where.key, all_names_for_suggestions());
  if (hint.empty()) {
    const std::string leaf = where.key.substr(where.key.rfind('.') + 1);
    for (const std::string& k : known_config_keys())
      if (k.size() > leaf.size() && k.compare(k.size() - leaf.size(), leaf.size(), leaf) == 0 &&
          k[k.size() - leaf.size() - 1] == '.')
        hint = k;
  }
  if (!hint.empty()) message += "; did you mean '" + hint + "'?";
  throw UsageError(message);
}

void set_key(const std::string& key, const YAML::Node& value, const Location& where,
             Config& config) {
  if (const Field* f = find_field(key)) {
    f->read(config, value, where);
    return;
  }
  for (const auto& ignored : ignored_keys()) {
    if (key == ignored.key) {
      config.notes.push_back(std::string("'") + key + "' is ignored: " + ignored.note);
      return;
    }
  }
  for (const auto& section : section_names()) {
    if (key == section) {
      if (value.IsNull()) return;  // an empty section
      fail_type(where, value, "a mapping");
    }
  }
  fail_unknown_key(where);
}

void read_map(const YAML::Node& map, const std::string& prefix, const std::string& source,
              Config& config) {
  for (const auto& entry : map) {
    const std::string key = prefix + entry.first.as<std::string>();
    Location where{source, key, entry.first.Mark().line + 1};
    bool is_section = false;
    for (const auto& s : section_names()) is_section |= (prefix.empty() && key == s);
    if (is_section && entry.second.IsMap()) {
      read_map(entry.second, key + ".", source, config);
    } else {
      set_key(key, entry.second, where, config);
    }
  }
}

void check_all(const Config& config) {
  const std::string weights_problem = config.weights.invalid_reason();
  if (!weights_problem.empty()) throw UsageError(config.source + ": " + weights_problem);
  for (const Field& f : fields()) {
    if (!f.check) continue;
    const std::string problem = f.check(config);
    if (!problem.empty()) throw UsageError(config.source + ": " + problem);
  }
}

}  // namespace

std::vector<std::string> known_config_keys() {
  std::vector<std::string> keys;
  for (const Field& f : fields()) keys.push_back(f.key);
  return keys;
}

Config load_config_from_string(const std::string& yaml, const std::string& source_name) {
  Config config;
  config.source = source_name;
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    throw UsageError(source_name + ":" + std::to_string(e.mark.line + 1) + ":" +
                     std::to_string(e.mark.column + 1) + ": bad YAML: " + e.msg);
  }
  if (root.IsNull()) return config;  // an empty file: all defaults
  if (!root.IsMap())
    throw UsageError(source_name + ": expected a mapping of keys to values at the top level");
  read_map(root, "", source_name, config);
  check_all(config);
  return config;
}

Config load_config(const std::string& path) {
  return load_config_from_string(read_text_file(path, "config"), path);
}

void apply_config_override(const std::string& assignment, Config& config) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw UsageError("--set " + assignment + ": expected key=value");
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception&) {
    value = YAML::Node(text);  // not YAML: take it as a plain string
  }
  set_key(key, value, Location{"--set", key, -1}, config);
  const std::string saved_source = config.source;
  config.source = "--set " + assignment;
  check_all(config);
  config.source = saved_source;
}

std::string resolve_input_path(const std::string& path, const Config& config) {
  namespace fs = std::filesystem;
  if (path.empty() || fs::path(path).is_absolute() || fs::exists(path) || config.source.empty())
    return path;
  const fs::path beside = fs::path(config.source).parent_path() / path;
  if (fs::exists(beside)) return beside.string();
  return path;
}

}  // namespace motionopt
