#include "io/pickle_reader.h"

#include <cmath>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>

#include "io/pickle_writer.h"
#include "tests/io/io_test_util.h"

namespace motionopt {
namespace {

std::string bytes(const char* s, size_t n) { return std::string(s, n); }
#define B(lit) bytes(lit, sizeof(lit) - 1)

std::string u8(unsigned v) { return std::string(1, static_cast<char>(v)); }
std::string le32(uint32_t v) {
  std::string s;
  for (int i = 0; i < 4; ++i) s += static_cast<char>((v >> (8 * i)) & 0xff);
  return s;
}
std::string le64(uint64_t v) {
  std::string s;
  for (int i = 0; i < 8; ++i) s += static_cast<char>((v >> (8 * i)) & 0xff);
  return s;
}
std::string short_str(const std::string& s) { return "\x8c" + u8(s.size()) + s; }
std::string short_bytes(const std::string& s) { return "C" + u8(s.size()) + s; }

// A numpy array pickle in numpy's own layout with each piece replaceable.
std::string array_pickle(const std::string& dtype_code, const std::string& order,
                         const std::string& shape_ops, const std::string& data) {
  return "\x80\x04" + short_str("numpy.core.multiarray") + short_str("_reconstruct") + "\x93" +
         short_str("numpy") + short_str("ndarray") + "\x93" + "K" + u8(0) + "\x85" +
         short_bytes("b") + "\x87R(K\x01" + shape_ops + short_str("numpy") + short_str("dtype") +
         "\x93" + short_str(dtype_code) + "\x89\x88\x87R(K\x03" + short_str(order) +
         B("NNNJ\xff\xff\xff\xffJ\xff\xff\xff\xffK\x00tb\x89") + "B" + le32(data.size()) + data +
         "tb.";
}

TEST(PickleReader, ScalarsAndContainersFromHandWrittenBytes) {
  // {'a': [1, -2, 3.5, True, None], 'b': (b'xy', 'z')} with a LONG1 and a memo reference.
  std::string p = "\x80\x04}\x94(" + short_str("a") + "](K\x01\x8a\x01\xfe" +
                  B("G\x40\x0c\x00\x00\x00\x00\x00\x00") + "\x88Ne" + short_str("b") +
                  short_bytes("xy") + short_str("z") + "\x86u.";
  PickleValue v = read_pickle(p, "hand");
  ASSERT_TRUE(v.is(PickleKind::kDict));
  ASSERT_EQ(v.dict_size(), 2u);
  const auto& a = v.find("a")->items();
  ASSERT_EQ(a.size(), 5u);
  EXPECT_EQ(a[0].as_int(), 1);
  EXPECT_EQ(a[1].as_int(), -2);
  EXPECT_EQ(a[2].as_number(), 3.5);
  EXPECT_TRUE(a[3].as_bool());
  EXPECT_TRUE(a[4].is_none());
  const PickleValue& b = *v.find("b");
  ASSERT_TRUE(b.is(PickleKind::kTuple));
  EXPECT_EQ(b.items()[0].as_bytes(), "xy");
  EXPECT_EQ(b.items()[1].as_string(), "z");
}

TEST(PickleReader, MemoSharesContainersFilledAfterThePut) {
  // l = []; memo it; append 7 to it; then [l-ref, l-ref]: both must see the 7.
  std::string p = B("\x80\x04](]\x94K\x07" "ah\x00" "e.");
  PickleValue v = read_pickle(p, "memo");
  ASSERT_EQ(v.items().size(), 2u);
  for (const auto& inner : v.items()) {
    ASSERT_EQ(inner.items().size(), 1u);
    EXPECT_EQ(inner.items()[0].as_int(), 7);
  }
}

TEST(PickleReader, DuplicateDictKeysKeepTheLastValueLikePython) {
  std::string p = "\x80\x04}(" + short_str("k") + "K\x01" + short_str("k") + "K\x02u.";
  PickleValue v = read_pickle(p, "dup");
  ASSERT_EQ(v.dict_size(), 1u);
  EXPECT_EQ(v.find("k")->as_int(), 2);
}

TEST(PickleReader, NumpyArrayFromNumpyLayout) {
  float values[6] = {1.5f, -2.0f, 3.25f, 0.0f, 1e-7f, 7.0f};
  std::string data(reinterpret_cast<const char*>(values), sizeof values);
  PickleValue v = read_pickle(array_pickle("f4", "<", "K\x02K\x03\x86", data), "array");
  const NdArray& a = v.as_array();
  EXPECT_EQ(a.dtype, DType::kFloat32);
  EXPECT_EQ(a.shape, (std::vector<int64_t>{2, 3}));
  EXPECT_EQ(a.data, data);
  std::vector<double> d = a.to_doubles();
  for (int i = 0; i < 6; ++i) EXPECT_EQ(d[i], static_cast<double>(values[i]));
}

TEST(PickleReader, FortranOrderIsReorderedToCOrder) {
  NdArray a;
  a.dtype = DType::kInt32;
  a.shape = {2, 3};
  a.fortran_order = true;
  // Column-major storage of [[0, 1, 2], [3, 4, 5]].
  int32_t storage[6] = {0, 3, 1, 4, 2, 5};
  a.data.assign(reinterpret_cast<const char*>(storage), sizeof storage);
  std::vector<int64_t> c = a.to_int64();
  EXPECT_EQ(c, (std::vector<int64_t>{0, 1, 2, 3, 4, 5}));
}

// Python's own pickles of one structure at every protocol we support read the same.
TEST(PickleReader, ReadsWhatCPythonWritesAtProtocols2To5) {
  MOTIONOPT_REQUIRE_PYTHON_NUMPY();
  test::ScratchDir dir;
  const std::string script = R"PY(
import pickle, numpy as np, sys
class BodyConstraint:
    pass
bc = BodyConstraint(); bc.start_frame_idx = 3; bc.end_frame_idx = 5
bc.constraint_point = np.array([1.0, 2.0, 3.0], dtype=np.float32)
shared = [1, 2]
obj = {
  'ints': [0, 1, -1, 255, 256, 65535, 65536, -2**31, 2**31, 2**63 - 1, -2**63],
  'floats': [0.5, -1e300, float('inf'), 1.0 / 3.0],
  'flags': [True, False, None],
  'text': 'h\u00e9llo \u2603', 'surrogate': '\ud800', 'long_text': 'x' * 300, 'raw': bytes(range(256)) * 2,
  'tuples': (1, (2, 3), (), (4,), (5, 6, 7, 8)),
  'shared': [shared, shared],
  'f4': np.arange(6, dtype=np.float32).reshape(2, 3) / 7,
  'f8_fortran': np.asfortranarray(np.arange(6, dtype=np.float64).reshape(3, 2) * 1.5),
  'i1': np.array([-128, 127], dtype=np.int8), 'i2': np.array([-3], dtype=np.int16),
  'i4': np.array([[1], [-2]], dtype=np.int32), 'i8': np.array([2**62], dtype=np.int64),
  'u1': np.array([0, 255], dtype=np.uint8), 'b1': np.array([True, False, True]),
  'zero_d': np.array(2.5, dtype=np.float32), 'empty': np.zeros((0, 3), dtype=np.float32),
  'scalar_f4': np.float32(1.25), 'scalar_i8': np.int64(-7),
  'constraint': bc,
}
for proto in (2, 3, 4, 5):
    with open(sys.argv[0] + '.p%d' % proto, 'wb') as f:
        pickle.dump(obj, f, protocol=proto)
)PY";
  std::string out;
  ASSERT_EQ(test::run_python(dir, script, &out), 0) << out;
  std::vector<PickleValue> values;
  for (int proto = 2; proto <= 5; ++proto) {
    const std::string path = dir.file("script.py.p" + std::to_string(proto));
    values.push_back(read_pickle_file(path));
  }
  for (int i = 1; i < 4; ++i) EXPECT_TRUE(values[i] == values[0]) << "protocol " << i + 2;
  const PickleValue& v = values[2];
  const auto& ints = v.find("ints")->items();
  ASSERT_EQ(ints.size(), 11u);
  EXPECT_EQ(ints[7].as_int(), -2147483648LL);
  EXPECT_EQ(ints[8].as_int(), 2147483648LL);
  EXPECT_EQ(ints[9].as_int(), std::numeric_limits<int64_t>::max());
  EXPECT_EQ(ints[10].as_int(), std::numeric_limits<int64_t>::min());
  EXPECT_EQ(v.find("floats")->items()[3].as_number(), 1.0 / 3.0);
  EXPECT_TRUE(std::isinf(v.find("floats")->items()[2].as_number()));
  EXPECT_EQ(v.find("text")->as_string(), "h\xc3\xa9llo \xe2\x98\x83");
  EXPECT_EQ(v.find("surrogate")->as_string(), "\xed\xa0\x80");
  EXPECT_EQ(v.find("raw")->as_bytes().size(), 512u);
  EXPECT_EQ(v.find("tuples")->items().size(), 5u);
  EXPECT_EQ(v.find("shared")->items()[1].items()[1].as_int(), 2);

  const NdArray& f4 = v.find("f4")->as_array();
  ASSERT_EQ(f4.dtype, DType::kFloat32);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(f4.to_doubles()[i], static_cast<double>(static_cast<float>(i) / 7.0f));
  }
  const NdArray& f8 = v.find("f8_fortran")->as_array();
  EXPECT_EQ(f8.shape, (std::vector<int64_t>{3, 2}));
  for (int i = 0; i < 6; ++i) EXPECT_EQ(f8.to_doubles()[i], i * 1.5);
  EXPECT_EQ(v.find("i1")->as_array().to_int64(), (std::vector<int64_t>{-128, 127}));
  EXPECT_EQ(v.find("i4")->as_array().to_int64(), (std::vector<int64_t>{1, -2}));
  EXPECT_EQ(v.find("i8")->as_array().to_int64(), (std::vector<int64_t>{int64_t{1} << 62}));
  EXPECT_EQ(v.find("u1")->as_array().to_int64(), (std::vector<int64_t>{0, 255}));
  EXPECT_EQ(v.find("b1")->as_array().to_int64(), (std::vector<int64_t>{1, 0, 1}));
  EXPECT_EQ(v.find("zero_d")->as_array().ndim(), 0);
  EXPECT_EQ(v.find("zero_d")->as_array().to_doubles()[0], 2.5);
  EXPECT_EQ(v.find("empty")->as_array().shape, (std::vector<int64_t>{0, 3}));
  EXPECT_TRUE(v.find("scalar_f4")->as_array().is_scalar);
  EXPECT_EQ(v.find("scalar_f4")->as_array().to_doubles()[0], 1.25);
  EXPECT_EQ(v.find("scalar_i8")->as_array().to_int64()[0], -7);
  const PickleValue& bc = *v.find("constraint");
  ASSERT_TRUE(bc.is(PickleKind::kObject));
  EXPECT_EQ(bc.object_name(), "BodyConstraint");
  EXPECT_EQ(bc.object_state().find("end_frame_idx")->as_int(), 5);
  EXPECT_EQ(bc.object_state().find("constraint_point")->as_array().to_doubles()[2], 3.0);
}

TEST(PickleReader, ClassesOutsideTheAllowListAreRefusedByName) {
  std::string p = "\x80\x04" + short_str("__main__") + short_str("BodyConstraint") + "\x93)\x81}b.";
  EXPECT_NO_THROW(read_pickle(p, "obj"));
  PickleReadOptions strict;
  strict.object_classes = {"parc.BodyConstraint"};
  try {
    read_pickle(p, "obj", strict);
    FAIL() << "expected an error";
  } catch (const PickleError& e) {
    EXPECT_NE(std::string(e.what()).find("'__main__.BodyConstraint' is not allowed"), std::string::npos) << e.what();
  }
}

// Found by the fuzzer: a module name with a NUL byte must not pass as a class name.
TEST(PickleReader, GlobalNamesWithControlCharactersOrSpacesAreRefused) {
  for (const std::string& module : {std::string("__m\x05\x00_", 6), std::string("__main__ "), std::string()}) {
    std::string p = "\x80\x04" + short_str(module) + short_str("BodyConstraint") + "\x93)\x81}b.";
    try {
      read_pickle(p, "obj");
      FAIL() << "expected an error for module of " << module.size() << " bytes";
    } catch (const PickleError& e) {
      EXPECT_NE(std::string(e.what()).find("control character or space"), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\0'), std::string::npos);
    }
  }
}

struct Hostile {
  const char* name;
  std::string data;
  const char* message;  // expected part of the error text
  long offset;          // expected byte offset, -1: not checked
};

std::vector<Hostile> hostile_corpus() {
  float f6[6] = {};
  const std::string data24(reinterpret_cast<const char*>(f6), sizeof f6);
  std::vector<Hostile> c;
  c.push_back({"empty", "", "truncated pickle: no STOP opcode", 0});
  c.push_back({"only_proto", "\x80\x04", "no STOP opcode", 2});
  c.push_back({"truncated_binint", B("\x80\x04J\x01\x02"), "truncated BININT: needs 4 bytes, 2 remain", 3});
  {
    const std::string full = array_pickle("f4", "<", "K\x02K\x03\x86", data24);
    c.push_back({"truncated_in_array_data", full.substr(0, full.size() - 10),
                 "BINBYTES declares 24 bytes but only 17 remain", -1});
  }
  c.push_back({"lying_binunicode", "\x80\x04X" + le32(0x7fffffff) + "abc.",
               "BINUNICODE declares 2147483647 bytes but only 4 remain", 3});
  c.push_back({"lying_binbytes8", "\x80\x04\x8e" + le64(uint64_t{1} << 62) + "xyz.",
               "BINBYTES8 declares 4611686018427387904 bytes", 3});
  c.push_back({"lying_bytearray8", "\x80\x05\x96" + le64(~uint64_t{0}) + ".", "BYTEARRAY8 declares", 3});
  c.push_back({"lying_frame", "\x80\x04\x95" + le64(1000000) + "N.", "FRAME declares 1000000 bytes", 3});
  c.push_back({"os_system_global", B("\x80\x02" "cos\nsystem\nX\x02\x00\x00\x00lsR."),
               "global 'os.system' is not allowed", 2});
  c.push_back({"builtins_eval_stack_global",
               "\x80\x04" + short_str("builtins") + short_str("eval") + "\x93" + short_str("1") + "\x85R.",
               "global 'builtins.eval' is not allowed", 18});
  c.push_back({"subprocess_in_nested_dict",
               "\x80\x04}(" + short_str("x") + short_str("subprocess") + short_str("Popen") + "\x93u.",
               "global 'subprocess.Popen' is not allowed", -1});
  c.push_back({"memo_get_out_of_range", B("\x80\x04N\x94h\x05."),
               "memo index 5 is not defined (the memo holds 1 entries)", 4});
  c.push_back({"long_binget_huge", B("\x80\x04j\xff\xff\xff\xff."), "memo index 4294967295", 2});
  {
    std::string deep = "\x80\x04" + std::string(5000, ']') + std::string(4999, 'a') + ".";
    // The 102nd list (offset 2 + 101) is the first one too deep.
    c.push_back({"deep_nesting", deep, "nesting deeper than 100 levels", 103});
  }
  c.push_back({"self_containing_list", B("\x80\x04]\x94h\x00" "a."), "recursive structure", 2});
  {
    // Each list holds its predecessor twice: 2^40 values once expanded.
    std::string laughs = "\x80\x04]\x94";
    for (int i = 0; i < 40; ++i) laughs += "](h" + u8(i) + "h" + u8(i) + "e\x94";
    c.push_back({"billion_laughs", laughs + ".", "expands to too many values", -1});
  }
  c.push_back({"shape_disagrees_with_bytes",
               array_pickle("f4", "<", "K\x02K\x04\x86", data24),
               "numpy array shape (2, 4) of float32 needs 32 bytes, the data holds 24", -1});
  c.push_back({"shape_overflows",
               array_pickle("f4", "<", "\x8a\x08" + le64(uint64_t{1} << 62) + "\x8a\x08" + le64(uint64_t{1} << 62) + "\x86", data24),
               "is too large, the data holds 24", -1});
  c.push_back({"negative_dimension", array_pickle("f4", "<", "J\xfe\xff\xff\xff\x85", data24),
               "numpy array dimension -2 is negative", -1});
  c.push_back({"complex_dtype", array_pickle("c16", "<", "K\x03\x85", data24 + data24),
               "numpy dtype 'c16' is not supported", -1});
  c.push_back({"object_dtype", array_pickle("O8", "|", "K\x03\x85", data24), "numpy dtype 'O8' is not supported", -1});
  c.push_back({"big_endian", array_pickle("f4", ">", "K\x06\x85", data24), "big-endian numpy dtype", -1});
  c.push_back({"protocol_6", B("\x80\x06N."), "pickle protocol 6 is not supported", 0});
  c.push_back({"append_to_dict", B("\x80\x04}K\x01" "a."), "APPEND target must be a list, got a dict", 5});
  c.push_back({"tuple_without_mark", B("\x80\x04K\x01t."), "TUPLE: no MARK on the stack", 4});
  c.push_back({"reduce_underflow", B("\x80\x04R."), "REDUCE: stack underflow", 2});
  c.push_back({"stop_on_empty_stack", B("\x80\x04."), "STOP with an empty stack", 2});
  c.push_back({"long1_too_wide", B("\x80\x04\x8a\x09\x01\x02\x03\x04\x05\x06\x07\x08\x09."),
               "integer of 9 bytes does not fit in 64 bits", 3});
  c.push_back({"odd_setitems", "\x80\x04}(" + short_str("k") + "u.", "SETITEMS with an odd number of items", -1});
  c.push_back({"codecs_other_encoding",
               "\x80\x02" "c_codecs\nencode\n" + short_str("x") + short_str("rot13") + "\x86R.",
               "_codecs.encode with encoding 'rot13' is not supported", -1});
  c.push_back({"newobj_ndarray",
               "\x80\x04" + short_str("numpy") + short_str("ndarray") + "\x93)\x81.",
               "NEWOBJ of 'numpy.ndarray' is not supported", -1});
  c.push_back({"bare_global_value", "\x80\x04" + short_str("numpy") + short_str("dtype") + "\x93.",
               "global 'numpy.dtype' appears as a value", 16});
  c.push_back({"array_never_built",
               "\x80\x04" + short_str("numpy.core.multiarray") + short_str("_reconstruct") + "\x93" +
                   short_str("numpy") + short_str("ndarray") + B("\x93K\x00\x85") + short_bytes("b") + "\x87R.",
               "never given its state", -1});
  c.push_back({"out_of_band_buffer", B("\x80\x05\x97."), "unsupported opcode 0x97 (NEXT_BUFFER", 2});
  c.push_back({"set", B("\x80\x04\x8f."), "unsupported opcode 0x8f (EMPTY_SET)", 2});
  c.push_back({"persistent_id", B("\x80\x04N" "Q."), "unsupported opcode 0x51 (BINPERSID)", 3});
  c.push_back({"build_on_int", B("\x80\x04K\x01}b."), "BUILD on a int is not supported", 5});
  c.push_back({"invalid_utf8_str", "\x80\x04" + short_str("ab\x83") + ".", "SHORT_BINUNICODE holds invalid UTF-8", 6});
  c.push_back({"overlong_utf8_str", "\x80\x04" + short_str("\xc0\xaf") + ".", "holds invalid UTF-8", 4});
  c.push_back({"global_without_newline", B("\x80\x02" "cos\nsyst"), "truncated GLOBAL name: no newline", -1});
  return c;
}

TEST(PickleReader, HostileCorpusIsRejectedWithOffsetAndReason) {
  const std::vector<Hostile> corpus = hostile_corpus();
  ASSERT_GE(corpus.size(), 20u);
  for (const Hostile& h : corpus) {
    SCOPED_TRACE(h.name);
    try {
      read_pickle(h.data, std::string("corpus/") + h.name);
      ADD_FAILURE() << h.name << ": no error";
    } catch (const PickleError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(h.message), std::string::npos) << what;
      EXPECT_NE(what.find(std::string("corpus/") + h.name + ": pickle error at byte "), std::string::npos) << what;
      if (h.offset >= 0) {
        EXPECT_EQ(e.offset(), static_cast<size_t>(h.offset)) << what;
      }
      EXPECT_LE(e.offset(), h.data.size());
    }
  }
}

// Every prefix of a valid pickle is an error, never a crash or a partial value.
TEST(PickleReader, EveryTruncationOfAValidPickleIsAnError) {
  PickleValue v = PickleValue::dict();
  v.set("arr", PickleValue::array(NdArray::from_doubles(DType::kFloat32, {2, 2}, {1, 2, 3, 4})));
  v.set("list", PickleValue::list({PickleValue::integer(-5), PickleValue::string("abc")}));
  const std::string full = write_pickle(v);
  ASSERT_TRUE(read_pickle(full, "full") == v);
  for (size_t n = 0; n < full.size(); ++n) {
    EXPECT_THROW(read_pickle(full.substr(0, n), "prefix"), PickleError) << n;
  }
}

}  // namespace
}  // namespace motionopt
