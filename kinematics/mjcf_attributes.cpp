#include "kinematics/mjcf_attributes.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace motionopt {
namespace {

constexpr double kPi = 3.14159265358979323846;
// The parser recurses into nested <default>s; a hostile file nested far deeper would
// overflow the stack. Real files nest a few levels.
constexpr int kMaxNesting = 1000;

std::string in_quotes(const std::string& s) { return "'" + s + "'"; }

}  // namespace

void mjcf_fail(const std::string& where, const std::string& attribute, const std::string& message) {
  throw std::runtime_error(where + ": attribute '" + attribute + "': " + message);
}

std::vector<double> mjcf_numbers(const std::string& text, size_t min_count, size_t max_count,
                                 const std::string& where, const std::string& name) {
  std::vector<double> values;
  std::istringstream stream(text);
  std::string token;
  while (stream >> token) {
    errno = 0;
    char* end = nullptr;
    const double value = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(value))
      mjcf_fail(where, name, "expected numbers, got " + in_quotes(text));
    values.push_back(value);
  }
  if (values.size() < min_count || values.size() > max_count) {
    const std::string expected =
        min_count == max_count ? std::to_string(min_count)
                               : std::to_string(min_count) + " to " + std::to_string(max_count);
    mjcf_fail(where, name,
              "expected " + expected + " numbers, got " + std::to_string(values.size()) + " (" +
                  in_quotes(text) + ")");
  }
  return values;
}

Vec3 mjcf_vec3(const std::string& text, const std::string& where, const std::string& name) {
  const std::vector<double> v = mjcf_numbers(text, 3, 3, where, name);
  return Vec3(v[0], v[1], v[2]);
}

double MjcfAngles::to_radians(double angle) const { return degrees ? angle * kPi / 180.0 : angle; }

void MjcfAngles::read_compiler(const pugi::xml_node& node, const std::string& where) {
  if (const pugi::xml_attribute a = node.attribute("angle")) {
    const std::string value = a.value();
    if (value == "degree") {
      degrees = true;
    } else if (value == "radian") {
      degrees = false;
    } else {
      mjcf_fail(where, "angle", "expected 'degree' or 'radian', got " + in_quotes(value));
    }
  }
  if (const pugi::xml_attribute a = node.attribute("eulerseq")) {
    const std::string value = a.value();
    bool ok = value.size() == 3;
    for (char c : value) ok = ok && std::string("xyzXYZ").find(c) != std::string::npos;
    if (!ok) mjcf_fail(where, "eulerseq", "expected 3 letters of xyzXYZ, got " + in_quotes(value));
    eulerseq = value;
  }
}

Quat mjcf_orientation(const MjcfLookup& lookup, const MjcfAngles& angles,
                      const std::string& where) {
  static const char* kKinds[] = {"quat", "axisangle", "euler", "xyaxes", "zaxis"};
  std::string kind, text;
  for (const char* k : kKinds) {
    if (const std::optional<std::string> value = lookup(k)) {
      if (!kind.empty())
        mjcf_fail(where, k, "more than one orientation given (" + kind + " and " + k + ")");
      kind = k;
      text = *value;
    }
  }
  if (kind.empty()) return Quat::Identity();
  if (kind == "quat") {
    const std::vector<double> v = mjcf_numbers(text, 4, 4, where, kind);
    // MJCF writes w x y z. Stable norms: a finite 1e308 must not overflow to inf.
    const Eigen::Vector4d wxyz(v[0], v[1], v[2], v[3]);
    if (wxyz.stableNorm() < 1e-12) mjcf_fail(where, kind, "expected a non-zero quaternion");
    const Eigen::Vector4d unit = wxyz.stableNormalized();
    return Quat(unit[0], unit[1], unit[2], unit[3]);
  }
  if (kind == "axisangle") {
    const std::vector<double> v = mjcf_numbers(text, 4, 4, where, kind);
    const Vec3 axis(v[0], v[1], v[2]);
    if (axis.stableNorm() < 1e-12) mjcf_fail(where, kind, "expected a non-zero axis");
    return quat_from_axis_angle(axis.stableNormalized(), angles.to_radians(v[3]));
  }
  if (kind == "euler") {
    const Vec3 values = mjcf_vec3(text, where, kind);
    Quat q = Quat::Identity();
    for (int i = 0; i < 3; ++i) {
      const char axis_char = angles.eulerseq[i];
      const int axis_index = std::tolower(axis_char) - 'x';
      const Quat r = quat_from_axis_angle(Vec3::Unit(axis_index), angles.to_radians(values[i]));
      // Lower case: axes move with the frame (post-multiply); upper case: fixed axes.
      q = std::islower(axis_char) ? Quat(q * r) : Quat(r * q);
    }
    return q.normalized();
  }
  if (kind == "zaxis") {
    const Vec3 z = mjcf_vec3(text, where, kind);
    if (z.stableNorm() < 1e-12) mjcf_fail(where, kind, "expected a non-zero vector");
    return Quat::FromTwoVectors(Vec3::UnitZ(), z.stableNormalized()).normalized();
  }
  // xyaxes
  const std::vector<double> v = mjcf_numbers(text, 6, 6, where, kind);
  Vec3 x(v[0], v[1], v[2]), y(v[3], v[4], v[5]);
  if (x.stableNorm() < 1e-12) mjcf_fail(where, kind, "expected a non-zero x axis");
  x.stableNormalize();
  if (y.cwiseAbs().maxCoeff() > 1.0) y /= y.cwiseAbs().maxCoeff();  // x . y must not overflow
  y -= x * x.dot(y);
  if (y.norm() < 1e-12) mjcf_fail(where, kind, "expected a y axis not parallel to x");
  y.normalize();
  Mat3 m;
  m.col(0) = x;
  m.col(1) = y;
  m.col(2) = x.cross(y);
  return Quat(m).normalized();
}

MjcfDefaults::MjcfDefaults() { classes_["main"] = DefaultClass(); }

void MjcfDefaults::read(const pugi::xml_node& node, const std::string& where) {
  read_class(node, "", 0, where);
}

void MjcfDefaults::read_class(const pugi::xml_node& node, const std::string& parent, int depth,
                              const std::string& where) {
  if (depth > kMaxNesting)
    mjcf_fail(where + ": <default>", "class",
              "defaults nested deeper than " + std::to_string(kMaxNesting) + " levels");
  std::string name = node.attribute("class").as_string();
  if (name.empty()) {
    if (!parent.empty())
      mjcf_fail(where + ": <default> inside class " + in_quotes(parent), "class", "missing");
    name = "main";
  }
  DefaultClass cls = parent.empty() ? classes_["main"] : classes_.at(parent);
  for (const pugi::xml_node& element : node.children()) {
    if (element.type() != pugi::node_element || std::string(element.name()) == "default") continue;
    AttributeMap& attrs = cls[element.name()];
    for (const pugi::xml_attribute& a : element.attributes()) attrs[a.name()] = a.value();
  }
  classes_[name] = cls;
  for (const pugi::xml_node& child : node.children("default"))
    read_class(child, name, depth + 1, where);
}

std::optional<std::string> MjcfDefaults::attribute(const pugi::xml_node& node,
                                                   const std::string& name,
                                                   const std::string& cls) const {
  if (const pugi::xml_attribute a = node.attribute(name.c_str())) return std::string(a.value());
  const auto c = classes_.find(cls);
  if (c == classes_.end()) return std::nullopt;
  const auto element = c->second.find(node.name());
  if (element == c->second.end()) return std::nullopt;
  const auto value = element->second.find(name);
  if (value == element->second.end()) return std::nullopt;
  return value->second;
}

}  // namespace motionopt
