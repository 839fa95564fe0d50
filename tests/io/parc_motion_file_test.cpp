#include "io/parc_motion_file.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/pickle_reader.h"
#include "io/pickle_writer.h"
#include "kinematics/mjcf_loader.h"
#include "tests/io/io_test_util.h"

namespace motionopt {
namespace {

using Json = nlohmann::json;

const Model& humanoid() {
  static const Model model = load_mjcf(test::parc_dir() + "/humanoid.xml");
  return model;
}

std::vector<std::string> all_parc_pickles() {
  std::vector<std::string> out;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(test::parc_dir())) {
    if (entry.path().extension() == ".pkl") out.push_back(entry.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

Json load_json(const std::string& path) { return Json::parse(test::read_text(path)); }

// The JSON holds the doubles of the float32 values: equality is exact.
void expect_matches_json(const MotionFile& f, const Json& j, const Model& model) {
  const Json& m = j.at("motion_data");
  const int frames = f.motion.num_frames();
  ASSERT_EQ(frames, static_cast<int>(m.at("root_pos").size()));
  for (int t = 0; t < frames; ++t) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(f.motion.root_pos[t][k], m["root_pos"][t][k].get<double>());
    const Quat& q = f.motion.root_rot[t];
    const double xyzw[4] = {q.x(), q.y(), q.z(), q.w()};
    for (int k = 0; k < 4; ++k) EXPECT_EQ(xyzw[k], m["root_rot"][t][k].get<double>());
    for (int b = 0; b + 1 < model.num_bodies(); ++b) {
      const Quat& r = f.motion.joint_rot[t][b];
      const double c[4] = {r.x(), r.y(), r.z(), r.w()};
      for (int k = 0; k < 4; ++k) ASSERT_EQ(c[k], m["joint_rot"][t][b][k].get<double>()) << t << " " << b;
    }
    for (int b = 0; b < model.num_bodies(); ++b) {
      EXPECT_EQ(f.motion.contacts[t][b], m["body_contacts"][t][b].get<double>());
    }
  }
  EXPECT_EQ(f.motion.fps, m["fps"].get<double>());
  EXPECT_EQ(std::string(loop_mode_string(f.motion.loop_mode)), m["loop_mode"].get<std::string>());
  const Json& t = j.at("terrain_data");
  ASSERT_TRUE(f.terrain.has_value());
  const Heightfield& hf = *f.terrain;
  ASSERT_EQ(hf.nx, static_cast<int>(t["hf"].size()));
  ASSERT_EQ(hf.ny, static_cast<int>(t["hf"][0].size()));
  for (int i = 0; i < hf.nx; ++i) {
    for (int k = 0; k < hf.ny; ++k) {
      ASSERT_EQ(hf.height(i, k), t["hf"][i][k].get<double>());
      ASSERT_EQ(hf.maxmin[(i * hf.ny + k) * 2], t["hf_maxmin"][i][k][0].get<double>());
      ASSERT_EQ(hf.maxmin[(i * hf.ny + k) * 2 + 1], t["hf_maxmin"][i][k][1].get<double>());
    }
  }
  EXPECT_EQ(hf.min_point.x(), t["min_point"][0].get<double>());
  EXPECT_EQ(hf.min_point.y(), t["min_point"][1].get<double>());
  EXPECT_EQ(hf.dx, t["dx"].get<double>());
  const Json& misc = j.at("misc_data");
  if (misc.contains("opt:body_constraints")) {
    ASSERT_TRUE(f.has_body_constraints);
    const Json& c = misc["opt:body_constraints"];
    ASSERT_EQ(f.body_constraints.size(), c.size());
    for (size_t b = 0; b < c.size(); ++b) {
      ASSERT_EQ(f.body_constraints[b].size(), c[b].size());
      for (size_t k = 0; k < c[b].size(); ++k) {
        EXPECT_EQ(f.body_constraints[b][k].start_frame, c[b][k]["start_frame_idx"].get<int>());
        EXPECT_EQ(f.body_constraints[b][k].end_frame, c[b][k]["end_frame_idx"].get<int>());
        for (int a = 0; a < 3; ++a) {
          EXPECT_EQ(f.body_constraints[b][k].point[a], c[b][k]["constraint_point"][a].get<double>());
        }
      }
    }
  } else {
    EXPECT_FALSE(f.has_body_constraints);
  }
}

TEST(ParcMotionFile, EveryPickleInSharedDataLoads) {
  const std::vector<std::string> files = all_parc_pickles();
  ASSERT_GE(files.size(), 6u);
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    MotionFile f = read_parc_motion_file(path, humanoid());
    EXPECT_GT(f.motion.num_frames(), 0);
    EXPECT_EQ(f.array_dtype, DType::kFloat32);
    EXPECT_TRUE(f.terrain.has_value());
    EXPECT_EQ(static_cast<int>(f.motion.contacts.size()), f.motion.num_frames());
  }
}

TEST(ParcMotionFile, CasePicklesEqualTheirJson) {
  for (const char* name : {"sfu", "teaser"}) {
    for (const char* stem : {"input", "parc_opt"}) {
      const std::string base = test::parc_dir() + "/cases/" + name + "/" + stem;
      SCOPED_TRACE(base);
      MotionFile f = read_parc_motion_file(base + ".pkl", humanoid());
      expect_matches_json(f, load_json(base + ".json"), humanoid());
    }
  }
}

TEST(ParcMotionFile, MiscKeysAreKeptAndPathNodesRead) {
  MotionFile f = read_parc_motion_file(test::parc_dir() + "/motions/TEASER_TERRAIN.pkl", humanoid());
  ASSERT_TRUE(f.has_path_nodes);
  EXPECT_EQ(f.path_nodes.size(), 10u);
  EXPECT_TRUE(f.has_body_constraints);
  // An unknown misc key survives a rewrite.
  f.misc_extra.set("user:note", PickleValue::string("kept"));
  test::ScratchDir dir;
  write_parc_motion_file(dir.file("out.pkl"), f, humanoid());
  MotionFile back = read_parc_motion_file(dir.file("out.pkl"), humanoid());
  ASSERT_NE(back.misc_extra.find("user:note"), nullptr);
  EXPECT_EQ(back.misc_extra.find("user:note")->as_string(), "kept");
  EXPECT_EQ(back.path_nodes, f.path_nodes);
}

TEST(ParcMotionFile, RewriteKeepsEverySectionValueBitForBit) {
  for (const std::string& path : all_parc_pickles()) {
    SCOPED_TRACE(path);
    const PickleValue original = parc_sections_from_ms_bytes(read_file_bytes(path), path);
    MotionFile f = motion_file_from_parc_sections(original, humanoid(), path);
    const PickleValue rewritten = parc_sections_from_motion_file(f, humanoid());
    for (const char* key : {"motion_data", "terrain_data"}) {
      EXPECT_TRUE(*original.find(key) == *rewritten.find(key)) << key;
    }
    const PickleValue& a = *original.find("misc_data");
    const PickleValue& b = *rewritten.find("misc_data");
    ASSERT_EQ(a.kind(), b.kind());
    if (a.is(PickleKind::kDict)) {
      ASSERT_EQ(a.dict_size(), b.dict_size());
      for (size_t i = 0; i < a.dict_size(); ++i) {
        const PickleValue* other = b.find(a.dict_key(i).as_string());
        ASSERT_NE(other, nullptr) << a.dict_key(i).as_string();
        EXPECT_TRUE(a.dict_value(i) == *other) << a.dict_key(i).as_string();
      }
    }
  }
}

// ---- validation on load: each malformed file gives its message ----

PickleValue sfu_sections() {
  const std::string path = test::parc_dir() + "/cases/sfu/input.pkl";
  return parc_sections_from_ms_bytes(read_file_bytes(path), path);
}

NdArray& motion_array(PickleValue& sections, const char* key) {
  for (size_t i = 0; i < sections.dict_size(); ++i) {
    if (sections.dict_key(i).as_string() == "motion_data") {
      PickleValue& m = sections.dict_value(i);
      for (size_t k = 0; k < m.dict_size(); ++k) {
        if (m.dict_key(k).as_string() == key) return m.dict_value(k).as_array();
      }
    }
  }
  throw std::runtime_error("no such array");
}

void set_float(NdArray& a, int64_t index, float v) { std::memcpy(&a.data[index * 4], &v, 4); }
float get_float(const NdArray& a, int64_t index) {
  float v;
  std::memcpy(&v, &a.data[index * 4], 4);
  return v;
}

std::string load_error(const PickleValue& sections, const Model& model = humanoid()) {
  test::ScratchDir dir;
  const std::string path = dir.file("bad.pkl");
  test::write_text(path, parc_ms_bytes_from_sections(sections));
  try {
    read_parc_motion_file(path, model);
  } catch (const std::exception& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << "message names the file: " << what;
    return what;
  }
  return "no error";
}

TEST(ParcMotionFile, WrongJointRotShapeNamesFieldAndShapes) {
  PickleValue s = sfu_sections();
  NdArray& jr = motion_array(s, "joint_rot");
  jr.shape = {15, 13, 4};
  jr.data.resize(15 * 13 * 4 * 4);
  const std::string e = load_error(s);
  EXPECT_NE(e.find("motion_data.joint_rot: expected shape (15, 14, 4)"), std::string::npos) << e;
  EXPECT_NE(e.find("got (15, 13, 4)"), std::string::npos) << e;
}

TEST(ParcMotionFile, ContactsWidthMatchingNeitherCountGivesBothNumbers) {
  PickleValue s = sfu_sections();
  NdArray& c = motion_array(s, "body_contacts");
  c.shape = {15, 5};
  c.data.resize(15 * 5 * 4);
  const std::string e = load_error(s);
  EXPECT_NE(e.find("expected 15 contact values (one per body) or 15 (one per contact body), got 5"),
            std::string::npos) << e;
}

TEST(ParcMotionFile, ContactsPerContactBodyExpandToBodyColumns) {
  ModelSpec spec = humanoid().spec();
  spec.contact_bodies = {"right_foot", "left_foot"};
  const Model feet(spec);
  PickleValue s = sfu_sections();
  NdArray& c = motion_array(s, "body_contacts");
  std::vector<double> two(15 * 2);
  for (size_t i = 0; i < two.size(); ++i) two[i] = (i % 2) ? 0.25 : 1.0;
  c = NdArray::from_doubles(DType::kFloat32, {15, 2}, two);
  test::ScratchDir dir;
  test::write_text(dir.file("feet.pkl"), parc_ms_bytes_from_sections(s));
  MotionFile f = read_parc_motion_file(dir.file("feet.pkl"), feet);
  const int right = feet.require_body("right_foot"), left = feet.require_body("left_foot");
  for (int t = 0; t < 15; ++t) {
    ASSERT_EQ(f.motion.contacts[t].size(), 15u);
    EXPECT_EQ(f.motion.contacts[t][right], 1.0);
    EXPECT_EQ(f.motion.contacts[t][left], 0.25);
    EXPECT_EQ(f.motion.contacts[t][0], 0.0);
  }
  c = NdArray::from_doubles(DType::kFloat32, {15, 3}, std::vector<double>(45, 0.0));
  const std::string e = load_error(s, feet);
  EXPECT_NE(e.find("expected 15 contact values (one per body) or 2 (one per contact body), got 3"),
            std::string::npos) << e;
}

TEST(ParcMotionFile, NonFiniteValuesAreRejected) {
  PickleValue s = sfu_sections();
  set_float(motion_array(s, "root_pos"), 7, std::numeric_limits<float>::quiet_NaN());
  EXPECT_NE(load_error(s).find("root_pos: non-finite value at frame 2"), std::string::npos) << load_error(s);
  s = sfu_sections();
  set_float(motion_array(s, "joint_rot"), 5, std::numeric_limits<float>::infinity());
  EXPECT_NE(load_error(s).find("joint_rot (body"), std::string::npos) << load_error(s);
  EXPECT_NE(load_error(s).find("non-finite quaternion at frame 0"), std::string::npos) << load_error(s);
}

TEST(ParcMotionFile, ZeroLengthMotionIsRejected) {
  PickleValue s = sfu_sections();
  motion_array(s, "root_pos") = NdArray::from_doubles(DType::kFloat32, {0, 3}, {});
  EXPECT_NE(load_error(s).find("motion_data.root_pos: zero-length motion"), std::string::npos) << load_error(s);
}

TEST(ParcMotionFile, QuaternionsFarFromUnitAreRejectedSmallDriftNormalised) {
  PickleValue s = sfu_sections();
  NdArray& rr = motion_array(s, "root_rot");
  for (int k = 0; k < 4; ++k) set_float(rr, 4 * 3 + k, get_float(rr, 4 * 3 + k) * 1.01f);
  EXPECT_NE(load_error(s).find("root_rot: quaternion at frame 3 has norm 1.01"), std::string::npos) << load_error(s);

  s = sfu_sections();
  NdArray& rr2 = motion_array(s, "root_rot");
  for (int k = 0; k < 4; ++k) set_float(rr2, 4 * 3 + k, get_float(rr2, 4 * 3 + k) * 1.0004f);
  test::ScratchDir dir;
  test::write_text(dir.file("drift.pkl"), parc_ms_bytes_from_sections(s));
  MotionFile f = read_parc_motion_file(dir.file("drift.pkl"), humanoid());
  EXPECT_NEAR(f.motion.root_rot[3].norm(), 1.0, 1e-12);
  // Float32 rounding drift (about 1e-7) is left alone so values stay bit for bit.
  MotionFile g = read_parc_motion_file(test::parc_dir() + "/cases/sfu/input.pkl", humanoid());
  EXPECT_EQ(static_cast<float>(g.motion.root_rot[3].x()), get_float(motion_array(s = sfu_sections(), "root_rot"), 12));
}

TEST(ParcMotionFile, UnknownLoopModeIsRejected) {
  PickleValue s = sfu_sections();
  for (size_t i = 0; i < s.dict_size(); ++i) {
    if (s.dict_key(i).as_string() == "motion_data") s.dict_value(i).set("loop_mode", PickleValue::string("BOUNCE"));
  }
  EXPECT_NE(load_error(s).find("motion_data.loop_mode: unknown loop_mode 'BOUNCE' (expected CLAMP or WRAP)"),
            std::string::npos) << load_error(s);
}

TEST(ParcMotionFile, WrongDtypeInsideMotionDataIsAnError) {
  // A float16 array is outside what the reader accepts; the nested pickle names its field.
  PickleValue s = sfu_sections();
  std::string bytes = parc_ms_bytes_from_sections(s);
  PickleValue root = read_pickle(bytes, "x");
  PickleValue motion = read_pickle(root.find("motion_data")->as_bytes(), "m");
  std::string inner = write_pickle(motion);
  const std::string f4 = std::string("\x8c\x02" "f4", 4);
  inner.replace(inner.find(f4), 4, std::string("\x8c\x02" "f2", 4));
  root.set("motion_data", PickleValue::bytes(inner));
  test::ScratchDir dir;
  test::write_text(dir.file("f2.pkl"), write_pickle(root));
  try {
    read_parc_motion_file(dir.file("f2.pkl"), humanoid());
    FAIL();
  } catch (const PickleError& e) {
    EXPECT_NE(std::string(e.what()).find("f2.pkl: motion_data: pickle error at byte"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("numpy dtype 'f2' is not supported"), std::string::npos) << e.what();
  }
}

TEST(ParcMotionFile, ConstraintOutsideTheMotionIsRejected) {
  PickleValue s = sfu_sections();
  for (size_t i = 0; i < s.dict_size(); ++i) {
    if (s.dict_key(i).as_string() != "misc_data") continue;
    PickleValue& lists = s.dict_value(i).dict_value(0);
    PickleValue& entry = lists.items()[11].items()[0];
    entry.set("end_frame_idx", PickleValue::integer(40));
  }
  EXPECT_NE(load_error(s).find("body constraints: body right_foot entry 0: frames 6..40 are not within 0..14"),
            std::string::npos) << load_error(s);
}

TEST(ParcMotionFile, ValuesBeyondFloat32AreRefusedNotWrittenAsInf) {
  MotionFile f = read_parc_motion_file(test::parc_dir() + "/cases/sfu/input.pkl", humanoid());
  f.motion.root_pos[2].x() = 1e39;
  try {
    parc_sections_from_motion_file(f, humanoid());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("motion_data.root_pos: value"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("at index 6 does not fit in float32"), std::string::npos) << e.what();
  }
  f.array_dtype = DType::kFloat64;  // a float64 file holds it
  EXPECT_NO_THROW(parc_sections_from_motion_file(f, humanoid()));
}

TEST(ParcMotionFile, OutputEqualToInputIsRefusedUnlessForced) {
  test::ScratchDir dir;
  const std::string path = dir.file("m.pkl");
  MotionFile f = read_parc_motion_file(test::parc_dir() + "/cases/sfu/input.pkl", humanoid());
  write_parc_motion_file(path, f, humanoid());
  WriteOptions options;
  options.inputs = {dir.path().string() + "/./m.pkl"};
  EXPECT_THROW(write_parc_motion_file(path, f, humanoid(), options), std::invalid_argument);
  options.force = true;
  EXPECT_NO_THROW(write_parc_motion_file(path, f, humanoid(), options));
}

}  // namespace
}  // namespace motionopt
