#include "io/mimickit_file.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "io/parc_motion_file.h"
#include "io/pickle_reader.h"
#include "io/pickle_writer.h"
#include "tests/io/io_test_util.h"

namespace motionopt {
namespace {

// MimicKit's Motion.save: frames.tolist() of a float32 array, default protocol.
const char* kMakeMimicKit = R"PY(
import pickle, numpy as np, sys
rng = np.random.default_rng(7)
T, D = 12, 28
frames = np.zeros((T, 6 + D), dtype=np.float32)
frames[:, 0:3] = rng.uniform(-2, 2, (T, 3))
frames[:, 2] += 0.9
frames[:, 3:6] = rng.uniform(-1.5, 1.5, (T, 3))
frames[:, 6:] = rng.uniform(-1.2, 1.2, (T, D))
with open(sys.argv[0] + '.lists.pkl', 'wb') as f:
    pickle.dump({'loop_mode': 1, 'fps': 30, 'frames': frames.tolist()}, f)
with open(sys.argv[0] + '.array.pkl', 'wb') as f:
    pickle.dump({'loop_mode': 1, 'fps': 30, 'frames': frames}, f)
with open(sys.argv[0] + '.txt', 'w') as f:
    f.write(' '.join(repr(float(v)) for v in frames.ravel()))
)PY";

TEST(MimicKitFile, ReadsListsAndArraysAsMimicKitAndOtherToolsWrite) {
  MOTIONOPT_REQUIRE_PYTHON_NUMPY();
  test::ScratchDir dir;
  std::string out;
  ASSERT_EQ(test::run_python(dir, kMakeMimicKit, &out), 0) << out;
  const Model& model = test::humanoid();
  MotionFile lists = read_mimickit_file(dir.file("script.py.lists.pkl"), model);
  MotionFile array = read_mimickit_file(dir.file("script.py.array.pkl"), model);
  std::istringstream expected(test::read_text(dir.file("script.py.txt")));
  ASSERT_TRUE(lists.exact_frames.has_value());
  const MotionParams& p = *lists.exact_frames;
  ASSERT_EQ(p.num_frames(), 12);
  for (int t = 0; t < 12; ++t) {
    for (int k = 0; k < 34; ++k) {
      double v;
      expected >> v;
      const double got = k < 3 ? p.root_pos(t, k) : k < 6 ? p.root_exp_map(t, k - 3) : p.joint_dof(t, k - 6);
      ASSERT_EQ(got, v) << t << " " << k;
    }
  }
  EXPECT_EQ(lists.motion.loop_mode, LoopMode::kWrap);
  EXPECT_EQ(lists.motion.fps, 30.0);
  EXPECT_TRUE(lists.motion.contacts.empty());
  EXPECT_FALSE(lists.terrain.has_value());
  // The array version holds the same float32 values.
  EXPECT_EQ(array.exact_frames->joint_dof, p.joint_dof);
  EXPECT_EQ(array.exact_frames->root_exp_map, p.root_exp_map);
  // Rotations are the model's conversion of the dofs.
  const MotionFrames rebuilt = motion_from_params(model, p, lists.motion);
  for (int t = 0; t < 12; ++t) {
    EXPECT_EQ(lists.motion.root_pos[t], rebuilt.root_pos[t]);
    for (int j = 0; j < model.num_bodies() - 1; ++j) {
      EXPECT_EQ(lists.motion.joint_rot[t][j].coeffs(), rebuilt.joint_rot[t][j].coeffs());
    }
  }
}

PickleValue mimickit(int frames, int width, PickleValue loop_mode = PickleValue::integer(0)) {
  PickleValue root = PickleValue::dict();
  root.set("loop_mode", std::move(loop_mode));
  root.set("fps", PickleValue::integer(30));
  PickleValue list = PickleValue::list();
  for (int t = 0; t < frames; ++t) {
    std::vector<PickleValue> row(width, PickleValue::floating(0.0));
    row[2] = PickleValue::floating(0.9);
    list.append(PickleValue::list(row));
  }
  root.set("frames", list);
  return root;
}

std::string error_of(const PickleValue& root) {
  try {
    motion_file_from_mimickit(root, test::humanoid(), "m.pkl");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

TEST(MimicKitFile, ValidationErrorsNameTheFieldAndTheCharacter) {
  EXPECT_EQ(error_of(mimickit(3, 34)), "no error");
  EXPECT_NE(error_of(mimickit(3, 33)).find("m.pkl: frames: expected shape (any, 34) (frames, 3 root position + "
                                           "3 root exp map + 28 dofs of humanoid), got (3, 33)"),
            std::string::npos) << error_of(mimickit(3, 33));
  EXPECT_NE(error_of(mimickit(0, 34)).find("m.pkl: frames: zero-length motion"), std::string::npos);
  EXPECT_NE(error_of(mimickit(2, 34, PickleValue::integer(2))).find("m.pkl: loop_mode: unknown loop_mode 2 (expected 0 CLAMP or 1 WRAP)"),
            std::string::npos);
  EXPECT_NE(error_of(mimickit(2, 34, PickleValue::floating(1.0))).find("loop_mode: expected an int"), std::string::npos);
  PickleValue nan = mimickit(2, 34);
  nan.dict_value(2).items()[1].items()[7] = PickleValue::floating(std::numeric_limits<double>::quiet_NaN());
  EXPECT_NE(error_of(nan).find("frames: non-finite value at frame 1, column 7"), std::string::npos) << error_of(nan);
  PickleValue no_fps = mimickit(2, 34);
  no_fps.erase("fps");
  EXPECT_NE(error_of(no_fps).find("m.pkl: fps: missing"), std::string::npos);
  PickleValue ragged = mimickit(2, 34);
  ragged.dict_value(2).items()[1].items().pop_back();
  EXPECT_NE(error_of(ragged).find("not rectangular"), std::string::npos);
}

TEST(MimicKitFile, WritesPlainListsThatConvertBackToTheMotion) {
  const Model& model = test::humanoid();
  MotionFile ms = read_parc_motion_file(test::parc_dir() + "/cases/sfu/input.pkl", model);
  test::ScratchDir dir;
  write_mimickit_file(dir.file("m.pkl"), ms, model);
  const PickleValue root = read_pickle_file(dir.file("m.pkl"));
  ASSERT_EQ(root.dict_size(), 3u);
  EXPECT_EQ(root.find("loop_mode")->as_int(), 0);
  EXPECT_EQ(root.find("fps")->as_int(), 30);
  ASSERT_TRUE(root.find("frames")->is(PickleKind::kList));
  EXPECT_TRUE(root.find("frames")->items()[0].items()[0].is(PickleKind::kFloat));
  MotionFile back = read_mimickit_file(dir.file("m.pkl"), model);
  ASSERT_EQ(back.motion.num_frames(), ms.motion.num_frames());
  for (int t = 0; t < ms.motion.num_frames(); ++t) {
    EXPECT_EQ(back.motion.root_pos[t], ms.motion.root_pos[t]);
    EXPECT_LT(back.motion.root_rot[t].angularDistance(ms.motion.root_rot[t]), 1e-6);
    for (int j = 0; j < model.num_bodies() - 1; ++j) {
      EXPECT_LT(back.motion.joint_rot[t][j].angularDistance(ms.motion.joint_rot[t][j]), 2e-3) << t << " " << j;
    }
  }
}

}  // namespace
}  // namespace motionopt
