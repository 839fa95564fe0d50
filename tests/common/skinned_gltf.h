// A skinned glTF (.gltf, embedded buffer) written by our own code for tests: boxes whose
// vertices are all weighted 1 to one skin joint (rigid limbs). Positions are given z-up and
// written y-up, as glTF is.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace motionopt::testing {

struct Box {
  Eigen::Vector3d centre, half;
  int joint;  // skin joint, weight 1 on every vertex (rigid limbs)
};

// Box corners and triangles (z-up bind pose = the model's zero pose).
inline void box_mesh(const Box& box, std::vector<Eigen::Vector3d>& v,
                     std::vector<Eigen::Vector3i>& t) {
  const int base = static_cast<int>(v.size());
  for (int i = 0; i < 8; ++i)
    v.push_back(box.centre + Eigen::Vector3d((i & 1 ? 1 : -1) * box.half.x(),
                                             (i & 2 ? 1 : -1) * box.half.y(),
                                             (i & 4 ? 1 : -1) * box.half.z()));
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    t.emplace_back(base + q[0], base + q[1], base + q[2]);
    t.emplace_back(base + q[0], base + q[2], base + q[3]);
  }
}

inline std::string base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t n = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) n |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) n |= static_cast<unsigned char>(bytes[i + 2]);
    out += k[(n >> 18) & 63];
    out += k[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? k[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? k[n & 63] : '=';
  }
  return out;
}

// A skinned glTF (y-up, as glTF is), written by our own code: one mesh of the boxes, each
// vertex weighted 1 to its box's joint.
// `binary`: a .glb container (JSON chunk, then the buffer as the BIN chunk) instead of a
// .gltf with the buffer inline as base64.
inline void write_skin(const std::string& path, const std::vector<Box>& boxes,
                       const std::vector<std::string>& joint_names, bool binary = false) {
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> t;
  std::vector<int> vertex_joint;
  for (const Box& b : boxes) {
    box_mesh(b, v, t);
    vertex_joint.resize(v.size(), b.joint);
  }
  std::string buffer;
  auto put = [&](const void* p, size_t n) { buffer.append(static_cast<const char*>(p), n); };
  for (const Eigen::Vector3d& p : v) {
    const float f[3] = {float(p.x()), float(p.z()), float(-p.y())};  // z-up -> y-up
    put(f, sizeof f);
  }
  const size_t joints_at = buffer.size();
  for (int j : vertex_joint) {
    const unsigned char jj[4] = {static_cast<unsigned char>(j), 0, 0, 0};
    put(jj, 4);
  }
  const size_t weights_at = buffer.size();
  for (size_t i = 0; i < v.size(); ++i) {
    const float w[4] = {1, 0, 0, 0};
    put(w, sizeof w);
  }
  const size_t indices_at = buffer.size();
  for (const Eigen::Vector3i& tri : t)
    for (int c = 0; c < 3; ++c) {
      const uint16_t i = static_cast<uint16_t>(tri[c]);
      put(&i, 2);
    }
  const size_t n = v.size();
  nlohmann::json g;
  g["asset"] = {{"version", "2.0"}};
  g["buffers"] = {{{"byteLength", buffer.size()}}};
  if (!binary) g["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(buffer);
  g["bufferViews"] = {
      {{"buffer", 0}, {"byteOffset", 0}, {"byteLength", joints_at}},
      {{"buffer", 0}, {"byteOffset", joints_at}, {"byteLength", weights_at - joints_at}},
      {{"buffer", 0}, {"byteOffset", weights_at}, {"byteLength", indices_at - weights_at}},
      {{"buffer", 0}, {"byteOffset", indices_at}, {"byteLength", buffer.size() - indices_at}}};
  g["accessors"] = {
      {{"bufferView", 0}, {"componentType", 5126}, {"count", n}, {"type", "VEC3"}},
      {{"bufferView", 1}, {"componentType", 5121}, {"count", n}, {"type", "VEC4"}},
      {{"bufferView", 2}, {"componentType", 5126}, {"count", n}, {"type", "VEC4"}},
      {{"bufferView", 3}, {"componentType", 5123}, {"count", 3 * t.size()}, {"type", "SCALAR"}}};
  nlohmann::json primitive = {{"attributes", {{"POSITION", 0}, {"JOINTS_0", 1}, {"WEIGHTS_0", 2}}},
                              {"indices", 3}};
  nlohmann::json mesh = {{"name", "figure"}, {"primitives", nlohmann::json::array({primitive})}};
  g["meshes"] = nlohmann::json::array({mesh});
  nlohmann::json nodes = nlohmann::json::array();
  std::vector<int> joints;
  for (const std::string& name : joint_names) {
    joints.push_back(static_cast<int>(nodes.size()));
    nodes.push_back({{"name", name}});
  }
  nodes.push_back({{"name", "skin_mesh"}, {"mesh", 0}, {"skin", 0}});
  g["nodes"] = nodes;
  g["skins"] = {{{"joints", joints}}};
  if (!binary) {
    std::ofstream(path) << g.dump();
    return;
  }
  // GLB: a 12-byte header, then chunks of (length, type, data), each padded to 4 bytes.
  std::string json = g.dump();
  json.resize((json.size() + 3) / 4 * 4, ' ');
  std::string bin = buffer;
  bin.resize((bin.size() + 3) / 4 * 4, '\0');
  std::string glb;
  auto word = [&](uint32_t x) { glb.append(reinterpret_cast<const char*>(&x), 4); };
  word(0x46546C67u);  // "glTF"
  word(2);
  word(static_cast<uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
  word(static_cast<uint32_t>(json.size()));
  word(0x4E4F534Au);  // "JSON"
  glb += json;
  word(static_cast<uint32_t>(bin.size()));
  word(0x004E4942u);  // "BIN"
  glb += bin;
  std::ofstream(path, std::ios::binary) << glb;
}

}  // namespace motionopt::testing
