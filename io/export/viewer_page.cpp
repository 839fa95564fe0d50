#include "io/export/viewer_page.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "io/export/body_penetration.h"
#include "io/atomic_file.h"
#include "io/export/shaded_mesh.h"
#include "kinematics/forward_kinematics.h"

namespace motionopt {
namespace {

using nlohmann::json;

// Rounded so the page stays small: 1e-5 m and 1e-5 in quaternion components are far
// below what a viewer shows.
double rounded(double v) { return std::round(v * 1e5) / 1e5; }

json mesh_json(const std::vector<Eigen::Vector3d>& vertices,
               const std::vector<Eigen::Vector3i>& triangles) {
  json positions = json::array(), indices = json::array();
  for (const Eigen::Vector3d& v : vertices) {
    for (int c = 0; c < 3; ++c) positions.push_back(rounded(v[c]));
  }
  for (const Eigen::Vector3i& t : triangles) {
    for (int c = 0; c < 3; ++c) indices.push_back(t[c]);
  }
  return json{{"positions", std::move(positions)}, {"indices", std::move(indices)}};
}

std::string default_color(int index) {
  static const char* kColors[] = {"#5a80bf", "#f28c26", "#4db35a", "#a05ab4"};
  return kColors[index % 4];
}

json motion_json(const ViewerInputs& inputs, const ViewerMotion& entry, int index) {
  const Model& model = *inputs.model;
  const std::string what = "viewer: motion '" + entry.label + "'";
  if (entry.motion == nullptr) throw std::invalid_argument(what + ": no motion given");
  const MotionFrames& motion = *entry.motion;
  validate_motion(model, motion, what);
  BodyStates states;
  forward_kinematics(model, motion, states);
  const int frames = motion.num_frames(), bodies = model.num_bodies();
  json pos = json::array(), rot = json::array();
  for (int t = 0; t < frames; ++t) {
    for (int b = 0; b < bodies; ++b) {
      const Vec3& p = states.position(t, b);
      const Quat q = states.rotation(t, b).normalized();
      for (int c = 0; c < 3; ++c) pos.push_back(rounded(p[c]));
      for (int c = 0; c < 4; ++c) rot.push_back(rounded(q.coeffs()[c]));
    }
  }
  json contacts = nullptr;
  if (!motion.contacts.empty()) {
    contacts = json::array();
    for (int t = 0; t < frames; ++t) {
      for (int b = 0; b < bodies; ++b) contacts.push_back(rounded(motion.contacts[t][b]));
    }
  }
  json penetration = nullptr;
  if (inputs.sdf != nullptr) {
    penetration = json::array();
    for (double d : body_penetration_depths(model, states, *inputs.sdf, inputs.sampling)) {
      penetration.push_back(rounded(d));
    }
  }
  return json{{"label", entry.label},
              {"color", entry.color.empty() ? default_color(index) : entry.color},
              {"frames", frames},
              {"fps", motion.fps},
              {"pos", std::move(pos)},
              {"rot", std::move(rot)},
              {"contacts", std::move(contacts)},
              {"penetration", std::move(penetration)}};
}

json loss_json(const LossLog& log) {
  json values = json::array();
  for (const std::vector<double>& series : log.values) {
    json row = json::array();
    for (double v : series) {
      if (std::isfinite(v)) {
        row.push_back(v);
      } else {
        row.push_back(nullptr);
      }
    }
    values.push_back(std::move(row));
  }
  return json{{"terms", log.terms}, {"iterations", log.iterations}, {"values", values}};
}

// Text placed inside <script> must not close it early; "<\/" means "</" in both JSON
// strings and JavaScript strings.
std::string escape_for_script(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '<' && i + 1 < text.size() && text[i + 1] == '/') {
      out += "<\\/";
      ++i;
    } else {
      out += text[i];
    }
  }
  return out;
}

std::string escape_html(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

bool is_file(const std::string& path) {
  std::error_code error;
  return !path.empty() && std::filesystem::is_regular_file(path, error);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read the viewer bundle");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

std::string viewer_data_json(const ViewerInputs& inputs) {
  if (inputs.model == nullptr) throw std::invalid_argument("viewer: no model given");
  if (inputs.motions.empty()) throw std::invalid_argument("viewer: no motion given");
  const Model& model = *inputs.model;
  json names = json::array(), parents = json::array(), meshes = json::array();
  for (const Body& body : model.bodies()) {
    names.push_back(body.name);
    parents.push_back(body.parent);
    const ShadedMesh mesh = body_mesh(body, inputs.segments);
    meshes.push_back(mesh_json(mesh.vertices, mesh.triangles));
  }
  json motions = json::array();
  for (size_t i = 0; i < inputs.motions.size(); ++i) {
    motions.push_back(motion_json(inputs, inputs.motions[i], static_cast<int>(i)));
  }
  json terrain = nullptr;
  if (inputs.terrain != nullptr && !inputs.terrain->mesh.triangles.empty()) {
    terrain = mesh_json(inputs.terrain->mesh.vertices, inputs.terrain->mesh.triangles);
  }
  const json data{{"title", inputs.title},
                  {"fps", inputs.motions[0].motion->fps},
                  {"body_names", std::move(names)},
                  {"body_parents", std::move(parents)},
                  {"body_meshes", std::move(meshes)},
                  {"motions", std::move(motions)},
                  {"contact_threshold", inputs.contact_threshold},
                  {"terrain", std::move(terrain)},
                  {"loss", inputs.loss != nullptr ? loss_json(*inputs.loss) : json(nullptr)}};
  return data.dump();
}

std::string viewer_page_html(const std::string& title, const std::string& data_json,
                             const std::string& bundle_js) {
  std::string html;
  html.reserve(data_json.size() + bundle_js.size() + 1024);
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  html += "<title>" + escape_html(title) + "</title>\n</head>\n<body>\n";
  html += "<div id=\"motionopt-app\"></div>\n";
  html += "<script type=\"application/json\" id=\"motionopt-data\">";
  html += escape_for_script(data_json);
  html += "</script>\n<script>\n";
  html += escape_for_script(bundle_js);
  html += "\n</script>\n</body>\n</html>\n";
  return html;
}

std::string find_viewer_bundle() {
  if (const char* env = std::getenv("MOTIONOPT_VIEWER_BUNDLE"); env != nullptr && *env) {
    return is_file(env) ? std::string(env) : std::string();
  }
#ifdef MOTIONOPT_VIEWER_BUNDLE_BUILT
  if (is_file(MOTIONOPT_VIEWER_BUNDLE_BUILT)) return MOTIONOPT_VIEWER_BUNDLE_BUILT;
#endif
#ifdef MOTIONOPT_VIEWER_SOURCE_DIR
  const std::string in_source = std::string(MOTIONOPT_VIEWER_SOURCE_DIR) + "/dist/viewer.bundle.js";
  if (is_file(in_source)) return in_source;
#endif
  return "";
}

std::string viewer_bundle_missing_message() {
  std::string build_script = "experiments/viewer/build.sh";
#ifdef MOTIONOPT_VIEWER_SOURCE_DIR
  build_script = std::string(MOTIONOPT_VIEWER_SOURCE_DIR) + "/build.sh";
#endif
  return "the viewer bundle (viewer.bundle.js) is missing; build it with: bash " + build_script +
         "  (needs node and npm; or set MOTIONOPT_VIEWER_BUNDLE to a built bundle)";
}

std::string write_viewer_page(const std::string& out_path, const ViewerInputs& inputs) {
  const std::string bundle = find_viewer_bundle();
  if (bundle.empty()) throw std::runtime_error(viewer_bundle_missing_message());
  const std::string html = viewer_page_html(inputs.title, viewer_data_json(inputs), read_text(bundle));
  write_file_atomically(out_path, html);
  return std::filesystem::absolute(out_path).lexically_normal().string();
}

}  // namespace motionopt
