#include "kinematics/mjcf_loader.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <pugixml.hpp>
#include <sstream>
#include <stdexcept>

#include "kinematics/mjcf_attributes.h"

namespace motionopt {

namespace {

// Nesting of <body> and of <default> elements; the parser recurses, so a hostile file
// nested far deeper would overflow the stack. Real characters nest a few tens deep.
constexpr int kMaxNesting = 1000;
// No character is a billion metres long; beyond this, sums of lengths (fromto, nested body
// offsets) could overflow to inf.
constexpr double kMaxLength = 1e9;

struct MeshAsset {
  std::string file;
  Vec3 scale = Vec3::Ones();
};

std::string in_quotes(const std::string& s) { return "'" + s + "'"; }

class MjcfParser {
 public:
  MjcfParser(std::string source, std::string base_dir)
      : source_(std::move(source)), base_dir_(std::move(base_dir)) {}

  ModelSpec parse(const std::string& xml) {
    pugi::xml_document doc;
    const pugi::xml_parse_result result = doc.load_string(xml.c_str());
    if (!result)
      throw std::runtime_error(source_ + ": XML parse error at offset " +
                               std::to_string(result.offset) + ": " + result.description());
    const pugi::xml_node mujoco = doc.child("mujoco");
    if (!mujoco) throw std::runtime_error(source_ + ": expected a <mujoco> root element");
    spec_.name = mujoco.attribute("model").as_string();
    spec_.source_file = source_;

    for (const pugi::xml_node& node : mujoco.children()) {
      const std::string tag = node.name();
      if (tag == "compiler") parse_compiler(node);
      if (tag == "include") fail("<include>", "file", "includes are not supported");
    }
    for (const pugi::xml_node& node : mujoco.children("default")) defaults_.read(node, source_);
    for (const pugi::xml_node& asset : mujoco.children("asset"))
      for (const pugi::xml_node& mesh : asset.children("mesh")) parse_mesh_asset(mesh);
    for (const pugi::xml_node& custom : mujoco.children("custom")) parse_custom(custom);

    int worldbodies = 0;
    for (const pugi::xml_node& world : mujoco.children("worldbody")) {
      ++worldbodies;
      parse_worldbody(world);
    }
    if (worldbodies != 1)
      fail("<mujoco>", "worldbody",
           "expected exactly one <worldbody>, found " + std::to_string(worldbodies));
    assign_dof_layout(spec_);
    return spec_;
  }

 private:
  [[noreturn]] void fail(const std::string& context, const std::string& attribute,
                         const std::string& message) const {
    throw std::runtime_error(source_ + ": " + context + ": attribute '" + attribute +
                             "': " + message);
  }

  // ---- attributes and numbers -------------------------------------------------------------

  std::optional<std::string> attribute(const pugi::xml_node& node, const std::string& name,
                                       const std::string& cls) const {
    return defaults_.attribute(node, name, cls);
  }

  std::vector<double> numbers(const std::string& text, size_t min_count, size_t max_count,
                              const std::string& context, const std::string& name) const {
    return mjcf_numbers(text, min_count, max_count, source_ + ": " + context, name);
  }

  Vec3 vec3(const std::string& text, const std::string& context, const std::string& name) const {
    return mjcf_vec3(text, source_ + ": " + context, name);
  }

  // A position or size in metres, within kMaxLength.
  void check_lengths(const std::vector<double>& v, const std::string& context,
                     const std::string& name) const {
    for (double x : v)
      if (!(std::abs(x) <= kMaxLength))
        fail(context, name, "expected lengths within 1e9 m, got " + std::to_string(x));
  }
  Vec3 position(const std::string& text, const std::string& context,
                const std::string& name) const {
    const Vec3 p = vec3(text, context, name);
    check_lengths({p.x(), p.y(), p.z()}, context, name);
    return p;
  }

  double to_radians(double angle) const { return angles_.to_radians(angle); }

  Quat orientation(const pugi::xml_node& node, const std::string& cls,
                   const std::string& context) const {
    return mjcf_orientation(
        [&](const char* name) { return attribute(node, name, cls); }, angles_,
        source_ + ": " + context);
  }

  // ---- top-level sections -----------------------------------------------------------------

  void parse_compiler(const pugi::xml_node& node) {
    angles_.read_compiler(node, source_ + ": <compiler>");
    if (const pugi::xml_attribute a = node.attribute("meshdir")) meshdir_ = a.value();
    if (const pugi::xml_attribute a = node.attribute("autolimits")) {
      const std::string value = a.value();
      if (value != "true" && value != "false")
        fail("<compiler>", "autolimits", "expected true or false, got " + in_quotes(value));
      autolimits_ = value == "true";
    }
    if (const pugi::xml_attribute a = node.attribute("coordinate")) {
      if (std::string(a.value()) != "local")
        fail("<compiler>", "coordinate",
             "only 'local' coordinates are supported, got " + in_quotes(a.value()));
    }
  }

  void parse_mesh_asset(const pugi::xml_node& node) {
    const std::string cls = node.attribute("class") ? node.attribute("class").as_string() : "main";
    require_class(cls, "mesh asset");
    const std::optional<std::string> file = attribute(node, "file", cls);
    std::string name = node.attribute("name").as_string();
    const std::string context = "mesh asset " + in_quotes(name);
    if (!file || file->empty()) fail(context, "file", "missing");
    if (name.empty()) name = std::filesystem::path(*file).stem().string();
    MeshAsset mesh;
    std::filesystem::path path(*file);
    if (path.is_relative()) path = std::filesystem::path(base_dir_) / meshdir_ / path;
    mesh.file = path.lexically_normal().string();
    if (!std::filesystem::exists(path))
      fail("mesh asset " + in_quotes(name), "file", "mesh file not found: " + in_quotes(mesh.file));
    if (const std::optional<std::string> scale = attribute(node, "scale", cls))
      mesh.scale = vec3(*scale, context, "scale");
    if (meshes_.count(name)) fail(context, "name", "duplicate mesh name");
    meshes_[name] = mesh;
  }

  void parse_custom(const pugi::xml_node& node) {
    // PARC/MimicKit keep contact bodies outside MJCF; we accept them as a custom text field.
    for (const pugi::xml_node& text : node.children("text")) {
      const std::string name = text.attribute("name").as_string();
      if (name != "contact_bodies" && name != "custom_contact_info") continue;
      std::istringstream stream(text.attribute("data").as_string());
      std::string body;
      while (stream >> body) spec_.contact_bodies.push_back(body);
    }
  }

  void require_class(const std::string& cls, const std::string& context) const {
    if (!defaults_.has(cls)) fail(context, "class", "unknown default class " + in_quotes(cls));
  }

  // ---- bodies -----------------------------------------------------------------------------

  void parse_worldbody(const pugi::xml_node& world) {
    int roots = 0;
    for (const pugi::xml_node& node : world.children()) {
      if (node.type() != pugi::node_element) continue;
      const std::string tag = node.name();
      if (tag == "body") {
        ++roots;
        if (roots > 1)
          fail("<worldbody>", "body",
               "expected exactly one top body (the root), found a second one " +
                   in_quotes(node.attribute("name").as_string()));
        parse_body(node, -1, "main", 0);
      } else if (tag == "geom") {
        const std::string cls = element_class(node, "main", "<worldbody> geom");
        const std::string type = attribute(node, "type", cls).value_or("sphere");
        if (type != "plane")
          fail("<worldbody> geom " + in_quotes(node.attribute("name").as_string()), "type",
               "only plane geoms (floors, ignored) may sit in the worldbody, got " +
                   in_quotes(type));
      } else if (tag == "joint" || tag == "freejoint") {
        fail("<worldbody>", "joint", "joints must belong to a body");
      } else {
        check_known_child(node, "<worldbody>");
      }
    }
    if (roots == 0)
      fail("<worldbody>", "body", "expected exactly one top body (the root), found none");
  }

  void check_known_child(const pugi::xml_node& node, const std::string& context) const {
    static const char* kIgnored[] = {"inertial", "site", "camera", "light", "plugin"};
    const std::string tag = node.name();
    for (const char* ignored : kIgnored)
      if (tag == ignored) return;
    fail(context, "<" + tag + ">", "element not supported by the kinematic loader");
  }

  std::string element_class(const pugi::xml_node& node, const std::string& inherited,
                            const std::string& context) const {
    std::string cls = inherited;
    if (const pugi::xml_attribute a = node.attribute("class")) cls = a.value();
    require_class(cls, context);
    return cls;
  }

  struct JointElement {
    std::string name, type;
    Vec3 axis = Vec3::UnitZ();
    std::vector<double> range;  // radians, empty when unlimited
  };

  void parse_body(const pugi::xml_node& node, int parent, const std::string& inherited_class,
                  int depth) {
    const int index = static_cast<int>(spec_.bodies.size());
    if (depth > kMaxNesting)
      fail("body #" + std::to_string(index), "<body>",
           "bodies nested deeper than " + std::to_string(kMaxNesting) + " levels");
    Body body;
    body.parent = parent;
    body.name = node.attribute("name").as_string();
    if (body.name.empty()) {
      const std::string parent_name =
          parent < 0 ? std::string("worldbody") : spec_.bodies[parent].name;
      fail("body #" + std::to_string(index) + " (child of " + in_quotes(parent_name) + ")", "name",
           "missing; every body needs a name");
    }
    const std::string context = "body " + in_quotes(body.name);
    std::string childclass = inherited_class;
    if (const pugi::xml_attribute a = node.attribute("childclass")) {
      childclass = a.value();
      require_class(childclass, context);
    }
    if (const pugi::xml_attribute a = node.attribute("pos"))
      body.local_pos = position(a.value(), context, "pos");
    // Body orientation is not defaultable in MJCF: read only the body's own attributes.
    body.local_rot = orientation(node, "", context);

    std::vector<JointElement> joints;
    for (const pugi::xml_node& child : node.children()) {
      if (child.type() != pugi::node_element) continue;
      const std::string tag = child.name();
      if (tag == "joint" || tag == "freejoint") {
        joints.push_back(parse_joint(child, childclass, context));
      } else if (tag == "geom") {
        parse_geom(child, childclass, context, body);
      } else if (tag != "body") {
        check_known_child(child, context);
      }
    }
    assign_joint(joints, index, context, body);
    spec_.bodies.push_back(body);
    for (const pugi::xml_node& child : node.children("body"))
      parse_body(child, index, childclass, depth + 1);
  }

  JointElement parse_joint(const pugi::xml_node& node, const std::string& inherited,
                           const std::string& body_context) const {
    JointElement joint;
    joint.name = node.attribute("name").as_string();
    const std::string context = body_context + ": joint " + in_quotes(joint.name);
    if (std::string(node.name()) == "freejoint") {
      joint.type = "free";
      return joint;
    }
    const std::string cls = element_class(node, inherited, context);
    joint.type = attribute(node, "type", cls).value_or("hinge");  // MuJoCo's default
    if (joint.type != "hinge" && joint.type != "ball" && joint.type != "free") {
      if (joint.type == "slide")
        fail(context, "type", "slide joints are not supported (bodies translate only at the root)");
      fail(context, "type",
           "unknown joint type " + in_quotes(joint.type) + "; expected hinge, ball or free");
    }
    if (const std::optional<std::string> pos = attribute(node, "pos", cls)) {
      if (vec3(*pos, context, "pos").norm() != 0.0)
        fail(context, "pos", "joint position offsets are not supported, got " + in_quotes(*pos));
    }
    if (const std::optional<std::string> axis = attribute(node, "axis", cls)) {
      joint.axis = vec3(*axis, context, "axis");
      if (joint.axis.norm() < 1e-12) fail(context, "axis", "expected a non-zero axis");
      joint.axis.normalize();
    }
    const std::string limited = attribute(node, "limited", cls).value_or("auto");
    if (limited != "true" && limited != "false" && limited != "auto")
      fail(context, "limited", "expected true, false or auto, got " + in_quotes(limited));
    if (const std::optional<std::string> range = attribute(node, "range", cls)) {
      const std::vector<double> r = numbers(*range, 2, 2, context, "range");
      if (r[0] > r[1]) fail(context, "range", "expected lower <= upper, got " + in_quotes(*range));
      // MuJoCo: limited="auto" means "limited when a range is given" under autolimits (the
      // default since MuJoCo 3); with autolimits="false" a range needs limited="true".
      if (limited == "auto" && !autolimits_)
        fail(context, "limited",
             "a range without limited=\"true\" while <compiler autolimits=\"false\">");
      if (limited != "false" && joint.type != "free")
        joint.range = {to_radians(r[0]), to_radians(r[1])};
    }
    return joint;
  }

  void assign_joint(const std::vector<JointElement>& joints, int index, const std::string& context,
                    Body& body) const {
    int hinges = 0, balls = 0, frees = 0;
    for (const JointElement& j : joints) {
      hinges += j.type == "hinge";
      balls += j.type == "ball";
      frees += j.type == "free";
    }
    if (index == 0) {
      if (hinges + balls > 0 || frees > 1)
        fail(context, "joint",
             "the root body must have one free joint (or none), found " +
                 std::to_string(joints.size()) + " joints");
      body.joint = JointType::kRoot;
      return;
    }
    if (frees > 0) fail(context, "joint", "free joints are only allowed in the root body");
    if (joints.empty()) {
      body.joint = JointType::kFixed;
      return;
    }
    if (balls > 0) {
      if (joints.size() != 1)
        fail(context, "joint",
             "a ball joint must be the only joint of its body, found " +
                 std::to_string(joints.size()) + " joints");
      body.joint = JointType::kSpherical;
      if (!joints[0].range.empty()) {
        body.limits.lower.push_back(joints[0].range[0]);
        body.limits.upper.push_back(joints[0].range[1]);
      }
      return;
    }
    if (hinges == 1) {
      body.joint = JointType::kHinge;
      body.hinge_axis = joints[0].axis;
      if (!joints[0].range.empty()) {
        body.limits.lower.push_back(joints[0].range[0]);
        body.limits.upper.push_back(joints[0].range[1]);
      }
      return;
    }
    if (hinges != 3)
      fail(context, "joint",
           std::to_string(hinges) +
               " hinge joints in one body are not supported; expected 1 (hinge) "
               "or 3 (one spherical joint)");
    // PARC: three hinges form one spherical joint parameterised by an exp map; axes ignored.
    body.joint = JointType::kSpherical;
    bool all_limited = true;
    for (const JointElement& j : joints) all_limited = all_limited && !j.range.empty();
    if (all_limited) {
      for (const JointElement& j : joints) {
        body.limits.lower.push_back(j.range[0]);
        body.limits.upper.push_back(j.range[1]);
      }
    }
  }

  // contype, conaffinity (bit masks) and group: integers, defaults from the class cascade.
  void read_collision_bits(const pugi::xml_node& node, const std::string& cls,
                           const std::string& context, Geom& geom) const {
    const std::pair<const char*, int*> fields[] = {
        {"contype", &geom.contype}, {"conaffinity", &geom.conaffinity}, {"group", &geom.group}};
    for (const auto& [name, out] : fields) {
      const std::optional<std::string> text = attribute(node, name, cls);
      if (!text) continue;
      errno = 0;
      char* end = nullptr;
      const long value = std::strtol(text->c_str(), &end, 10);
      while (end && std::isspace(static_cast<unsigned char>(*end))) ++end;
      if (end == text->c_str() || *end != '\0' || errno == ERANGE || value < 0 || value > 2147483647L)
        fail(context, name, "expected a non-negative integer, got " + in_quotes(*text));
      *out = static_cast<int>(value);
    }
  }

  void parse_geom(const pugi::xml_node& node, const std::string& inherited,
                  const std::string& body_context, Body& body) const {
    Geom geom;
    geom.name = node.attribute("name").as_string();
    const std::string context = body_context + ": geom " + in_quotes(geom.name);
    const std::string cls = element_class(node, inherited, context);
    const std::string type = attribute(node, "type", cls).value_or("sphere");  // MuJoCo's default
    const std::optional<std::string> size_text = attribute(node, "size", cls);
    const std::optional<std::string> fromto = attribute(node, "fromto", cls);
    auto size = [&](size_t min_count) {
      if (!size_text) fail(context, "size", "missing (a " + type + " needs it)");
      const std::vector<double> v = numbers(*size_text, min_count, 3, context, "size");
      check_lengths(v, context, "size");
      for (size_t i = 0; i < min_count; ++i)
        if (!(v[i] > 0.0))
          fail(context, "size", "expected positive sizes, got " + in_quotes(*size_text));
      return v;
    };

    if (fromto && type != "capsule" && type != "cylinder")
      fail(context, "fromto",
           "only capsule and cylinder geoms may use fromto, this one is " + in_quotes(type));
    if (type == "sphere") {
      geom.type = GeomType::kSphere;
      geom.size = Vec3(size(1)[0], 0.0, 0.0);
    } else if (type == "box") {
      geom.type = GeomType::kBox;
      const std::vector<double> v = size(3);
      geom.size = Vec3(v[0], v[1], v[2]);
    } else if (type == "capsule" || type == "cylinder") {
      geom.type = type == "capsule" ? GeomType::kCapsule : GeomType::kCylinder;
      if (fromto) {
        const std::vector<double> v = numbers(*fromto, 6, 6, context, "fromto");
        check_lengths(v, context, "fromto");
        const Vec3 a(v[0], v[1], v[2]), b(v[3], v[4], v[5]);
        const Vec3 d = b - a;
        if (d.norm() < 1e-12) fail(context, "fromto", "the two end points coincide");
        geom.size = Vec3(size(1)[0], 0.5 * d.norm(), 0.0);
        geom.pos = 0.5 * (a + b);
        geom.quat = Quat::FromTwoVectors(Vec3::UnitZ(), d).normalized();
        read_collision_bits(node, cls, context, geom);
        body.geoms.push_back(geom);
        return;
      }
      const std::vector<double> v = size(2);
      geom.size = Vec3(v[0], v[1], 0.0);
    } else if (type == "mesh") {
      geom.type = GeomType::kMesh;
      const std::optional<std::string> mesh = attribute(node, "mesh", cls);
      if (!mesh) fail(context, "mesh", "missing (a mesh geom must name an <asset> mesh)");
      const auto asset = meshes_.find(*mesh);
      if (asset == meshes_.end())
        fail(context, "mesh", "no <asset> mesh named " + in_quotes(*mesh));
      geom.mesh_file = asset->second.file;
      geom.mesh_scale = asset->second.scale;
      geom.size = geom.mesh_scale;
    } else if (type == "plane") {
      fail(context, "type", "plane geoms are only allowed in the worldbody");
    } else {
      fail(context, "type",
           "unsupported geom type " + in_quotes(type) +
               "; expected sphere, box, capsule, cylinder or mesh");
    }
    if (const std::optional<std::string> pos = attribute(node, "pos", cls))
      geom.pos = position(*pos, context, "pos");
    geom.quat = orientation(node, cls, context);
    read_collision_bits(node, cls, context, geom);
    body.geoms.push_back(geom);
  }

  std::string source_;
  std::string base_dir_;
  MjcfAngles angles_;
  bool autolimits_ = true;  // MuJoCo 3's default (2.x defaulted to false)
  std::string meshdir_;
  MjcfDefaults defaults_;
  std::map<std::string, MeshAsset> meshes_;
  ModelSpec spec_;
};

}  // namespace

ModelSpec parse_mjcf_string(const std::string& xml, const std::string& source_name,
                            const std::string& base_dir) {
  return MjcfParser(source_name, base_dir).parse(xml);
}

ModelSpec parse_mjcf_file(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error(path + ": cannot open the MJCF file");
  std::ostringstream text;
  text << file.rdbuf();
  const std::string base_dir = std::filesystem::path(path).parent_path().string();
  return parse_mjcf_string(text.str(), path, base_dir);
}

Model load_mjcf(const std::string& path) {
  ModelSpec spec = parse_mjcf_file(path);
  try {
    return Model(std::move(spec));
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(e.what());
  }
}

}  // namespace motionopt
