#include "io/numpy_array.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace motionopt {
namespace {

PickleValue row(std::initializer_list<double> values) {
  std::vector<PickleValue> items;
  for (double v : values) items.push_back(PickleValue::floating(v));
  return PickleValue::list(items);
}

TEST(NumpyArray, NestedListsBecomeArraysOfTheGivenDtype) {
  PickleValue v = PickleValue::list({row({1, 2, 3}), row({4, 5, 0.1})});
  NdArray a = ndarray_from_value(v, DType::kFloat32, "x");
  EXPECT_EQ(a.shape, (std::vector<int64_t>{2, 3}));
  EXPECT_EQ(a.dtype, DType::kFloat32);
  EXPECT_EQ(a.to_doubles()[5], static_cast<double>(0.1f));
  // Integers in the lists are numbers too.
  NdArray b = ndarray_from_value(PickleValue::list({PickleValue::integer(3)}), DType::kFloat64, "y");
  EXPECT_EQ(b.to_doubles()[0], 3.0);
}

TEST(NumpyArray, RaggedOrNonNumericListsAreErrors) {
  PickleValue ragged = PickleValue::list({row({1, 2, 3}), row({4, 5})});
  try {
    ndarray_from_value(ragged, DType::kFloat32, "field");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("field: nested lists are not rectangular (expected 3 items at depth 1, got 2)"),
              std::string::npos) << e.what();
  }
  EXPECT_THROW(ndarray_from_value(PickleValue::list({PickleValue::string("a")}), DType::kFloat32, "f"),
               std::invalid_argument);
  EXPECT_THROW(ndarray_from_value(PickleValue::string("a"), DType::kFloat32, "f"), std::invalid_argument);
  try {
    ndarray_from_value(row({1, 1e39}), DType::kFloat32, "big");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("big: value"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("at index 1 does not fit in float32"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(ndarray_from_value(row({1, 1e39}), DType::kFloat64, "big"));
}

TEST(NumpyArray, RequireShapeNamesBothShapes) {
  NdArray a = NdArray::from_doubles(DType::kFloat32, {4, 2}, std::vector<double>(8, 0.0));
  EXPECT_NO_THROW(require_shape(a, {-1, 2}, "f"));
  try {
    require_shape(a, {4, 3}, "motion_data.root_pos", "frames, xyz");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "motion_data.root_pos: expected shape (4, 3) (frames, xyz), got (4, 2)");
  }
  EXPECT_THROW(require_shape(a, {8}, "f"), std::invalid_argument);
}

TEST(NumpyArray, NestedListsFromArraysRoundTrip) {
  NdArray a = NdArray::from_doubles(DType::kFloat32, {2, 2, 1}, {0.5, 1.5, -2, 3});
  PickleValue lists = nested_list_from_ndarray(a);
  ASSERT_EQ(lists.items().size(), 2u);
  EXPECT_EQ(lists.items()[1].items()[0].items()[0].as_number(), -2.0);
  EXPECT_TRUE(ndarray_from_value(lists, DType::kFloat32, "x") == a);
  NdArray ints = NdArray::from_doubles(DType::kInt64, {2}, {7, -9});
  EXPECT_EQ(nested_list_from_ndarray(ints).items()[1].as_int(), -9);
}

}  // namespace
}  // namespace motionopt
