#include "io/motion_file.h"

#include <cstring>
#include <stdexcept>

#include <gtest/gtest.h>

#include "io/json_motion_file.h"
#include "io/mimickit_file.h"
#include "io/parc_motion_file.h"
#include "io/pickle_reader.h"
#include "io/pickle_writer.h"
#include "tests/io/io_test_util.h"

namespace motionopt {
namespace {

std::vector<std::string> ms_files() {
  const std::string d = test::parc_dir();
  return {d + "/motions/sfu.pkl", d + "/motions/TEASER_TERRAIN.pkl", d + "/cases/sfu/input.pkl",
          d + "/cases/sfu/parc_opt.pkl", d + "/cases/teaser/input.pkl", d + "/cases/teaser/parc_opt.pkl"};
}

// Sections equal value for value (dtypes included); misc keys in any order.
void expect_same_sections(const PickleValue& a, const PickleValue& b) {
  for (const char* key : {"motion_data", "terrain_data"}) {
    EXPECT_TRUE(*a.find(key) == *b.find(key)) << key;
  }
  const PickleValue& ma = *a.find("misc_data");
  const PickleValue& mb = *b.find("misc_data");
  ASSERT_EQ(ma.kind(), mb.kind());
  if (!ma.is(PickleKind::kDict)) return;
  ASSERT_EQ(ma.dict_size(), mb.dict_size());
  for (size_t i = 0; i < ma.dict_size(); ++i) {
    const PickleValue* other = mb.find(ma.dict_key(i).as_string());
    ASSERT_NE(other, nullptr);
    EXPECT_TRUE(ma.dict_value(i) == *other) << ma.dict_key(i).as_string();
  }
}

TEST(MotionFile, DetectsFormatsByExtensionAndKeys) {
  const Model& model = test::humanoid();
  test::ScratchDir dir;
  const MotionFile f = read_motion_file(test::parc_dir() + "/cases/sfu/input.pkl", model);
  write_motion_file(dir.file("a.pkl"), f, model);
  write_motion_file(dir.file("b.json"), f, model);
  write_motion_file(dir.file("c.pkl"), f, model, MotionFileFormat::kMimicKit);
  write_motion_file(dir.file("d.data"), f, model, MotionFileFormat::kJson);
  EXPECT_EQ(detect_motion_file_format(dir.file("a.pkl")), MotionFileFormat::kParcMs);
  EXPECT_EQ(detect_motion_file_format(dir.file("b.json")), MotionFileFormat::kJson);
  EXPECT_EQ(detect_motion_file_format(dir.file("c.pkl")), MotionFileFormat::kMimicKit);
  EXPECT_EQ(detect_motion_file_format(dir.file("d.data")), MotionFileFormat::kJson);
  EXPECT_TRUE(read_motion_file(dir.file("c.pkl"), model).exact_frames.has_value());
  EXPECT_EQ(read_motion_file(dir.file("b.json"), model).motion.root_pos, f.motion.root_pos);
  test::write_text(dir.file("other.pkl"), write_pickle(PickleValue::list()));
  EXPECT_THROW(detect_motion_file_format(dir.file("other.pkl")), std::invalid_argument);
  // Reading with kAuto detects from the same bytes it reads.
  for (const char* name : {"a.pkl", "d.data"}) {
    const MotionFile g = read_motion_file(dir.file(name), model);
    EXPECT_EQ(g.motion.root_pos, f.motion.root_pos) << name;
    EXPECT_EQ(g.source, dir.file(name));
  }
  EXPECT_FALSE(read_motion_file(dir.file("a.pkl"), model).exact_frames.has_value());
  // JSON that starts with a tab or a Windows line end is JSON too.
  for (const std::string lead : {"\t", "\r\n"}) {
    test::write_text(dir.file("e.data"), lead + test::read_text(dir.file("d.data")));
    EXPECT_EQ(detect_motion_file_format(dir.file("e.data")), MotionFileFormat::kJson);
    EXPECT_EQ(read_motion_file(dir.file("e.data"), model).motion.root_pos, f.motion.root_pos);
  }
  EXPECT_THROW(read_motion_file(dir.file("other.pkl"), model), std::invalid_argument);
}

TEST(MotionFile, MsToJsonToMsKeepsEveryValueBitForBit) {
  const Model& model = test::humanoid();
  test::ScratchDir dir;
  for (const std::string& path : ms_files()) {
    SCOPED_TRACE(path);
    const MotionFile f = read_motion_file(path, model);
    write_motion_file(dir.file("m.json"), f, model);
    const MotionFile j = read_motion_file(dir.file("m.json"), model);
    EXPECT_EQ(j.array_dtype, DType::kFloat32);
    write_motion_file(dir.file("m.pkl"), j, model);
    expect_same_sections(parc_sections_from_ms_bytes(read_file_bytes(path), path),
                         parc_sections_from_ms_bytes(read_file_bytes(dir.file("m.pkl")), "m.pkl"));
  }
}

// MimicKit frames built from a real motion, as MimicKit would save them (float32 values).
PickleValue mimickit_from_sfu(const Model& model) {
  MotionFile f = read_motion_file(test::parc_dir() + "/cases/sfu/input.pkl", model);
  PickleValue root = mimickit_from_motion_file(f, model);
  for (PickleValue& row : root.dict_value(2).items()) {
    for (PickleValue& v : row.items()) v = PickleValue::floating(static_cast<float>(v.as_number()));
  }
  return root;
}

TEST(MotionFile, MimicKitToMsToMimicKitKeepsEveryValueBitForBit) {
  const Model& model = test::humanoid();
  test::ScratchDir dir;
  const PickleValue original = mimickit_from_sfu(model);
  test::write_text(dir.file("mk.pkl"), write_pickle(original));
  const MotionFile mk = read_motion_file(dir.file("mk.pkl"), model);
  write_motion_file(dir.file("ms.pkl"), mk, model, MotionFileFormat::kParcMs);
  const MotionFile ms = read_motion_file(dir.file("ms.pkl"), model);
  EXPECT_EQ(detect_motion_file_format(dir.file("ms.pkl")), MotionFileFormat::kParcMs);
  write_motion_file(dir.file("back.pkl"), ms, model, MotionFileFormat::kMimicKit);
  EXPECT_TRUE(read_pickle_file(dir.file("back.pkl")) == original);
  // Through JSON as well.
  write_motion_file(dir.file("ms.json"), ms, model);
  write_motion_file(dir.file("back2.pkl"), read_motion_file(dir.file("ms.json"), model), model,
                    MotionFileFormat::kMimicKit);
  EXPECT_TRUE(read_pickle_file(dir.file("back2.pkl")) == original);
}

TEST(MotionFile, EditedMotionDoesNotReuseStaleMimicKitFrames) {
  const Model& model = test::humanoid();
  test::ScratchDir dir;
  test::write_text(dir.file("mk.pkl"), write_pickle(mimickit_from_sfu(model)));
  MotionFile mk = read_motion_file(dir.file("mk.pkl"), model);
  EXPECT_TRUE(exact_frames_match(model, mk));
  mk.motion.root_pos[4].z() += 0.25;
  EXPECT_FALSE(exact_frames_match(model, mk));
  write_motion_file(dir.file("edited.pkl"), mk, model, MotionFileFormat::kMimicKit);
  const MotionFile back = read_motion_file(dir.file("edited.pkl"), model);
  EXPECT_EQ(back.motion.root_pos[4].z(), mk.motion.root_pos[4].z());
  // ...and the ms file carries no stale frames either.
  write_motion_file(dir.file("edited_ms.pkl"), mk, model);
  EXPECT_FALSE(read_motion_file(dir.file("edited_ms.pkl"), model).exact_frames.has_value());
}

// Python's pickle + numpy load what we write and find the values of the originals.
TEST(MotionFile, PythonReadsOurFilesAsTheOriginals) {
  MOTIONOPT_REQUIRE_PYTHON_NUMPY();
  const Model& model = test::humanoid();
  test::ScratchDir dir;
  std::string pairs;
  int n = 0;
  for (const std::string& path : ms_files()) {
    const std::string ours = dir.file("ours" + std::to_string(n++) + ".pkl");
    write_motion_file(ours, read_motion_file(path, model), model);
    pairs += "('" + path + "', '" + ours + "'),";
  }
  const std::string mk_path = dir.file("mk.pkl");
  write_motion_file(mk_path, read_motion_file(ms_files()[2], model), model, MotionFileFormat::kMimicKit);
  const std::string script = "PAIRS = [" + pairs + "]\nMK = '" + mk_path + "'\n" + R"PY(
import pickle, numpy as np, sys
def same(a, b, where):
    if isinstance(a, np.ndarray):
        ok = isinstance(b, np.ndarray) and a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()
        if not ok: print('MISMATCH', where, type(b)); sys.exit(1)
        return
    if type(a) != type(b): print('TYPE', where, type(a), type(b)); sys.exit(1)
    if isinstance(a, dict):
        if set(a) != set(b): print('KEYS', where, set(a) ^ set(b)); sys.exit(1)
        for k in a: same(a[k], b[k], where + '.' + str(k))
    elif isinstance(a, (list, tuple)):
        if len(a) != len(b): print('LEN', where); sys.exit(1)
        for i, (x, y) in enumerate(zip(a, b)): same(x, y, where + '[%d]' % i)
    elif a != b: print('VALUE', where, a, b); sys.exit(1)
for orig, ours in PAIRS:
    o = pickle.load(open(orig, 'rb')); w = pickle.load(open(ours, 'rb'))
    if set(o) != set(w): print('OUTER KEYS', ours); sys.exit(1)
    for k in o:
        a = None if o[k] is None else pickle.loads(o[k])
        b = None if w[k] is None else pickle.loads(w[k])
        same(a, b, ours + ':' + k)
mk = pickle.load(open(MK, 'rb'))
assert set(mk) == {'loop_mode', 'fps', 'frames'}, mk.keys()
assert mk['loop_mode'] == 0 and mk['fps'] == 30
assert isinstance(mk['frames'], list) and all(isinstance(v, float) for v in mk['frames'][0])
assert np.array(mk['frames']).shape == (15, 34)
print('OK')
)PY";
  std::string out;
  EXPECT_EQ(test::run_python(dir, script, &out), 0) << out;
  EXPECT_NE(out.find("OK"), std::string::npos) << out;
}

TEST(MotionFile, WriteRefusesToOverwriteItsInput) {
  const Model& model = test::humanoid();
  test::ScratchDir dir;
  const std::string path = dir.file("m.json");
  const MotionFile f = read_motion_file(test::parc_dir() + "/cases/sfu/input.pkl", model);
  write_motion_file(path, f, model);
  WriteOptions options;
  options.inputs = {path};
  for (MotionFileFormat format : {MotionFileFormat::kJson, MotionFileFormat::kParcMs, MotionFileFormat::kMimicKit}) {
    EXPECT_THROW(write_motion_file(path, f, model, format, options), std::invalid_argument);
  }
  options.force = true;
  EXPECT_NO_THROW(write_motion_file(path, f, model, MotionFileFormat::kJson, options));
}

}  // namespace
}  // namespace motionopt
