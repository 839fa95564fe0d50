#include "geometry/scene/mjcf_scene.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <pugixml.hpp>
#include <sstream>
#include <stdexcept>

#include "geometry/mesh_io.h"
#include "geometry/scene/png_gray.h"
#include "kinematics/mjcf_attributes.h"

namespace motionopt {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

// Bodies, frames and includes nest; the reader recurses, so a hostile file nested far
// deeper would overflow the stack. Real scenes nest a few levels.
constexpr int kMaxNesting = 1000;
// Includes of includes can multiply (a file including another twice, n levels deep).
constexpr int kMaxIncludes = 1000;
// hfield samples held at most (an elevation list or nrow x ncol without data).
constexpr long long kMaxHeightfieldSamples = 16ll << 20;
// Coordinates and sizes beyond this are refused: each is finite on its own, but poses composed
// down a body tree, or squared in a distance, would overflow to inf (and then NaN).
constexpr double kMaxExtent = 1e9;  // metres

std::string in_quotes(const std::string& s) { return "'" + s + "'"; }

std::string read_text_file(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error("cannot open");
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

// The rotation taking z to `d` by the least angle (MuJoCo's fromto frames); half a turn
// about x when d points down.
Quaterniond z_to(const Vector3d& d) {
  const Vector3d u = d.normalized();
  if (u.z() < -1.0 + 1e-12) return Quaterniond(0.0, 1.0, 0.0, 0.0);
  return Quaterniond::FromTwoVectors(Vector3d::UnitZ(), u).normalized();
}

struct Frame {
  Vector3d pos = Vector3d::Zero();
  Quaterniond rot = Quaterniond::Identity();
  Frame then(const Vector3d& p, const Quaterniond& q) const {
    return {pos + rot * p, (rot * q).normalized()};
  }
};

class SceneReader {
 public:
  SceneReader(std::string source, std::string base_dir, SceneOptions options)
      : base_dir_(std::move(base_dir)), options_(options) {
    inclusions_.push_back({std::move(source), -1});
  }

  Scene read(const std::string& xml) {
    scene_.source = inclusions_[0].path;
    load(doc_, xml, inclusions_[0].path);
    pugi::xml_node mujoco = doc_.child("mujoco");
    if (!mujoco)
      throw std::runtime_error(inclusions_[0].path + ": expected a <mujoco> root element");
    expand_includes(mujoco, 0);
    for (const pugi::xml_node& c : mujoco.children("compiler")) read_compiler(c);
    for (const pugi::xml_node& d : mujoco.children("default")) defaults_.read(d, file_of(d));
    for (const pugi::xml_node& child : mujoco.children()) {
      if (child.type() != pugi::node_element) continue;
      const std::string tag = child.name();
      if (tag == "asset") {
        read_assets(child);
      } else if (tag == "worldbody") {
        walk(child, Frame(), "main", true, "worldbody", 0);
      } else if (tag != "compiler" && tag != "default") {
        ignore(tag);
      }
    }
    summarize();
    return std::move(scene_);
  }

 private:
  struct Inclusion {
    std::string path;
    int parent;  // the inclusion holding its <include>; -1 for the main file
  };
  struct MeshAsset {
    pugi::xml_node node;
    std::shared_ptr<const TriangleMesh> mesh;  // loaded on first use
  };
  struct HeightfieldAsset {
    pugi::xml_node node;
    std::shared_ptr<const SolidHeightfield> data;  // read on first use
    Eigen::Vector4d size = Eigen::Vector4d::Zero();
  };

  // ---- files ------------------------------------------------------------------------------

  // Parses `text`; stray closing </mujoco> tags after the root are dropped, as MuJoCo does.
  void load(pugi::xml_document& doc, std::string text, const std::string& path) {
    pugi::xml_parse_result result = doc.load_buffer(text.data(), text.size());
    int stray = 0;
    while (!result && result.status == pugi::status_end_element_mismatch) {
      const size_t end = text.find_last_not_of(" \t\r\n");
      static const std::string kClose = "</mujoco>";
      if (end == std::string::npos || end + 1 < kClose.size() ||
          text.compare(end + 1 - kClose.size(), kClose.size(), kClose) != 0)
        break;
      text.erase(end + 1 - kClose.size());
      ++stray;
      result = doc.load_buffer(text.data(), text.size());
    }
    if (!result)
      throw std::runtime_error(path + ": XML parse error at offset " +
                               std::to_string(result.offset) + ": " + result.description());
    if (stray > 0) ignored_["stray </mujoco>"] += stray;
  }

  std::string resolve(const std::string& file) const {
    std::filesystem::path p(file);
    if (p.is_relative()) p = std::filesystem::path(base_dir_) / p;
    return p.lexically_normal().string();
  }

  std::string resolve_asset(const std::string& file) const {
    std::filesystem::path p(file);
    if (p.is_relative()) p = std::filesystem::path(meshdir_.empty() ? assetdir_ : meshdir_) / p;
    return resolve(p.string());
  }

  int inclusion_of(pugi::xml_node node) const {
    for (; node; node = node.parent()) {
      const auto it = origin_.find(node.internal_object());
      if (it != origin_.end()) return it->second;
    }
    return 0;
  }
  const std::string& file_of(const pugi::xml_node& node) const {
    return inclusions_[inclusion_of(node)].path;
  }
  // An empty `attribute`: the element as a whole is at fault.
  [[noreturn]] void fail(const pugi::xml_node& node, const std::string& element,
                         const std::string& attribute, const std::string& message) const {
    if (attribute.empty())
      throw std::runtime_error(file_of(node) + ": " + element + ": " + message);
    mjcf_fail(file_of(node) + ": " + element, attribute, message);
  }

  void expand_includes(pugi::xml_node node, int depth) {
    if (depth > kMaxNesting)
      fail(node, "<" + std::string(node.name()) + ">", "", "elements nested too deep");
    for (pugi::xml_node child = node.first_child(); child;) {
      if (child.type() != pugi::node_element || std::string(child.name()) != "include") {
        expand_includes(child, depth + 1);
        child = child.next_sibling();
        continue;
      }
      const std::string file = child.attribute("file").as_string();
      if (file.empty()) fail(child, "<include>", "file", "missing");
      const std::string path = resolve(file);
      const int parent = inclusion_of(child);
      for (int i = parent; i >= 0; i = inclusions_[i].parent)
        if (inclusions_[i].path == path)
          fail(child, "<include>", "file", in_quotes(path) + " includes itself");
      if (static_cast<int>(inclusions_.size()) > kMaxIncludes)
        fail(child, "<include>", "file", "more than " + std::to_string(kMaxIncludes) + " includes");
      std::string text;
      try {
        text = read_text_file(path);
      } catch (const std::exception&) {
        fail(child, "<include>", "file", "cannot open " + in_quotes(path));
      }
      const int index = static_cast<int>(inclusions_.size());
      inclusions_.push_back({path, parent});
      scene_.files.push_back(path);
      pugi::xml_document included;
      load(included, text, path);
      const pugi::xml_node root = included.document_element();
      if (!root) throw std::runtime_error(path + ": expected a root element (an included file)");
      pugi::xml_node first;
      for (const pugi::xml_node& c : root.children()) {
        const pugi::xml_node copy = node.insert_copy_before(c, child);
        origin_[copy.internal_object()] = index;
        if (!first) first = copy;
      }
      const pugi::xml_node next = child.next_sibling();
      node.remove_child(child);
      child = first ? first : next;  // expand what came in, includes inside it too
    }
  }

  // ---- attributes -------------------------------------------------------------------------

  std::optional<std::string> attr(const pugi::xml_node& node, const char* name,
                                  const std::string& cls) const {
    return defaults_.attribute(node, name, cls);
  }

  std::vector<double> numbers(const pugi::xml_node& node, const std::string& element,
                              const std::string& text, size_t min_count, size_t max_count,
                              const std::string& name) const {
    return mjcf_numbers(text, min_count, max_count, file_of(node) + ": " + element, name);
  }

  int integer(const pugi::xml_node& node, const std::string& element, const std::string& text,
              const std::string& name) const {
    const double v = numbers(node, element, text, 1, 1, name)[0];
    if (v != std::floor(v) || std::abs(v) > 1e9)
      fail(node, element, name, "expected an integer, got " + in_quotes(text));
    return static_cast<int>(v);
  }

  Quaterniond orientation(const pugi::xml_node& node, const std::string& cls,
                          const std::string& element) const {
    return mjcf_orientation([&](const char* name) { return attr(node, name, cls); }, angles_,
                            file_of(node) + ": " + element);
  }

  std::string element_class(const pugi::xml_node& node, const std::string& inherited,
                            const std::string& element) const {
    std::string cls = inherited;
    if (const pugi::xml_attribute a = node.attribute("class")) cls = a.value();
    if (!defaults_.has(cls))
      fail(node, element, "class", "unknown default class " + in_quotes(cls));
    return cls;
  }

  // ---- sections ---------------------------------------------------------------------------

  void read_compiler(const pugi::xml_node& node) {
    angles_.read_compiler(node, file_of(node) + ": <compiler>");
    if (const pugi::xml_attribute a = node.attribute("meshdir")) meshdir_ = a.value();
    if (const pugi::xml_attribute a = node.attribute("assetdir")) assetdir_ = a.value();
    if (const pugi::xml_attribute a = node.attribute("coordinate"))
      if (std::string(a.value()) != "local")
        fail(node, "<compiler>", "coordinate",
             "only 'local' coordinates are supported, got " + in_quotes(a.value()));
  }

  void read_assets(const pugi::xml_node& asset) {
    for (const pugi::xml_node& node : asset.children()) {
      if (node.type() != pugi::node_element) continue;
      const std::string tag = node.name();
      if (tag != "mesh" && tag != "hfield") {
        ignore(tag);
        continue;
      }
      std::string name = node.attribute("name").as_string();
      if (name.empty())
        name = std::filesystem::path(node.attribute("file").as_string()).stem().string();
      const std::string element = tag + " asset " + in_quotes(name);
      if (name.empty()) fail(node, element, "name", "missing (and no file to name it after)");
      if (tag == "mesh") {
        if (!meshes_.emplace(name, MeshAsset{node, nullptr}).second)
          fail(node, element, "name", "a second mesh of this name");
      } else if (!heightfields_.emplace(name, HeightfieldAsset{node, nullptr}).second) {
        fail(node, element, "name", "a second hfield of this name");
      }
    }
  }

  std::shared_ptr<const TriangleMesh> mesh_of(const std::string& name) {
    MeshAsset& asset = meshes_.at(name);
    if (asset.mesh) return asset.mesh;
    const pugi::xml_node& node = asset.node;
    const std::string element = "mesh asset " + in_quotes(name);
    const std::string cls = element_class(node, "main", element);
    const std::optional<std::string> file = attr(node, "file", cls);
    if (!file || file->empty())
      fail(node, element, "file",
           "missing (meshes given by vertex and face lists are not supported)");
    for (const char* unsupported : {"refpos", "refquat"})
      if (attr(node, unsupported, cls))
        fail(node, element, unsupported, "mesh reference frames are not supported");
    const std::string path = resolve_asset(*file);
    if (!std::filesystem::is_regular_file(path))
      fail(node, element, "file", "mesh file not found: " + in_quotes(path));
    Vector3d scale = Vector3d::Ones();
    if (const std::optional<std::string> s = attr(node, "scale", cls))
      scale = mjcf_vec3(*s, file_of(node) + ": " + element, "scale");
    if (scale.cwiseAbs().minCoeff() == 0.0)
      fail(node, element, "scale",
           "expected non-zero scales, got " + in_quotes(*attr(node, "scale", cls)));
    TriangleMesh mesh;
    try {
      mesh = load_mesh(path);
    } catch (const std::exception& e) {
      fail(node, element, "file", e.what());
    }
    for (Vector3d& v : mesh.vertices) v = v.cwiseProduct(scale);
    if (scale.prod() < 0.0)  // a mirror: keep the faces outward
      for (Eigen::Vector3i& t : mesh.triangles) std::swap(t[1], t[2]);
    mesh.source = path;
    scene_.files.push_back(path);
    asset.mesh = std::make_shared<const TriangleMesh>(std::move(mesh));
    return asset.mesh;
  }

  HeightfieldAsset& heightfield_of(const std::string& name) {
    HeightfieldAsset& asset = heightfields_.at(name);
    if (asset.data) return asset;
    const pugi::xml_node& node = asset.node;
    const std::string element = "hfield asset " + in_quotes(name);
    const std::string cls = element_class(node, "main", element);
    const std::optional<std::string> size_text = attr(node, "size", cls);
    if (!size_text) fail(node, element, "size", "missing (rx ry top base)");
    const std::vector<double> size = numbers(node, element, *size_text, 4, 4, "size");
    for (double s : size)
      if (!(s > 0.0))
        fail(node, element, "size",
             "expected 4 positive numbers (rx ry top base), got " + in_quotes(*size_text));
    asset.size = Eigen::Vector4d(size[0], size[1], size[2], size[3]);
    auto count = [&](const char* key) {
      const std::optional<std::string> t = attr(node, key, cls);
      return t ? integer(node, element, *t, key) : 0;
    };
    const int nrow = count("nrow"), ncol = count("ncol");
    if (nrow < 0 || ncol < 0) fail(node, element, nrow < 0 ? "nrow" : "ncol", "expected >= 0");
    SolidHeightfield hf;
    std::vector<double> raw;
    if (const std::optional<std::string> file = attr(node, "file", cls)) {
      const std::string path = resolve_asset(*file);
      if (!std::filesystem::is_regular_file(path))
        fail(node, element, "file", "PNG file not found: " + in_quotes(path));
      const std::string ext = std::filesystem::path(path).extension().string();
      if (ext != ".png" && ext != ".PNG")
        fail(node, element, "file", "expected a .png file, got " + in_quotes(path));
      GrayImage image;
      try {
        image = read_gray_png(path);
      } catch (const std::exception& e) {
        fail(node, element, "file", e.what());
      }
      if ((nrow != 0 || ncol != 0) && (nrow != image.height || ncol != image.width))
        fail(node, element, nrow != image.height ? "nrow" : "ncol",
             "nrow " + std::to_string(nrow) + " x ncol " + std::to_string(ncol) +
                 " disagree with the PNG's " + std::to_string(image.height) + " rows x " +
                 std::to_string(image.width) + " columns");
      hf.nrow = image.height;
      hf.ncol = image.width;
      raw.resize(image.pixels.size());
      // MuJoCo: the image's top row is the field's last row (largest y).
      for (int r = 0; r < hf.nrow; ++r)
        for (int c = 0; c < hf.ncol; ++c)
          raw[static_cast<size_t>(hf.nrow - 1 - r) * hf.ncol + c] =
              image.pixels[static_cast<size_t>(r) * hf.ncol + c];
      scene_.files.push_back(path);
    } else {
      if (nrow == 0 || ncol == 0)
        fail(node, element, "file", "missing (give a PNG file, or nrow and ncol)");
      if (static_cast<long long>(nrow) * ncol > kMaxHeightfieldSamples)
        fail(node, element, "nrow", "more than 16 M samples");
      hf.nrow = nrow;
      hf.ncol = ncol;
      if (const std::optional<std::string> e = attr(node, "elevation", cls)) {
        const size_t n = static_cast<size_t>(nrow) * ncol;
        raw = numbers(node, element, *e, 0, n + 1, "elevation");
        if (raw.size() != n)
          fail(node, element, "elevation",
               "expected nrow x ncol = " + std::to_string(n) + " numbers, got " +
                   std::to_string(raw.size()));
      } else {
        raw.assign(static_cast<size_t>(nrow) * ncol, 0.0);
      }
    }
    if (hf.nrow < 2 || hf.ncol < 2)
      fail(node, element, "nrow",
           "expected at least 2 x 2 samples, got " + std::to_string(hf.nrow) + " x " +
               std::to_string(hf.ncol));
    const auto [lo, hi] = std::minmax_element(raw.begin(), raw.end());
    const double low = *lo, range = *hi - *lo;
    hf.elevation.resize(raw.size());
    for (size_t i = 0; i < raw.size(); ++i)
      hf.elevation[i] = range > 0.0 ? (raw[i] - low) / range : 0.0;
    asset.data = std::make_shared<const SolidHeightfield>(std::move(hf));
    return asset;
  }

  // ---- bodies and geoms -------------------------------------------------------------------

  void walk(const pugi::xml_node& parent, const Frame& frame, const std::string& childclass,
            bool is_static, const std::string& owner, int depth) {
    if (depth > kMaxNesting)
      fail(parent, owner, "", "bodies nested deeper than " + std::to_string(kMaxNesting));
    for (const pugi::xml_node& node : parent.children()) {
      if (node.type() != pugi::node_element) continue;
      const std::string tag = node.name();
      if (tag == "geom") {
        if (is_static) {
          add_geom(node, frame, childclass, owner);
        } else {
          ++jointed_geoms_;
        }
      } else if (tag == "body" || tag == "frame") {
        const std::string name = node.attribute("name").as_string();
        const std::string element = tag + " " + in_quotes(name);
        std::string cls = childclass;
        if (const pugi::xml_attribute a = node.attribute("childclass")) {
          cls = a.value();
          if (!defaults_.has(cls))
            fail(node, element, "childclass", "unknown default class " + in_quotes(cls));
        }
        Vector3d pos = Vector3d::Zero();
        if (const pugi::xml_attribute a = node.attribute("pos"))
          pos = mjcf_vec3(a.value(), file_of(node) + ": " + element, "pos");
        // Body and frame poses are not defaultable in MJCF: their own attributes only.
        const Quaterniond rot = orientation(node, "", element);
        bool jointed = false;
        if (tag == "body")
          for (const pugi::xml_node& c : node.children())
            jointed =
                jointed || std::string(c.name()) == "joint" || std::string(c.name()) == "freejoint";
        if (is_static && jointed) ++jointed_bodies_;
        walk(node, frame.then(pos, rot), cls, is_static && !jointed, element, depth + 1);
      } else if (tag == "joint" || tag == "freejoint") {
        if (owner == "worldbody") fail(node, "<worldbody>", "", "joints must belong to a body");
      } else {
        ignore(tag);
      }
    }
  }

  void add_geom(const pugi::xml_node& node, const Frame& frame, const std::string& childclass,
                const std::string& owner) {
    ++geom_count_;
    const std::string name = node.attribute("name").as_string();
    const std::string element =
        owner + ": geom " + (name.empty() ? "#" + std::to_string(geom_count_) : in_quotes(name));
    const std::string cls = element_class(node, childclass, element);
    auto flag = [&](const char* key) {
      const std::optional<std::string> t = attr(node, key, cls);
      return t ? integer(node, element, *t, key) : 1;
    };
    if (flag("contype") == 0 && flag("conaffinity") == 0 && !options_.include_visual_geoms) {
      ++visual_geoms_;
      return;
    }
    const std::string type = attr(node, "type", cls).value_or("sphere");  // MuJoCo's default
    Solid solid;
    solid.name = file_of(node) + ": " + element;
    static const std::map<std::string, SolidType> kTypes = {
        {"plane", SolidType::kPlane},       {"box", SolidType::kBox},
        {"sphere", SolidType::kSphere},     {"capsule", SolidType::kCapsule},
        {"cylinder", SolidType::kCylinder}, {"ellipsoid", SolidType::kEllipsoid},
        {"mesh", SolidType::kMesh},         {"hfield", SolidType::kHeightfield}};
    const auto t = kTypes.find(type);
    if (t == kTypes.end())
      fail(node, element, "type",
           "unsupported geom type " + in_quotes(type) +
               "; expected plane, box, sphere, capsule, cylinder, ellipsoid, mesh or hfield");
    solid.type = t->second;
    if (solid.type != SolidType::kMesh && attr(node, "mesh", cls))
      fail(node, element, "mesh",
           "a " + type +
               " geom naming a mesh is fitted to it by MuJoCo; fitting is not "
               "supported (use type=\"mesh\")");

    const std::optional<std::string> size_text = attr(node, "size", cls);
    std::vector<double> size =
        size_text ? numbers(node, element, *size_text, 0, 3, "size") : std::vector<double>();
    size.resize(3, 0.0);
    auto require_positive = [&](int count, const char* what) {
      for (int i = 0; i < count; ++i)
        if (!(size[i] > 0.0))
          fail(node, element, "size",
               "a " + type + " needs " + what + " > 0, got " + in_quotes(size_text.value_or("")));
    };
    const std::optional<std::string> fromto = attr(node, "fromto", cls);
    Vector3d pos = Vector3d::Zero();
    Quaterniond rot = Quaterniond::Identity();
    if (fromto) {
      if (solid.type != SolidType::kCapsule && solid.type != SolidType::kCylinder &&
          solid.type != SolidType::kBox && solid.type != SolidType::kEllipsoid)
        fail(node, element, "fromto",
             "only capsule, cylinder, box and ellipsoid geoms take fromto, this one is a " + type);
      const std::vector<double> v = numbers(node, element, *fromto, 6, 6, "fromto");
      const Vector3d a(v[0], v[1], v[2]), b(v[3], v[4], v[5]);
      if ((b - a).norm() < 1e-12) fail(node, element, "fromto", "the two end points coincide");
      pos = 0.5 * (a + b);
      rot = z_to(b - a);
      const bool round = solid.type == SolidType::kCapsule || solid.type == SolidType::kCylinder;
      size[round ? 1 : 2] = 0.5 * (b - a).norm();
      // A box or ellipsoid along fromto has the first size across in both x and y, as in
      // MuJoCo (a second size is ignored there too).
      if (!round) size[1] = size[0];
    } else {
      if (const std::optional<std::string> p = attr(node, "pos", cls))
        pos = mjcf_vec3(*p, file_of(node) + ": " + element, "pos");
      rot = orientation(node, cls, element);
    }
    switch (solid.type) {
      case SolidType::kPlane:
        if (size[0] < 0.0 || size[1] < 0.0)
          fail(node, element, "size", "expected plane sizes >= 0, got " + in_quotes(*size_text));
        break;
      case SolidType::kSphere:
        require_positive(1, "a radius");
        break;
      case SolidType::kCapsule:
      case SolidType::kCylinder:
        require_positive(2, "a radius and a half length");
        break;
      case SolidType::kBox:
      case SolidType::kEllipsoid:
        require_positive(3, "three sizes");
        break;
      case SolidType::kMesh: {
        const std::optional<std::string> mesh = attr(node, "mesh", cls);
        if (!mesh) fail(node, element, "mesh", "missing (a mesh geom names an <asset> mesh)");
        if (!meshes_.count(*mesh))
          fail(node, element, "mesh", "no <asset> mesh named " + in_quotes(*mesh));
        solid.mesh = mesh_of(*mesh);
        break;
      }
      case SolidType::kHeightfield: {
        const std::optional<std::string> hfield = attr(node, "hfield", cls);
        if (!hfield)
          fail(node, element, "hfield", "missing (an hfield geom names an <asset> hfield)");
        if (!heightfields_.count(*hfield))
          fail(node, element, "hfield", "no <asset> hfield named " + in_quotes(*hfield));
        const HeightfieldAsset& asset = heightfield_of(*hfield);
        solid.heightfield = asset.data;
        solid.size = asset.size;
        break;
      }
    }
    if (solid.type != SolidType::kHeightfield)
      solid.size = Eigen::Vector4d(size[0], size[1], size[2], 0.0);
    const Frame world = frame.then(pos, rot);
    if (!(world.pos.cwiseAbs().maxCoeff() <= kMaxExtent))
      fail(node, element, fromto ? "fromto" : "pos",
           "the geom's position in the world (its bodies' and its own) is beyond 1e9 m");
    if (!(solid.size.cwiseAbs().maxCoeff() <= kMaxExtent))
      fail(node, element, fromto ? "fromto" : "size", "sizes beyond 1e9 m");
    solid.pos = world.pos;
    solid.rot = world.rot;
    scene_.solids.push_back(std::move(solid));
  }

  void ignore(const std::string& tag) { ++ignored_["<" + tag + ">"]; }

  void summarize() {
    std::vector<std::string> parts;
    if (jointed_geoms_ > 0 || jointed_bodies_ > 0)
      parts.push_back(std::to_string(jointed_geoms_) + " geoms of " +
                      std::to_string(jointed_bodies_) + " jointed bodies (and their children)");
    if (visual_geoms_ > 0)
      parts.push_back(std::to_string(visual_geoms_) +
                      " visual-only geoms (contype = conaffinity = 0)");
    for (const auto& [what, n] : ignored_) parts.push_back(what + " x" + std::to_string(n));
    if (parts.empty()) return;
    scene_.ignored = "ignored ";
    for (size_t i = 0; i < parts.size(); ++i) scene_.ignored += (i ? ", " : "") + parts[i];
  }

  std::string base_dir_;
  SceneOptions options_;
  pugi::xml_document doc_;
  std::vector<Inclusion> inclusions_;
  std::map<const void*, int> origin_;  // first node of each included element -> inclusion
  MjcfAngles angles_;
  MjcfDefaults defaults_;
  std::string meshdir_, assetdir_;
  std::map<std::string, MeshAsset> meshes_;
  std::map<std::string, HeightfieldAsset> heightfields_;
  std::map<std::string, int> ignored_;
  int geom_count_ = 0, jointed_geoms_ = 0, jointed_bodies_ = 0, visual_geoms_ = 0;
  Scene scene_;
};

}  // namespace

Scene parse_mjcf_scene(const std::string& xml, const std::string& source,
                       const std::string& base_dir, const SceneOptions& options) {
  return SceneReader(source, base_dir, options).read(xml);
}

Scene read_mjcf_scene(const std::string& path, const SceneOptions& options) {
  std::string text;
  try {
    text = read_text_file(path);
  } catch (const std::exception&) {
    throw std::runtime_error(path + ": cannot open the MJCF file");
  }
  Scene scene =
      parse_mjcf_scene(text, path, std::filesystem::path(path).parent_path().string(), options);
  scene.files.insert(scene.files.begin(), path);
  return scene;
}

}  // namespace motionopt
