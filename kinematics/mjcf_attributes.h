// MJCF attribute reading shared by the kinematic loader (kinematics/mjcf_loader) and the
// scene reader (geometry/scene): numbers, orientations, <compiler> angles and the <default>
// cascade. Errors are std::runtime_error "<where>: attribute '<name>': <what>", where `where`
// names the file and the element.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <pugixml.hpp>
#include <string>
#include <vector>

#include "kinematics/rotation.h"

namespace motionopt {

[[noreturn]] void mjcf_fail(const std::string& where, const std::string& attribute,
                            const std::string& message);

// min_count..max_count finite numbers separated by whitespace.
std::vector<double> mjcf_numbers(const std::string& text, size_t min_count, size_t max_count,
                                 const std::string& where, const std::string& name);
Vec3 mjcf_vec3(const std::string& text, const std::string& where, const std::string& name);

// <compiler angle eulerseq>: how orientations are written.
struct MjcfAngles {
  bool degrees = true;  // MuJoCo's default
  std::string eulerseq = "xyz";
  double to_radians(double angle) const;
  // Reads angle and eulerseq of a <compiler> element (absent attributes keep the values).
  void read_compiler(const pugi::xml_node& compiler, const std::string& where);
};

// The orientation given by one of quat (w x y z), axisangle, euler, xyaxes or zaxis, each
// looked up by `lookup` (the element's own attribute or its default class's); identity when
// none is given, an error when two are.
using MjcfLookup = std::function<std::optional<std::string>(const char* name)>;
Quat mjcf_orientation(const MjcfLookup& lookup, const MjcfAngles& angles, const std::string& where);

// The <default> classes: class name -> element tag -> attributes; nested classes inherit
// their parent's. The top <default> (no class attribute) is class "main".
class MjcfDefaults {
 public:
  MjcfDefaults();
  // One top-level <default> element (and its nested classes).
  void read(const pugi::xml_node& node, const std::string& where);
  bool has(const std::string& cls) const { return classes_.count(cls) > 0; }
  // The element's own attribute, else its class's (MuJoCo's cascade).
  std::optional<std::string> attribute(const pugi::xml_node& node, const std::string& name,
                                       const std::string& cls) const;

 private:
  using AttributeMap = std::map<std::string, std::string>;
  using DefaultClass = std::map<std::string, AttributeMap>;
  void read_class(const pugi::xml_node& node, const std::string& parent, int depth,
                  const std::string& where);
  std::map<std::string, DefaultClass> classes_;
};

}  // namespace motionopt
