// Helpers between numpy arrays (or the nested lists JSON gives) and our shapes, with errors
// that name the field and both shapes.
#pragma once

#include <string>
#include <vector>

#include "io/pickle_value.h"

namespace motionopt {

// A numpy array as is, or a rectangular nested list of numbers converted to `list_dtype`
// (JSON and plain-list pickles). Throws std::invalid_argument naming `what` otherwise, and
// for float32 when a value lies beyond float32's range (it would become inf).
NdArray ndarray_from_value(const PickleValue& value, DType list_dtype, const std::string& what,
                           int max_depth = 32);

// `expected` uses -1 for "any"; throws naming `what`, the expected and the actual shape.
void require_shape(const NdArray& array, const std::vector<int64_t>& expected,
                   const std::string& what, const std::string& meaning = "");

std::string shape_string(const std::vector<int64_t>& shape);  // "(15, 14, 4)"

// Nested lists of Python numbers (float, int for integer dtypes, bool for bool) in C order.
PickleValue nested_list_from_ndarray(const NdArray& array);

}  // namespace motionopt
