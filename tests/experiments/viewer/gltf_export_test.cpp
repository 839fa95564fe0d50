// Writes glTF binaries of the teaser case and parses them back with tinygltf's loader.
#include "io/export/gltf_export.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include "kinematics/forward_kinematics.h"
#include "teaser_data.h"

namespace motionopt {
namespace {

using testing::humanoid;
using testing::teaser_heightfield;
using testing::teaser_motion;

// The float values behind an accessor (FLOAT components, tightly packed or strided).
std::vector<float> accessor_floats(const tinygltf::Model& model, int index) {
  const tinygltf::Accessor& accessor = model.accessors.at(index);
  EXPECT_EQ(accessor.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
  const tinygltf::BufferView& view = model.bufferViews.at(accessor.bufferView);
  const tinygltf::Buffer& buffer = model.buffers.at(view.buffer);
  const int components = tinygltf::GetNumComponentsInType(accessor.type);
  const size_t stride = view.byteStride ? view.byteStride : components * sizeof(float);
  std::vector<float> values(accessor.count * components);
  for (size_t i = 0; i < accessor.count; ++i) {
    std::memcpy(&values[i * components],
                buffer.data.data() + view.byteOffset + accessor.byteOffset + i * stride,
                components * sizeof(float));
  }
  return values;
}

tinygltf::Model load_glb(const std::string& bytes) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string error, warning;
  const bool ok = loader.LoadBinaryFromMemory(
      &model, &error, &warning, reinterpret_cast<const unsigned char*>(bytes.data()),
      static_cast<unsigned int>(bytes.size()));
  EXPECT_TRUE(ok) << error;
  EXPECT_TRUE(error.empty()) << error;
  EXPECT_TRUE(warning.empty()) << warning;
  return model;
}

int node_named(const tinygltf::Model& model, const std::string& name) {
  for (size_t i = 0; i < model.nodes.size(); ++i) {
    if (model.nodes[i].name == name) return static_cast<int>(i);
  }
  ADD_FAILURE() << "no node named " << name;
  return -1;
}

// Bodies labelled in contact (>= 0.5) at some frame.
int bodies_ever_in_contact(const MotionFrames& motion, int bodies) {
  int count = 0;
  for (int b = 0; b < bodies; ++b) {
    bool on = false;
    for (const auto& frame : motion.contacts) on = on || frame[b] >= 0.5;
    count += on;
  }
  return count;
}

class GltfExportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = std::make_unique<Model>(humanoid());
    input_ = teaser_motion("input");
    optimized_ = teaser_motion("parc_opt");
    terrain_.heightfield = teaser_heightfield();
    terrain_.mesh = testing::teaser_terrain_mesh();
  }
  std::unique_ptr<Model> model_;
  MotionFrames input_, optimized_;
  Terrain terrain_;
};

TEST_F(GltfExportTest, NodesAnimationsTimesAndValuesRoundTrip) {
  const int bodies = model_->num_bodies();
  ASSERT_EQ(bodies, 15);
  ASSERT_FALSE(input_.contacts.empty());
  const std::vector<GltfCharacter> characters = {
      {"input", &input_, default_character_color(0)},
      {"optimized", &optimized_, default_character_color(1)}};
  const tinygltf::Model gltf =
      load_glb(gltf_binary(*model_, characters, &terrain_, GltfExportOptions{}));

  const int markers_in = bodies_ever_in_contact(input_, bodies);
  const int markers_opt = bodies_ever_in_contact(optimized_, bodies);
  ASSERT_GT(markers_in, 0);
  // root + terrain + per character (group + bodies + markers)
  EXPECT_EQ(gltf.nodes.size(), 2u + 2u * (1 + bodies) + markers_in + markers_opt);
  ASSERT_EQ(gltf.animations.size(), 1u);
  EXPECT_EQ(gltf.animations[0].channels.size(),
            static_cast<size_t>(2 * 2 * bodies + markers_in + markers_opt));
  ASSERT_EQ(gltf.scenes.size(), 1u);
  ASSERT_EQ(gltf.scenes[0].nodes.size(), 1u);

  // Z-up to Y-up at the root: -90 deg about X.
  const tinygltf::Node& root = gltf.nodes[gltf.scenes[0].nodes[0]];
  EXPECT_EQ(root.name, "motionopt_root");
  ASSERT_EQ(root.rotation.size(), 4u);
  EXPECT_NEAR(root.rotation[0], -std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(root.rotation[3], std::sqrt(0.5), 1e-12);

  // Terrain: flat shaded, three vertices per triangle.
  const tinygltf::Node& terrain = gltf.nodes[node_named(gltf, "terrain")];
  ASSERT_GE(terrain.mesh, 0);
  const auto& terrain_primitive = gltf.meshes[terrain.mesh].primitives.at(0);
  EXPECT_EQ(gltf.accessors[terrain_primitive.attributes.at("POSITION")].count,
            3 * terrain_.mesh.triangles.size());

  BodyStates states;
  forward_kinematics(*model_, optimized_, states);
  const auto& animation = gltf.animations[0];
  std::map<std::pair<int, std::string>, const tinygltf::AnimationSampler*> samplers;
  for (const auto& channel : animation.channels) {
    samplers[{channel.target_node, channel.target_path}] = &animation.samplers.at(channel.sampler);
  }
  const int frames = optimized_.num_frames();
  for (int b = 0; b < bodies; ++b) {
    const int node = node_named(gltf, "optimized/" + model_->body(b).name);
    ASSERT_GE(node, 0);
    const auto* translation = samplers.at({node, "translation"});
    const auto* rotation = samplers.at({node, "rotation"});
    EXPECT_EQ(translation->interpolation, "LINEAR");
    const std::vector<float> times = accessor_floats(gltf, translation->input);
    ASSERT_EQ(static_cast<int>(times.size()), frames);
    for (int t = 0; t < frames; ++t) EXPECT_FLOAT_EQ(times[t], static_cast<float>(t / optimized_.fps));
    EXPECT_NEAR(gltf.accessors[translation->input].maxValues.at(0), (frames - 1) / optimized_.fps, 1e-6);
    const std::vector<float> p = accessor_floats(gltf, translation->output);
    const std::vector<float> q = accessor_floats(gltf, rotation->output);
    ASSERT_EQ(static_cast<int>(p.size()), 3 * frames);
    ASSERT_EQ(static_cast<int>(q.size()), 4 * frames);
    for (int t = 0; t < frames; ++t) {
      const Vec3& expected_p = states.position(t, b);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(p[3 * t + c], expected_p[c], 1e-5);
      const Quat expected_q = states.rotation(t, b).normalized();
      const Quat got(q[4 * t + 3], q[4 * t], q[4 * t + 1], q[4 * t + 2]);
      EXPECT_NEAR(std::abs(got.dot(expected_q)), 1.0, 1e-6) << "body " << b << " frame " << t;
      if (t > 0) {  // consecutive keys on the same hemisphere, so LINEAR takes the short arc
        const Quat prev(q[4 * t - 1], q[4 * t - 4], q[4 * t - 3], q[4 * t - 2]);
        EXPECT_GE(prev.dot(got), 0.0);
      }
    }
    // Contact marker: STEP scale 1 exactly on the labelled frames.
    bool ever = false;
    for (int t = 0; t < frames; ++t) ever = ever || optimized_.contacts[t][b] >= 0.5;
    const auto& children = gltf.nodes[node].children;
    ASSERT_EQ(children.size(), ever ? 1u : 0u) << model_->body(b).name;
    if (!ever) continue;
    EXPECT_EQ(gltf.nodes[children[0]].name, "optimized/" + model_->body(b).name + "/contact");
    const auto* scale = samplers.at({children[0], "scale"});
    EXPECT_EQ(scale->interpolation, "STEP");
    const std::vector<float> s = accessor_floats(gltf, scale->output);
    ASSERT_EQ(static_cast<int>(s.size()), 3 * frames);
    for (int t = 0; t < frames; ++t) {
      EXPECT_EQ(s[3 * t], optimized_.contacts[t][b] >= 0.5 ? 1.0f : 0.0f);
    }
  }
  // The two characters have different tints.
  const int in_node = node_named(gltf, "input/pelvis"), opt_node = node_named(gltf, "optimized/pelvis");
  const int in_material = gltf.meshes[gltf.nodes[in_node].mesh].primitives[0].material;
  const int opt_material = gltf.meshes[gltf.nodes[opt_node].mesh].primitives[0].material;
  EXPECT_NE(gltf.materials[in_material].pbrMetallicRoughness.baseColorFactor,
            gltf.materials[opt_material].pbrMetallicRoughness.baseColorFactor);
}

TEST_F(GltfExportTest, BodyMeshBoundsMatchGeoms) {
  const tinygltf::Model gltf =
      load_glb(gltf_binary(*model_, {{"input", &input_}}, nullptr, GltfExportOptions{}));
  // Head: one sphere of radius 0.095 at (0, 0, 0.175) in the body frame.
  const int head = node_named(gltf, "input/head");
  const auto& position = gltf.accessors[gltf.meshes[gltf.nodes[head].mesh].primitives[0].attributes.at("POSITION")];
  EXPECT_NEAR(position.minValues[2], 0.175 - 0.095, 1e-6);
  EXPECT_NEAR(position.maxValues[2], 0.175 + 0.095, 1e-6);
  EXPECT_NEAR(position.maxValues[0], 0.095, 1e-6);
  for (const auto& node : gltf.nodes) EXPECT_NE(node.name, "terrain");  // none was given
}

TEST_F(GltfExportTest, RejectsMotionThatDoesNotFitTheModel) {
  MotionFrames bad = input_;
  for (auto& frame : bad.joint_rot) frame.pop_back();
  EXPECT_THROW(gltf_binary(*model_, {{"bad", &bad}}, nullptr, GltfExportOptions{}),
               std::invalid_argument);
}

TEST_F(GltfExportTest, WritesTheFile) {
  const std::string path = std::string(MOTIONOPT_BINARY_DIR) + "/gltf_export_test.glb";
  write_gltf_file(path, *model_, {{"input", &input_}}, &terrain_, GltfExportOptions{});
  tinygltf::TinyGLTF loader;
  tinygltf::Model gltf;
  std::string error, warning;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&gltf, &error, &warning, path)) << error;
  EXPECT_EQ(gltf.animations.size(), 1u);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace motionopt
