#include "io/export/gltf_export.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <tiny_gltf.h>

#include "io/atomic_file.h"
#include "io/export/shaded_mesh.h"
#include "kinematics/forward_kinematics.h"

namespace motionopt {
namespace {

// Appends typed arrays to the single binary buffer and describes them by accessors.
class GltfBuilder {
 public:
  GltfBuilder() {
    model_.asset.version = "2.0";
    model_.asset.generator = "motionopt";
    model_.buffers.emplace_back();
  }

  int add_floats(const std::vector<float>& values, int components, int target,
                 bool with_bounds) {
    const int count = static_cast<int>(values.size()) / components;
    const int view = add_view(values.data(), values.size() * sizeof(float), target);
    tinygltf::Accessor accessor;
    accessor.bufferView = view;
    accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    accessor.count = count;
    accessor.type = components == 1   ? TINYGLTF_TYPE_SCALAR
                    : components == 3 ? TINYGLTF_TYPE_VEC3
                                      : TINYGLTF_TYPE_VEC4;
    if (with_bounds) {
      accessor.minValues.assign(components, std::numeric_limits<double>::infinity());
      accessor.maxValues.assign(components, -std::numeric_limits<double>::infinity());
      for (int i = 0; i < count; ++i) {
        for (int c = 0; c < components; ++c) {
          const double v = values[i * components + c];
          accessor.minValues[c] = std::min(accessor.minValues[c], v);
          accessor.maxValues[c] = std::max(accessor.maxValues[c], v);
        }
      }
    }
    model_.accessors.push_back(accessor);
    return static_cast<int>(model_.accessors.size()) - 1;
  }

  int add_indices(const std::vector<Eigen::Vector3i>& triangles) {
    std::vector<std::uint32_t> indices;
    indices.reserve(triangles.size() * 3);
    for (const Eigen::Vector3i& t : triangles) {
      for (int c = 0; c < 3; ++c) indices.push_back(static_cast<std::uint32_t>(t[c]));
    }
    const int view = add_view(indices.data(), indices.size() * sizeof(std::uint32_t),
                              TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    tinygltf::Accessor accessor;
    accessor.bufferView = view;
    accessor.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    accessor.count = static_cast<int>(indices.size());
    accessor.type = TINYGLTF_TYPE_SCALAR;
    model_.accessors.push_back(accessor);
    return static_cast<int>(model_.accessors.size()) - 1;
  }

  int add_material(const std::string& name, const std::array<double, 4>& color,
                   bool double_sided) {
    tinygltf::Material material;
    material.name = name;
    material.pbrMetallicRoughness.baseColorFactor.assign(color.begin(), color.end());
    material.pbrMetallicRoughness.metallicFactor = 0.0;
    material.pbrMetallicRoughness.roughnessFactor = 0.8;
    material.doubleSided = double_sided;
    if (color[3] < 1.0) material.alphaMode = "BLEND";
    model_.materials.push_back(material);
    return static_cast<int>(model_.materials.size()) - 1;
  }

  int add_mesh(const std::string& name, const ShadedMesh& mesh, int material) {
    std::vector<float> positions, normals;
    positions.reserve(mesh.vertices.size() * 3);
    normals.reserve(mesh.vertices.size() * 3);
    for (size_t i = 0; i < mesh.vertices.size(); ++i) {
      for (int c = 0; c < 3; ++c) {
        positions.push_back(static_cast<float>(mesh.vertices[i][c]));
        normals.push_back(static_cast<float>(mesh.normals[i][c]));
      }
    }
    tinygltf::Primitive primitive;
    primitive.attributes["POSITION"] =
        add_floats(positions, 3, TINYGLTF_TARGET_ARRAY_BUFFER, /*with_bounds=*/true);
    primitive.attributes["NORMAL"] =
        add_floats(normals, 3, TINYGLTF_TARGET_ARRAY_BUFFER, /*with_bounds=*/false);
    primitive.indices = add_indices(mesh.triangles);
    primitive.material = material;
    primitive.mode = TINYGLTF_MODE_TRIANGLES;
    tinygltf::Mesh gltf_mesh;
    gltf_mesh.name = name;
    gltf_mesh.primitives.push_back(primitive);
    model_.meshes.push_back(gltf_mesh);
    return static_cast<int>(model_.meshes.size()) - 1;
  }

  int add_node(tinygltf::Node node, int parent) {
    model_.nodes.push_back(std::move(node));
    const int index = static_cast<int>(model_.nodes.size()) - 1;
    if (parent >= 0) model_.nodes[parent].children.push_back(index);
    return index;
  }

  // One sampler + channel animating `path` of `node`.
  void add_channel(tinygltf::Animation& animation, int node, const std::string& path,
                   int input, int output, const std::string& interpolation) {
    tinygltf::AnimationSampler sampler;
    sampler.input = input;
    sampler.output = output;
    sampler.interpolation = interpolation;
    animation.samplers.push_back(sampler);
    tinygltf::AnimationChannel channel;
    channel.sampler = static_cast<int>(animation.samplers.size()) - 1;
    channel.target_node = node;
    channel.target_path = path;
    animation.channels.push_back(channel);
  }

  tinygltf::Model& model() { return model_; }

 private:
  int add_view(const void* data, size_t bytes, int target) {
    std::vector<unsigned char>& buffer = model_.buffers[0].data;
    while (buffer.size() % 4 != 0) buffer.push_back(0);  // accessors need 4-byte alignment
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = buffer.size();
    view.byteLength = bytes;
    if (target != 0) view.target = target;
    const auto* begin = static_cast<const unsigned char*>(data);
    buffer.insert(buffer.end(), begin, begin + bytes);
    model_.bufferViews.push_back(view);
    return static_cast<int>(model_.bufferViews.size()) - 1;
  }

  tinygltf::Model model_;
};

std::vector<double> quat_xyzw(const Quat& q) { return {q.x(), q.y(), q.z(), q.w()}; }

void add_character(GltfBuilder& builder, const Model& model, const GltfCharacter& character,
                   const GltfExportOptions& options, int root, int marker_mesh,
                   tinygltf::Animation& animation) {
  if (character.motion == nullptr) {
    throw std::invalid_argument("gltf export: character '" + character.name + "' has no motion");
  }
  const MotionFrames& motion = *character.motion;
  validate_motion(model, motion, "gltf export: character '" + character.name + "'");
  if (motion.num_frames() == 0) {
    throw std::invalid_argument("gltf export: character '" + character.name +
                                "': motion has no frames");
  }
  if (!(motion.fps > 0.0)) {
    throw std::invalid_argument("gltf export: character '" + character.name +
                                "': fps must be positive, got " + std::to_string(motion.fps));
  }
  BodyStates states;
  forward_kinematics(model, motion, states);
  const int frames = motion.num_frames();
  const int bodies = model.num_bodies();

  tinygltf::Node group;
  group.name = character.name;
  const int group_node = builder.add_node(group, root);

  std::vector<float> times(frames);
  for (int t = 0; t < frames; ++t) times[t] = static_cast<float>(t / motion.fps);
  const int time_accessor = builder.add_floats(times, 1, 0, /*with_bounds=*/true);
  const int material =
      builder.add_material(character.name + "/body", character.color, /*double_sided=*/false);

  for (int b = 0; b < bodies; ++b) {
    const Body& body = model.body(b);
    tinygltf::Node node;
    node.name = character.name + "/" + body.name;
    const ShadedMesh mesh = body_mesh(body, options.segments);
    if (!mesh.empty()) node.mesh = builder.add_mesh(node.name, mesh, material);
    // Static pose of frame 0, for tools that ignore animations.
    const Vec3& p0 = states.position(0, b);
    node.translation = {p0.x(), p0.y(), p0.z()};
    node.rotation = quat_xyzw(states.rotation(0, b).normalized());
    const int body_node = builder.add_node(node, group_node);

    std::vector<float> translation, rotation;
    translation.reserve(frames * 3);
    rotation.reserve(frames * 4);
    Quat previous = states.rotation(0, b);
    for (int t = 0; t < frames; ++t) {
      const Vec3& p = states.position(t, b);
      Quat q = states.rotation(t, b).normalized();
      if (q.coeffs().dot(previous.coeffs()) < 0.0) q.coeffs() = -q.coeffs();  // short arcs
      previous = q;
      for (int c = 0; c < 3; ++c) translation.push_back(static_cast<float>(p[c]));
      for (int c = 0; c < 4; ++c) rotation.push_back(static_cast<float>(q.coeffs()[c]));
    }
    builder.add_channel(animation, body_node, "translation", time_accessor,
                        builder.add_floats(translation, 3, 0, false), "LINEAR");
    builder.add_channel(animation, body_node, "rotation", time_accessor,
                        builder.add_floats(rotation, 4, 0, false), "LINEAR");

    if (motion.contacts.empty()) continue;
    std::vector<float> scale;
    scale.reserve(frames * 3);
    bool ever_in_contact = false;
    for (int t = 0; t < frames; ++t) {
      const bool on = motion.contacts[t][b] >= options.contact_threshold;
      ever_in_contact = ever_in_contact || on;
      for (int c = 0; c < 3; ++c) scale.push_back(on ? 1.0f : 0.0f);
    }
    if (!ever_in_contact) continue;
    tinygltf::Node marker;
    marker.name = node.name + "/contact";
    marker.mesh = marker_mesh;
    if (!body.geoms.empty()) {
      marker.translation = {body.geoms[0].pos.x(), body.geoms[0].pos.y(), body.geoms[0].pos.z()};
    }
    marker.scale = {scale[0], scale[1], scale[2]};
    const int marker_node = builder.add_node(marker, body_node);
    builder.add_channel(animation, marker_node, "scale", time_accessor,
                        builder.add_floats(scale, 3, 0, false), "STEP");
  }
}

}  // namespace

std::array<double, 4> default_character_color(int index) {
  static const std::array<double, 4> kColors[] = {
      {0.35, 0.5, 0.75, 1.0}, {0.95, 0.55, 0.15, 1.0}, {0.3, 0.7, 0.35, 1.0}};
  return kColors[index % 3];
}

std::string gltf_binary(const Model& model, const std::vector<GltfCharacter>& characters,
                        const Terrain* terrain, const GltfExportOptions& options) {
  GltfBuilder builder;
  tinygltf::Node root;
  root.name = "motionopt_root";
  const double s = std::sqrt(0.5);
  root.rotation = {-s, 0.0, 0.0, s};  // -90 deg about X: Z-up -> Y-up
  const int root_node = builder.add_node(root, -1);
  tinygltf::Scene scene;
  scene.name = "motionopt";
  scene.nodes.push_back(root_node);
  builder.model().scenes.push_back(scene);
  builder.model().defaultScene = 0;

  if (terrain != nullptr && !terrain->mesh.triangles.empty()) {
    const int material =
        builder.add_material("terrain", options.terrain_color, /*double_sided=*/true);
    tinygltf::Node node;
    node.name = "terrain";
    node.mesh = builder.add_mesh("terrain", flat_shaded(terrain->mesh), material);
    builder.add_node(node, root_node);
  }

  const int marker_material =
      builder.add_material("contact_marker", options.marker_color, /*double_sided=*/false);
  const int marker_mesh = builder.add_mesh(
      "contact_marker", sphere_mesh(options.marker_radius, 12), marker_material);

  tinygltf::Animation animation;
  animation.name = "motion";
  for (const GltfCharacter& character : characters) {
    add_character(builder, model, character, options, root_node, marker_mesh, animation);
  }
  if (!animation.channels.empty()) builder.model().animations.push_back(animation);

  tinygltf::TinyGLTF writer;
  std::ostringstream stream;
  if (!writer.WriteGltfSceneToStream(&builder.model(), stream, /*prettyPrint=*/false,
                                     /*writeBinary=*/true)) {
    throw std::runtime_error("gltf export: tinygltf failed to serialise the scene");
  }
  return stream.str();
}

void write_gltf_file(const std::string& path, const Model& model,
                     const std::vector<GltfCharacter>& characters, const Terrain* terrain,
                     const GltfExportOptions& options) {
  write_file_atomically(path, gltf_binary(model, characters, terrain, options));
}

}  // namespace motionopt
