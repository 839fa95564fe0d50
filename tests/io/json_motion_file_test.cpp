#include "io/json_motion_file.h"

#include <stdexcept>

#include <gtest/gtest.h>

#include <functional>
#include <nlohmann/json.hpp>

#include "io/parc_motion_file.h"
#include "io/pickle_reader.h"
#include "tests/io/io_test_util.h"

namespace motionopt {
namespace {

void expect_same_content(const MotionFile& a, const MotionFile& b) {
  ASSERT_EQ(a.motion.num_frames(), b.motion.num_frames());
  for (int t = 0; t < a.motion.num_frames(); ++t) {
    EXPECT_EQ(a.motion.root_pos[t], b.motion.root_pos[t]);
    EXPECT_EQ(a.motion.root_rot[t].coeffs(), b.motion.root_rot[t].coeffs());
    for (size_t j = 0; j < a.motion.joint_rot[t].size(); ++j) {
      EXPECT_EQ(a.motion.joint_rot[t][j].coeffs(), b.motion.joint_rot[t][j].coeffs());
    }
  }
  EXPECT_EQ(a.motion.contacts, b.motion.contacts);
  EXPECT_EQ(a.motion.fps, b.motion.fps);
  EXPECT_EQ(a.motion.loop_mode, b.motion.loop_mode);
  ASSERT_EQ(a.terrain.has_value(), b.terrain.has_value());
  if (a.terrain) {
    EXPECT_EQ(a.terrain->heights, b.terrain->heights);
    EXPECT_EQ(a.terrain->maxmin, b.terrain->maxmin);
    EXPECT_EQ(a.terrain->min_point, b.terrain->min_point);
    EXPECT_EQ(a.terrain->dx, b.terrain->dx);
  }
  ASSERT_EQ(a.has_body_constraints, b.has_body_constraints);
  ASSERT_EQ(a.body_constraints.size(), b.body_constraints.size());
  for (size_t i = 0; i < a.body_constraints.size(); ++i) {
    ASSERT_EQ(a.body_constraints[i].size(), b.body_constraints[i].size());
    for (size_t k = 0; k < a.body_constraints[i].size(); ++k) {
      EXPECT_EQ(a.body_constraints[i][k].start_frame, b.body_constraints[i][k].start_frame);
      EXPECT_EQ(a.body_constraints[i][k].end_frame, b.body_constraints[i][k].end_frame);
      EXPECT_EQ(a.body_constraints[i][k].point, b.body_constraints[i][k].point);
    }
  }
}

TEST(JsonMotionFile, CaseJsonEqualsCasePickle) {
  for (const char* name : {"sfu", "teaser"}) {
    for (const char* stem : {"input", "parc_opt"}) {
      const std::string base = test::parc_dir() + "/cases/" + name + "/" + stem;
      SCOPED_TRACE(base);
      const MotionFile json = read_json_motion_file(base + ".json", test::humanoid());
      const MotionFile pkl = read_parc_motion_file(base + ".pkl", test::humanoid());
      expect_same_content(json, pkl);
    }
  }
}

TEST(JsonMotionFile, WrittenJsonHasTheCaseLayout) {
  const std::string base = test::parc_dir() + "/cases/sfu/input";
  const MotionFile f = read_parc_motion_file(base + ".pkl", test::humanoid());
  const std::string ours = json_from_motion_file(f, test::humanoid());
  // Same keys in the same order as PARC's dump, values as nested lists.
  EXPECT_EQ(ours.find("{\"misc_data\":{\"opt:body_constraints\":[[],"), 0u) << ours.substr(0, 80);
  EXPECT_NE(ours.find("\"motion_data\":{\"root_pos\":[[10.799199104309082,1.479589819908142,0.6779353022575378]"),
            std::string::npos);
  EXPECT_NE(ours.find("\"dx\":0.4000000059604645}}"), std::string::npos);
  expect_same_content(motion_file_from_json(ours, test::humanoid(), "ours"), f);
}

TEST(JsonMotionFile, OpaqueMiscThatJsonCannotHoldIsAnError) {
  MotionFile f = read_parc_motion_file(test::parc_dir() + "/cases/sfu/input.pkl", test::humanoid());
  f.misc_extra.set("blob", PickleValue::bytes("\x01\x02"));
  EXPECT_THROW(json_from_motion_file(f, test::humanoid()), std::invalid_argument);
  f.misc_extra = PickleValue::dict();
  f.misc_extra.set("text", PickleValue::string("bad \xff utf-8"));
  try {
    json_from_motion_file(f, test::humanoid());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cannot be written to JSON"), std::string::npos) << e.what();
  }
}

// Found by the fuzzer: a key holding a NUL once cut the error message short.
TEST(JsonMotionFile, ErrorsNameKeysWithControlCharactersReadably) {
  MotionFile f = read_parc_motion_file(test::parc_dir() + "/cases/sfu/input.pkl", test::humanoid());
  f.misc_extra.set(std::string("path_\0x", 7), PickleValue::bytes("\x01\x02"));
  try {
    json_from_motion_file(f, test::humanoid());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("path_\\x00x: bytes cannot be written to JSON"), std::string::npos) << e.what();
  }
}

// Our JSON of each case pickle is PARC's own JSON dump of it, value for value.
TEST(JsonMotionFile, OurJsonEqualsPARCsJsonOfTheSamePickle) {
  for (const char* name : {"sfu", "teaser"}) {
    for (const char* stem : {"input", "parc_opt"}) {
      const std::string base = test::parc_dir() + "/cases/" + name + "/" + stem;
      SCOPED_TRACE(base);
      const MotionFile f = read_parc_motion_file(base + ".pkl", test::humanoid());
      nlohmann::json ours = nlohmann::json::parse(json_from_motion_file(f, test::humanoid()));
      nlohmann::json theirs = nlohmann::json::parse(test::read_text(base + ".json"));
      if (f.misc_is_none) {
        // The pickle holds None; PARC's dump wrote {} for it, we keep null.
        EXPECT_TRUE(ours["misc_data"].is_null());
        EXPECT_TRUE(theirs["misc_data"].empty());
        ours.erase("misc_data");
        theirs.erase("misc_data");
      }
      EXPECT_TRUE(ours == theirs);
    }
  }
}

TEST(JsonMotionFile, BodyPointsRoundTrip) {
  const std::string path = test::parc_dir() + "/cases/sfu/body_points.json";
  const BodyPoints points = read_body_points_json(path, &test::humanoid());
  ASSERT_EQ(points.size(), 15u);
  size_t total = 0;
  for (const auto& body : points) total += body.size();
  EXPECT_GT(total, 100u);
  test::ScratchDir dir;
  write_body_points_json(dir.file("p.json"), points);
  EXPECT_EQ(read_body_points_json(dir.file("p.json")), points);
  ModelSpec spec = test::humanoid().spec();
  spec.bodies.pop_back();
  const Model fewer(spec);
  EXPECT_THROW(read_body_points_json(path, &fewer), std::invalid_argument);
}

TEST(JsonMotionFile, ConstraintsJsonEqualsTheMsConstraints) {
  for (const char* name : {"sfu", "teaser"}) {
    const std::string base = test::parc_dir() + "/cases/" + name;
    const MotionFile f = read_parc_motion_file(base + "/input.pkl", test::humanoid());
    const BodyConstraints c = read_body_constraints_json(base + "/constraints.json", test::humanoid(), f.motion.num_frames());
    ASSERT_EQ(c.size(), f.body_constraints.size());
    size_t total = 0;
    for (size_t b = 0; b < c.size(); ++b) {
      ASSERT_EQ(c[b].size(), f.body_constraints[b].size());
      for (size_t k = 0; k < c[b].size(); ++k) {
        EXPECT_EQ(c[b][k].start_frame, f.body_constraints[b][k].start_frame);
        EXPECT_EQ(c[b][k].end_frame, f.body_constraints[b][k].end_frame);
        EXPECT_EQ(c[b][k].point, f.body_constraints[b][k].point);
        ++total;
      }
    }
    EXPECT_GT(total, 0u);
    test::ScratchDir dir;
    write_body_constraints_json(dir.file("c.json"), c);
    const BodyConstraints back = read_body_constraints_json(dir.file("c.json"), test::humanoid());
    for (size_t b = 0; b < c.size(); ++b) {
      ASSERT_EQ(back[b].size(), c[b].size());
      for (size_t k = 0; k < c[b].size(); ++k) EXPECT_EQ(back[b][k].point, c[b][k].point);
    }
  }
}

// Our sole constraints (mesh feet) survive a constraints file; PARC's entries stay as they were.
TEST(JsonMotionFile, SoleConstraintsRoundTrip) {
  BodyConstraints c(test::humanoid().num_bodies());
  BodyConstraint plain;
  plain.start_frame = 0;
  plain.end_frame = 3;
  plain.point = Vec3(0.1, 0.2, 0.3);
  BodyConstraint sole = plain;
  sole.sole_points = {0, 4, 7};
  sole.sole_targets = {Vec3(1, 2, 3), Vec3(0.5, -0.25, 1e-3), Vec3(-1, 0, 0.125)};
  sole.sole_radius = 0.02;
  c[1] = {plain};
  c[2] = {sole};
  test::ScratchDir dir;
  write_body_constraints_json(dir.file("c.json"), c);
  const BodyConstraints back = read_body_constraints_json(dir.file("c.json"), test::humanoid());
  ASSERT_EQ(back[1].size(), 1u);
  EXPECT_TRUE(back[1][0].sole_points.empty());
  ASSERT_EQ(back[2].size(), 1u);
  EXPECT_EQ(back[2][0].sole_points, sole.sole_points);
  EXPECT_EQ(back[2][0].sole_targets, sole.sole_targets);
  EXPECT_EQ(back[2][0].sole_radius, sole.sole_radius);
  EXPECT_EQ(back[2][0].point, sole.point);

  auto error_with = [&](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json lists = nlohmann::json::parse(test::read_text(dir.file("c.json")));
    edit(lists[2][0]);
    test::write_text(dir.file("bad.json"), lists.dump());
    try {
      read_body_constraints_json(dir.file("bad.json"), test::humanoid());
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_with([](nlohmann::json& e) { e.erase("sole_radius"); }).find("sole_radius: missing"),
            std::string::npos);
  EXPECT_NE(error_with([](nlohmann::json& e) { e["sole_targets"].erase(0); }).find("as many sole_targets"),
            std::string::npos);
  EXPECT_NE(error_with([](nlohmann::json& e) { e["sole_points"][1] = -2; }).find("sole_points[1]"),
            std::string::npos);
  EXPECT_NE(error_with([](nlohmann::json& e) { e["sole_radius"] = -1.0; }).find("sole_radius"),
            std::string::npos);
  EXPECT_NE(error_with([](nlohmann::json& e) { e["sole_targets"][2] = {1, 2}; }).find("sole_targets[2]"),
            std::string::npos);
}

std::string error_of(const std::string& text) {
  try {
    motion_file_from_json(text, test::humanoid(), "bad.json");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

TEST(JsonMotionFile, MalformedJsonIsRejectedWithFileAndField) {
  EXPECT_NE(error_of("{\"motion_data\": [1,").find("bad.json: invalid JSON"), std::string::npos);
  EXPECT_NE(error_of("[]").find("bad.json: motion_data: missing"), std::string::npos);
  EXPECT_NE(error_of(std::string(500, '[') + std::string(500, ']')).find("bad.json"), std::string::npos);
  std::string deep = "{\"motion_data\": {\"root_pos\": " + std::string(300, '[') + std::string(300, ']') + "}}";
  EXPECT_NE(error_of(deep).find("JSON nested deeper than 100 levels"), std::string::npos) << error_of(deep);
  EXPECT_NE(error_of("{\"motion_data\": {\"root_pos\": [[0, 0, 1]], \"root_rot\": [[0, 0, 0, 1]]}}")
                .find("bad.json: motion_data.joint_rot: missing"),
            std::string::npos);
  EXPECT_NE(error_of("{\"motion_data\": {\"root_pos\": [[0, 0, 1, 2]]}}")
                .find("bad.json: motion_data.root_pos: expected shape (any, 3) (frames, xyz), got (1, 4)"),
            std::string::npos);
}

// 2^32 and 2^32 + 1 would wrap to frames 0 and 1 in an int: refused, not read as those.
TEST(JsonMotionFile, FrameIndicesBeyondIntAreRejected) {
  const std::string base = test::parc_dir() + "/cases/sfu";
  const MotionFile f = read_parc_motion_file(base + "/input.pkl", test::humanoid());
  const nlohmann::json wide = {{"start_frame_idx", 4294967296LL},
                               {"end_frame_idx", 4294967297LL},
                               {"constraint_point", {0.0, 0.0, 0.0}}};

  nlohmann::json ms = nlohmann::json::parse(json_from_motion_file(f, test::humanoid()));
  ms["misc_data"]["opt:body_constraints"][1] = nlohmann::json::array({wide});
  const std::string ms_error = error_of(ms.dump());
  EXPECT_NE(ms_error.find("bad.json: misc_data.opt:body_constraints[1]"), std::string::npos)
      << ms_error;
  EXPECT_NE(ms_error.find("expected a frame index, got 4294967296"), std::string::npos)
      << ms_error;

  nlohmann::json lists = nlohmann::json::array();
  for (int b = 0; b < test::humanoid().num_bodies(); ++b) lists.push_back(nlohmann::json::array());
  lists[1].push_back({{"start_frame", 4294967296LL},
                      {"end_frame", 4294967297LL},
                      {"point", {0.0, 0.0, 0.0}}});
  test::ScratchDir dir;
  test::write_text(dir.file("c.json"), lists.dump());
  try {
    read_body_constraints_json(dir.file("c.json"), test::humanoid(), f.motion.num_frames());
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("start_frame: expected a frame index, got 4294967296"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace motionopt
