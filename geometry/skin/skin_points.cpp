#include "geometry/skin/skin_points.h"

#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>

#include "kinematics/forward_kinematics.h"
#include "kinematics/motion.h"

namespace motionopt {
namespace {

struct SkinVertex {
  Eigen::Vector3d position;
  std::array<int, 4> joints{};  // indices into the skin's joint list
  std::array<double, 4> weights{};
};

struct SkinSoup {
  std::vector<SkinVertex> vertices;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<std::string> joint_names;
};

class AccessorReader {
 public:
  AccessorReader(const tinygltf::Model& gltf, int index, const std::string& file,
                 const std::string& what)
      : file_(file), what_(what) {
    if (index < 0 || index >= static_cast<int>(gltf.accessors.size())) fail("no accessor");
    accessor_ = &gltf.accessors[index];
    if (accessor_->bufferView < 0 ||
        accessor_->bufferView >= static_cast<int>(gltf.bufferViews.size()))
      fail("accessor without a buffer view (sparse accessors are not supported)");
    const tinygltf::BufferView& view = gltf.bufferViews[accessor_->bufferView];
    if (view.buffer < 0 || view.buffer >= static_cast<int>(gltf.buffers.size())) fail("no buffer");
    const std::vector<unsigned char>& data = gltf.buffers[view.buffer].data;
    components_ = tinygltf::GetNumComponentsInType(accessor_->type);
    component_bytes_ = tinygltf::GetComponentSizeInBytes(accessor_->componentType);
    if (components_ <= 0 || component_bytes_ <= 0) fail("unknown accessor type");
    const size_t element = static_cast<size_t>(components_) * component_bytes_;
    stride_ = view.byteStride > 0 ? view.byteStride : element;
    const size_t begin = view.byteOffset + accessor_->byteOffset;
    const size_t need =
        accessor_->count == 0 ? 0 : begin + stride_ * (accessor_->count - 1) + element;
    if (need > data.size() || view.byteOffset + view.byteLength > data.size())
      fail("accessor runs past its buffer");
    base_ = data.data() + begin;
  }
  size_t count() const { return accessor_->count; }
  int components() const { return components_; }
  double value(size_t i, int c) const {
    const unsigned char* p = base_ + stride_ * i + static_cast<size_t>(c) * component_bytes_;
    switch (accessor_->componentType) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: {
        float f;
        std::memcpy(&f, p, 4);
        return f;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return accessor_->normalized ? p[0] / 255.0 : p[0];
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t v;
        std::memcpy(&v, p, 2);
        return accessor_->normalized ? v / 65535.0 : v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
        uint32_t v;
        std::memcpy(&v, p, 4);
        return v;
      }
      default:
        fail("unsupported component type");
    }
  }

 private:
  [[noreturn]] void fail(const std::string& message) const {
    throw std::runtime_error(file_ + ": " + what_ + ": " + message);
  }
  const tinygltf::Accessor* accessor_ = nullptr;
  const unsigned char* base_ = nullptr;
  size_t stride_ = 0;
  int components_ = 0, component_bytes_ = 0;
  std::string file_, what_;
};

SkinSoup read_skin(const std::string& file, bool y_up) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model gltf;
  std::string error, warning;
  const bool binary = file.size() >= 4 && (file.compare(file.size() - 4, 4, ".glb") == 0 ||
                                           file.compare(file.size() - 4, 4, ".GLB") == 0);
  const bool ok = binary ? loader.LoadBinaryFromFile(&gltf, &error, &warning, file)
                         : loader.LoadASCIIFromFile(&gltf, &error, &warning, file);
  if (!ok) throw std::runtime_error(file + ": cannot read the glTF skin: " + error);
  if (gltf.skins.empty()) throw std::runtime_error(file + ": no skin in the glTF file");
  SkinSoup soup;
  for (int j : gltf.skins[0].joints) {
    if (j < 0 || j >= static_cast<int>(gltf.nodes.size()))
      throw std::runtime_error(file + ": skin joint " + std::to_string(j) + " names no node");
    soup.joint_names.push_back(gltf.nodes[j].name);
  }
  for (const tinygltf::Node& node : gltf.nodes) {
    if (node.skin != 0 || node.mesh < 0 || node.mesh >= static_cast<int>(gltf.meshes.size()))
      continue;
    const tinygltf::Mesh& mesh = gltf.meshes[node.mesh];
    for (size_t k = 0; k < mesh.primitives.size(); ++k) {
      const tinygltf::Primitive& prim = mesh.primitives[k];
      if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) continue;
      const std::string what = "mesh '" + mesh.name + "' primitive " + std::to_string(k);
      auto attribute = [&](const char* name) {
        const auto it = prim.attributes.find(name);
        if (it == prim.attributes.end())
          throw std::runtime_error(file + ": " + what + ": no " + name +
                                   " (a skinned mesh needs "
                                   "POSITION, JOINTS_0 and WEIGHTS_0)");
        return AccessorReader(gltf, it->second, file, what + " " + name);
      };
      const AccessorReader positions = attribute("POSITION");
      const AccessorReader joints = attribute("JOINTS_0");
      const AccessorReader weights = attribute("WEIGHTS_0");
      if (joints.count() != positions.count() || weights.count() != positions.count() ||
          positions.components() != 3 || joints.components() != 4 || weights.components() != 4)
        throw std::runtime_error(file + ": " + what +
                                 ": POSITION, JOINTS_0 and WEIGHTS_0 differ "
                                 "in count or are not vec3, vec4, vec4");
      const int first = static_cast<int>(soup.vertices.size());
      for (size_t i = 0; i < positions.count(); ++i) {
        SkinVertex v;
        const Eigen::Vector3d p(positions.value(i, 0), positions.value(i, 1),
                                positions.value(i, 2));
        if (!p.allFinite())
          throw std::runtime_error(file + ": " + what + ": vertex " + std::to_string(i) +
                                   " has a coordinate that is not a finite number");
        v.position = y_up ? Eigen::Vector3d(p.x(), -p.z(), p.y()) : p;
        for (int c = 0; c < 4; ++c) {
          v.joints[c] = static_cast<int>(joints.value(i, c));
          v.weights[c] = weights.value(i, c);
          if (v.weights[c] > 0.0 &&
              (v.joints[c] < 0 || v.joints[c] >= static_cast<int>(soup.joint_names.size())))
            throw std::runtime_error(file + ": " + what + ": vertex " + std::to_string(i) +
                                     " is weighted to joint " + std::to_string(v.joints[c]) +
                                     " of a skin with " + std::to_string(soup.joint_names.size()));
        }
        soup.vertices.push_back(v);
      }
      const int n = static_cast<int>(positions.count());
      std::vector<int> index;
      if (prim.indices >= 0) {
        const AccessorReader indices(gltf, prim.indices, file, what + " indices");
        for (size_t i = 0; i < indices.count(); ++i)
          index.push_back(static_cast<int>(indices.value(i, 0)));
      } else {
        for (int i = 0; i < n; ++i) index.push_back(i);
      }
      for (size_t i = 0; i + 2 < index.size(); i += 3) {
        for (int c = 0; c < 3; ++c)
          if (index[i + c] < 0 || index[i + c] >= n)
            throw std::runtime_error(file + ": " + what + ": index " +
                                     std::to_string(index[i + c]) + " names no vertex");
        soup.triangles.emplace_back(first + index[i], first + index[i + 1], first + index[i + 2]);
      }
    }
  }
  if (soup.triangles.empty())
    throw std::runtime_error(file +
                             ": no skinned triangle mesh (no node uses skin 0 with triangles)");
  return soup;
}

}  // namespace

std::vector<std::vector<Eigen::Vector3d>> sample_skin_points(const Model& model,
                                                             const SkinSamplingOptions& o) {
  const SkinSoup soup = read_skin(o.file, o.y_up);
  // Skin joint -> body, checked for every joint that carries weight.
  std::vector<int> joint_body(soup.joint_names.size(), -1);
  std::vector<int> weighted(soup.joint_names.size(), 0);
  for (const SkinVertex& v : soup.vertices)
    for (int c = 0; c < 4; ++c)
      if (v.weights[c] > 0.0) ++weighted[v.joints[c]];
  for (size_t j = 0; j < soup.joint_names.size(); ++j) {
    const std::string& name = soup.joint_names[j];
    const auto mapped = o.joint_to_body.find(name);
    const std::string body = mapped == o.joint_to_body.end() ? name : mapped->second;
    joint_body[j] = model.body_index(body);
    if (joint_body[j] < 0 && weighted[j] > 0)
      throw std::runtime_error(
          o.file + ": skin joint '" + name + "' (weighting " + std::to_string(weighted[j]) +
          " vertices) matches no body of " +
          (model.source_file().empty() ? model.name() : model.source_file()) +
          (mapped == o.joint_to_body.end()
               ? "; map it to one with char_point_samples.skin_body_map"
               : " (skin_body_map maps it to '" + body + "', which is not a body)"));
  }
  // Body frames at the MJCF zero pose (the bind pose).
  BodyStates zero;
  forward_kinematics(model, MotionParams::zeros(1, model.num_dofs()), zero);

  std::vector<double> cumulative;
  double total = 0.0;
  for (const Eigen::Vector3i& t : soup.triangles) {
    const Eigen::Vector3d& a = soup.vertices[t[0]].position;
    total +=
        0.5 * (soup.vertices[t[1]].position - a).cross(soup.vertices[t[2]].position - a).norm();
    cumulative.push_back(total);
  }
  if (!(total > 0.0)) throw std::runtime_error(o.file + ": the skin has no surface area");
  const double wanted = o.points_per_m2 > 0.0 ? std::round(total * o.points_per_m2) : o.num_points;
  if (wanted > 1e7)
    throw std::runtime_error(o.file + ": " + std::to_string(wanted) +
                             " skin points asked for "
                             "(more than 10 million)");
  const int count = std::max(1, static_cast<int>(wanted));

  std::vector<std::vector<Eigen::Vector3d>> points(model.num_bodies());
  std::mt19937_64 rng(o.seed ^ 0x5EED5C1Bull);
  auto uniform01 = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  for (int k = 0; k < count; ++k) {
    const double pick = uniform01() * total;
    const size_t f = std::min<size_t>(
        std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin(),
        cumulative.size() - 1);
    const Eigen::Vector3i& t = soup.triangles[f];
    const double r1 = std::sqrt(uniform01()), r2 = uniform01();
    const double bary[3] = {1.0 - r1, r1 * (1.0 - r2), r1 * r2};
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    std::vector<std::pair<int, double>> joint_weight;
    for (int c = 0; c < 3; ++c) {
      const SkinVertex& v = soup.vertices[t[c]];
      p += bary[c] * v.position;
      for (int s = 0; s < 4; ++s) {
        if (v.weights[s] <= 0.0) continue;
        auto it = std::find_if(joint_weight.begin(), joint_weight.end(),
                               [&](const auto& jw) { return jw.first == v.joints[s]; });
        if (it == joint_weight.end()) {
          joint_weight.emplace_back(v.joints[s], bary[c] * v.weights[s]);
        } else {
          it->second += bary[c] * v.weights[s];
        }
      }
    }
    if (joint_weight.empty()) continue;  // an unweighted triangle follows no body
    // Dominant joint; ties go to the lower joint index, so the result does not depend on order.
    std::sort(joint_weight.begin(), joint_weight.end());
    const auto best =
        std::max_element(joint_weight.begin(), joint_weight.end(),
                         [](const auto& a, const auto& b) { return a.second < b.second; });
    const int b = joint_body[best->first];
    points[b].push_back(zero.rotation(0, b).conjugate() * (p - zero.position(0, b)));
  }
  return points;
}

}  // namespace motionopt
