// Writes BVH of the teaser motion, parses it back and redoes forward kinematics from the
// parsed offsets and Euler channels: it must reproduce motionopt's FK in the chosen axes.
#include "io/export/bvh_export.h"

#include <cmath>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "kinematics/forward_kinematics.h"
#include "teaser_data.h"

namespace motionopt {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct BvhJoint {
  std::string name;
  int parent = -1;
  Vec3 offset = Vec3::Zero();
  std::vector<std::string> channels;
};

struct BvhFile {
  std::vector<BvhJoint> joints;  // in file order
  int end_sites = 0;
  int frames = 0;
  double frame_time = 0.0;
  std::vector<std::vector<double>> values;  // frames x channels
};

// A strict reader of the subset bvh_text writes; fails the test on anything else.
BvhFile parse_bvh(const std::string& text) {
  BvhFile bvh;
  std::istringstream in(text);
  std::string word;
  in >> word;
  EXPECT_EQ(word, "HIERARCHY");
  std::vector<int> stack;  // open joints (-2 marks an End Site)
  int total_channels = 0;
  while (in >> word && word != "MOTION") {
    if (word == "ROOT" || word == "JOINT") {
      BvhJoint joint;
      in >> joint.name;
      joint.parent = stack.empty() ? -1 : stack.back();
      EXPECT_EQ(word == "ROOT", stack.empty());
      bvh.joints.push_back(joint);
      in >> word;
      EXPECT_EQ(word, "{");
      stack.push_back(static_cast<int>(bvh.joints.size()) - 1);
    } else if (word == "End") {
      in >> word;
      EXPECT_EQ(word, "Site");
      in >> word;
      EXPECT_EQ(word, "{");
      ++bvh.end_sites;
      stack.push_back(-2);
    } else if (word == "OFFSET") {
      Vec3 offset;
      in >> offset.x() >> offset.y() >> offset.z();
      if (stack.back() >= 0) bvh.joints[stack.back()].offset = offset;
    } else if (word == "CHANNELS") {
      int count = 0;
      in >> count;
      total_channels += count;
      for (int i = 0; i < count; ++i) {
        in >> word;
        bvh.joints[stack.back()].channels.push_back(word);
      }
    } else if (word == "}") {
      stack.pop_back();
    } else {
      ADD_FAILURE() << "unexpected word " << word;
      return bvh;
    }
  }
  EXPECT_TRUE(stack.empty());
  in >> word;
  EXPECT_EQ(word, "Frames:");
  in >> bvh.frames >> word;
  EXPECT_EQ(word, "Frame");
  in >> word;
  EXPECT_EQ(word, "Time:");
  in >> bvh.frame_time;
  for (int t = 0; t < bvh.frames; ++t) {
    std::vector<double> row(total_channels);
    for (double& v : row) EXPECT_TRUE(static_cast<bool>(in >> v)) << "frame " << t;
    bvh.values.push_back(row);
  }
  EXPECT_FALSE(in >> word) << "trailing data: " << word;
  return bvh;
}

Mat3 axis_rotation(const std::string& channel, double degrees) {
  const Vec3 axis = channel[0] == 'X' ? Vec3::UnitX() : channel[0] == 'Y' ? Vec3::UnitY() : Vec3::UnitZ();
  return Eigen::AngleAxisd(degrees * kPi / 180.0, axis).toRotationMatrix();
}

// World positions and rotations of every joint at frame t, as a BVH tool computes them.
void bvh_forward_kinematics(const BvhFile& bvh, int t, std::vector<Vec3>& pos, std::vector<Mat3>& rot) {
  pos.assign(bvh.joints.size(), Vec3::Zero());
  rot.assign(bvh.joints.size(), Mat3::Identity());
  size_t k = 0;
  for (size_t j = 0; j < bvh.joints.size(); ++j) {
    const BvhJoint& joint = bvh.joints[j];
    Vec3 translation = joint.offset;
    Mat3 local = Mat3::Identity();
    for (const std::string& channel : joint.channels) {
      const double v = bvh.values[t][k++];
      if (channel.find("position") != std::string::npos) {
        translation[channel[0] - 'X'] = v;
      } else {
        local = local * axis_rotation(channel, v);
      }
    }
    if (joint.parent < 0) {
      pos[j] = translation;
      rot[j] = local;
    } else {
      pos[j] = pos[joint.parent] + rot[joint.parent] * translation;
      rot[j] = rot[joint.parent] * local;
    }
  }
}

class BvhExportTest : public ::testing::TestWithParam<BvhAxes> {};

TEST_P(BvhExportTest, ParsedBackReproducesForwardKinematics) {
  const Model model = testing::humanoid();
  const MotionFrames motion = testing::teaser_motion("parc_opt");
  BvhExportOptions options;
  options.axes = GetParam();
  options.scale = 100.0;  // centimetres
  options.precision = 10;
  const BvhFile bvh = parse_bvh(bvh_text(model, motion, options));

  ASSERT_EQ(bvh.joints.size(), static_cast<size_t>(model.num_bodies()));
  EXPECT_EQ(bvh.frames, motion.num_frames());
  EXPECT_NEAR(bvh.frame_time, 1.0 / motion.fps, 1e-9);
  int leaves = 0;
  for (int b = 0; b < model.num_bodies(); ++b) {
    bool has_child = false;
    for (int c = 0; c < model.num_bodies(); ++c) has_child = has_child || model.body(c).parent == b;
    leaves += !has_child;
  }
  EXPECT_EQ(bvh.end_sites, leaves);
  EXPECT_EQ(bvh.joints[0].channels.size(), 6u);
  EXPECT_EQ(bvh.joints[0].channels[3], "Zrotation");

  Mat3 c = Mat3::Identity();
  if (GetParam() == BvhAxes::kYUp) c << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  BodyStates states;
  forward_kinematics(model, motion, states);
  std::vector<Vec3> pos;
  std::vector<Mat3> rot;
  for (int t = 0; t < bvh.frames; ++t) {
    bvh_forward_kinematics(bvh, t, pos, rot);
    for (size_t j = 0; j < bvh.joints.size(); ++j) {
      const int b = model.require_body(bvh.joints[j].name);
      const Vec3 expected = c * states.position(t, b) * 100.0;
      EXPECT_LT((pos[j] - expected).norm(), 1e-5) << bvh.joints[j].name << " frame " << t;
      const Mat3 expected_rot = c * states.rotation(t, b).toRotationMatrix() * c.transpose();
      EXPECT_LT((rot[j] - expected_rot).norm(), 1e-7) << bvh.joints[j].name << " frame " << t;
    }
  }
  // Unwrapped: no rotation channel jumps by more than 180 deg between frames.
  for (int t = 1; t < bvh.frames; ++t) {
    for (size_t k = 3; k < bvh.values[t].size(); ++k) {
      EXPECT_LE(std::abs(bvh.values[t][k] - bvh.values[t - 1][k]), 180.0) << "channel " << k;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Axes, BvhExportTest, ::testing::Values(BvhAxes::kYUp, BvhAxes::kZUp));

TEST(EulerZyxTest, RoundTripsRandomRotationsAndGimbalLock) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int i = 0; i < 200; ++i) {
    const Mat3 r = Quat(Eigen::AngleAxisd(angle(rng), Vec3(angle(rng), angle(rng), angle(rng)).normalized()))
                       .toRotationMatrix();
    const Vec3 xyz = euler_zyx_from_rotation(r);
    EXPECT_LE(std::abs(xyz.y()), kPi / 2 + 1e-12);
    EXPECT_LT((rotation_from_euler_zyx(xyz) - r).norm(), 1e-12);
  }
  for (double sign : {-1.0, 1.0}) {
    const Mat3 r = rotation_from_euler_zyx(Vec3(0.3, sign * kPi / 2, -0.2));
    EXPECT_LT((rotation_from_euler_zyx(euler_zyx_from_rotation(r)) - r).norm(), 1e-9);
  }
}

TEST(BvhExportErrorsTest, RejectsNonPositiveFps) {
  const Model model = testing::humanoid();
  MotionFrames motion = testing::teaser_motion("input");
  motion.fps = 0.0;
  EXPECT_THROW(bvh_text(model, motion, BvhExportOptions{}), std::invalid_argument);
}

}  // namespace
}  // namespace motionopt
