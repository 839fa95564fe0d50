#include "io/pickle_writer.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "io/pickle_reader.h"
#include "tests/io/io_test_util.h"

namespace motionopt {
namespace {

PickleValue sample_value() {
  PickleValue v = PickleValue::dict();
  std::vector<PickleValue> ints;
  for (int64_t i : {int64_t{0}, int64_t{255}, int64_t{256}, int64_t{65535}, int64_t{65536},
                    int64_t{-1}, int64_t{-129}, int64_t{-2147483648LL}, int64_t{2147483648LL},
                    std::numeric_limits<int64_t>::max(), std::numeric_limits<int64_t>::min()}) {
    ints.push_back(PickleValue::integer(i));
  }
  v.set("ints", PickleValue::list(ints));
  v.set("floats", PickleValue::list({PickleValue::floating(1.0 / 3.0), PickleValue::floating(-0.0),
                                     PickleValue::floating(1e300)}));
  v.set("flags", PickleValue::tuple({PickleValue::boolean(true), PickleValue::boolean(false),
                                     PickleValue::none()}));
  v.set("text", PickleValue::string("h\xc3\xa9llo"));
  v.set("long_text", PickleValue::string(std::string(70000, 'x')));
  v.set("raw", PickleValue::bytes(std::string("\x00\x01\xff", 3)));
  std::vector<PickleValue> many;
  for (int i = 0; i < 2500; ++i) many.push_back(PickleValue::integer(i));
  v.set("many", PickleValue::list(many));
  v.set("tuples", PickleValue::tuple({PickleValue::tuple(), PickleValue::tuple({PickleValue::integer(1)})}));
  v.set("f4", PickleValue::array(NdArray::from_doubles(DType::kFloat32, {2, 3}, {0.1, 0.2, 0.3, -1, 2, 1e-30})));
  v.set("f8", PickleValue::array(NdArray::from_doubles(DType::kFloat64, {3}, {0.1, 0.2, 0.3})));
  v.set("i1", PickleValue::array(NdArray::from_doubles(DType::kInt8, {2}, {-128, 127})));
  v.set("i2", PickleValue::array(NdArray::from_doubles(DType::kInt16, {1}, {-300})));
  v.set("i4", PickleValue::array(NdArray::from_doubles(DType::kInt32, {1, 1}, {-70000})));
  v.set("i8", PickleValue::array(NdArray::from_doubles(DType::kInt64, {1}, {1e15})));
  v.set("u1", PickleValue::array(NdArray::from_doubles(DType::kUInt8, {2}, {0, 255})));
  v.set("b1", PickleValue::array(NdArray::from_doubles(DType::kBool, {2}, {1, 0})));
  v.set("empty", PickleValue::array(NdArray::from_doubles(DType::kFloat32, {0, 3}, {})));
  NdArray scalar = NdArray::from_doubles(DType::kFloat32, {}, {2.5});
  scalar.is_scalar = true;
  v.set("scalar", PickleValue::array(scalar));
  PickleValue state = PickleValue::dict();
  state.set("start_frame_idx", PickleValue::integer(2));
  v.set("object", PickleValue::object("__main__", "BodyConstraint", state));
  PickleValue nested_key = PickleValue::dict();
  nested_key.set(PickleValue::integer(5), PickleValue::string("int key"));
  v.set("int_keys", nested_key);
  return v;
}

TEST(PickleWriter, RoundTripsThroughOurReader) {
  const PickleValue v = sample_value();
  const std::string bytes = write_pickle(v);
  EXPECT_EQ(bytes.substr(0, 2), std::string("\x80\x04", 2));
  EXPECT_TRUE(read_pickle(bytes, "written") == v);
}

// Found by the fuzzer: class names were once cut at their first NUL byte.
TEST(PickleWriter, ObjectClassNamesAreWrittenWhole) {
  const std::string module("pkg\x00tail", 8);
  const std::string bytes = write_pickle(PickleValue::object(module, "BodyConstraint", PickleValue::dict()));
  EXPECT_NE(bytes.find(module), std::string::npos);
  EXPECT_THROW(read_pickle(bytes, "written"), PickleError);
}

TEST(PickleWriter, NestedPicklesInBytesRoundTrip) {
  PickleValue inner = PickleValue::dict();
  inner.set("x", PickleValue::array(NdArray::from_doubles(DType::kFloat32, {1}, {3.0})));
  PickleValue outer = PickleValue::dict();
  outer.set("blob", PickleValue::bytes(write_pickle(inner)));
  PickleValue back = read_pickle(write_pickle(outer), "outer");
  EXPECT_TRUE(read_pickle(back.find("blob")->as_bytes(), "blob") == inner);
}

// Python's own pickle + numpy load what we write into the structure we meant.
TEST(PickleWriter, PythonLoadsWhatWeWrite) {
  MOTIONOPT_REQUIRE_PYTHON_NUMPY();
  test::ScratchDir dir;
  test::write_text(dir.file("ours.pkl"), write_pickle(sample_value()));
  const std::string script = "import pickle, numpy as np, sys\n"
                             "class BodyConstraint: pass\n"
                             "v = pickle.load(open('" + dir.file("ours.pkl") + "', 'rb'))\n" + R"PY(
def check(cond, what):
    if not cond:
        print('MISMATCH', what); sys.exit(1)
check(v['ints'] == [0, 255, 256, 65535, 65536, -1, -129, -2**31, 2**31, 2**63 - 1, -2**63], 'ints')
check(v['floats'][0] == 1.0 / 3.0 and str(v['floats'][1]) == '-0.0' and v['floats'][2] == 1e300, 'floats')
check(v['flags'] == (True, False, None), 'flags')
check(v['text'] == 'h\u00e9llo' and v['long_text'] == 'x' * 70000, 'text')
check(v['raw'] == b'\x00\x01\xff', 'raw')
check(v['many'] == list(range(2500)), 'many')
check(v['tuples'] == ((), (1,)), 'tuples')
f4 = v['f4']
check(f4.dtype == np.float32 and f4.shape == (2, 3), 'f4 type')
check(np.array_equal(f4, np.array([[0.1, 0.2, 0.3], [-1, 2, 1e-30]], dtype=np.float32)), 'f4 values')
check(v['f8'].dtype == np.float64 and list(v['f8']) == [0.1, 0.2, 0.3], 'f8')
for k, t, vals in [('i1', np.int8, [-128, 127]), ('i2', np.int16, [-300]), ('i8', np.int64, [10**15]),
                   ('u1', np.uint8, [0, 255]), ('b1', np.bool_, [True, False])]:
    check(v[k].dtype == t and v[k].tolist() == vals, k)
check(v['i4'].dtype == np.int32 and v['i4'].tolist() == [[-70000]], 'i4')
check(v['empty'].shape == (0, 3) and v['empty'].dtype == np.float32, 'empty')
check(isinstance(v['scalar'], np.float32) and v['scalar'] == 2.5, 'scalar')
check(isinstance(v['object'], BodyConstraint) and v['object'].start_frame_idx == 2, 'object')
check(v['int_keys'] == {5: 'int key'}, 'int keys')
print('OK')
)PY";
  std::string out;
  EXPECT_EQ(test::run_python(dir, script, &out), 0) << out;
  EXPECT_NE(out.find("OK"), std::string::npos) << out;
}

}  // namespace
}  // namespace motionopt
