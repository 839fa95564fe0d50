#include "io/pickle_value.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace motionopt {
namespace {

TEST(PickleValue, DtypeSpellings) {
  DType d;
  ASSERT_TRUE(dtype_from_string("<f4", &d));
  EXPECT_EQ(d, DType::kFloat32);
  ASSERT_TRUE(dtype_from_string("float64", &d));
  EXPECT_EQ(d, DType::kFloat64);
  ASSERT_TRUE(dtype_from_string("|b1", &d));
  EXPECT_EQ(d, DType::kBool);
  ASSERT_TRUE(dtype_from_string("u1", &d));
  EXPECT_EQ(d, DType::kUInt8);
  EXPECT_FALSE(dtype_from_string("c16", &d));
  EXPECT_FALSE(dtype_from_string("u4", &d));
  EXPECT_FALSE(dtype_from_string("O8", &d));
  for (DType t : {DType::kFloat32, DType::kFloat64, DType::kInt8, DType::kInt16, DType::kInt32,
                  DType::kInt64, DType::kUInt8, DType::kBool}) {
    ASSERT_TRUE(dtype_from_string(dtype_code(t), &d));
    EXPECT_EQ(d, t);
    ASSERT_TRUE(dtype_from_string(dtype_name(t), &d));
    EXPECT_EQ(d, t);
  }
}

TEST(PickleValue, Float32ConversionIsExactBothWays) {
  const float f = 0.1f;
  NdArray a = NdArray::from_doubles(DType::kFloat32, {1}, {static_cast<double>(f)});
  EXPECT_EQ(a.data.size(), 4u);
  EXPECT_EQ(static_cast<float>(a.to_doubles()[0]), f);
  EXPECT_THROW(NdArray::from_doubles(DType::kFloat32, {2, 2}, {1.0}), std::invalid_argument);
}

TEST(PickleValue, DictSetReplacesFindAndErase) {
  PickleValue d = PickleValue::dict();
  d.set("a", PickleValue::integer(1));
  d.set("b", PickleValue::integer(2));
  d.set("a", PickleValue::integer(3));
  ASSERT_EQ(d.dict_size(), 2u);
  EXPECT_EQ(d.find("a")->as_int(), 3);
  EXPECT_EQ(d.dict_key(0).as_string(), "a");
  EXPECT_TRUE(d.erase("a"));
  EXPECT_FALSE(d.erase("a"));
  EXPECT_EQ(d.find("a"), nullptr);
  EXPECT_EQ(d.dict_size(), 1u);
}

TEST(PickleValue, WrongKindAccessNamesBothKinds) {
  PickleValue v = PickleValue::string("x");
  try {
    v.as_int();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("needs a int, this is a str"), std::string::npos) << e.what();
  }
  EXPECT_THROW(v.items(), std::invalid_argument);
  EXPECT_THROW(v.find("k"), std::invalid_argument);
  EXPECT_EQ(PickleValue::boolean(true).as_number(), 1.0);
}

TEST(PickleValue, EqualityIsDeepAndBitwiseOnFloats) {
  PickleValue a = PickleValue::list({PickleValue::floating(0.0), PickleValue::string("s")});
  PickleValue b = PickleValue::list({PickleValue::floating(-0.0), PickleValue::string("s")});
  EXPECT_FALSE(a == b);
  b.items()[0] = PickleValue::floating(0.0);
  EXPECT_TRUE(a == b);
  EXPECT_TRUE(PickleValue::floating(std::nan("")) == PickleValue::floating(std::nan("")));
  EXPECT_FALSE(PickleValue::tuple() == PickleValue::list());
  EXPECT_FALSE(PickleValue::integer(1) == PickleValue::boolean(true));
}

}  // namespace
}  // namespace motionopt
