#include "io/numpy_array.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace motionopt {

std::string shape_string(const std::vector<int64_t>& shape) {
  std::string s = "(";
  for (size_t i = 0; i < shape.size(); ++i) {
    if (i) s += ", ";
    s += shape[i] < 0 ? std::string("any") : std::to_string(shape[i]);
  }
  return s + (shape.size() == 1 ? ",)" : ")");
}

namespace {

// Walks the first element at each level to find the shape, then checks every element.
void infer_shape(const PickleValue& v, std::vector<int64_t>& shape, int depth, int max_depth,
                 const std::string& what) {
  if (depth > max_depth) throw std::invalid_argument(what + ": nested lists deeper than " + std::to_string(max_depth));
  if (v.is(PickleKind::kList) || v.is(PickleKind::kTuple)) {
    shape.push_back(static_cast<int64_t>(v.items().size()));
    if (!v.items().empty()) infer_shape(v.items()[0], shape, depth + 1, max_depth, what);
  }
}

void flatten(const PickleValue& v, const std::vector<int64_t>& shape, size_t level,
             std::vector<double>& out, const std::string& what) {
  const bool is_list = v.is(PickleKind::kList) || v.is(PickleKind::kTuple);
  if (level == shape.size()) {
    if (!(v.is(PickleKind::kFloat) || v.is(PickleKind::kInt) || v.is(PickleKind::kBool))) {
      throw std::invalid_argument(what + ": expected a number in the nested lists, got a " +
                                  std::string(pickle_kind_name(v.kind())));
    }
    out.push_back(v.as_number());
    return;
  }
  if (!is_list || static_cast<int64_t>(v.items().size()) != shape[level]) {
    throw std::invalid_argument(what + ": nested lists are not rectangular (expected " +
                                std::to_string(shape[level]) + " items at depth " +
                                std::to_string(level) + ", got " +
                                (is_list ? std::to_string(v.items().size()) : std::string("a ") + pickle_kind_name(v.kind())) + ")");
  }
  for (const PickleValue& item : v.items()) flatten(item, shape, level + 1, out, what);
}

}  // namespace

NdArray ndarray_from_value(const PickleValue& value, DType list_dtype, const std::string& what,
                           int max_depth) {
  if (value.is(PickleKind::kArray)) return value.as_array();
  if (!value.is(PickleKind::kList) && !value.is(PickleKind::kTuple)) {
    throw std::invalid_argument(what + ": expected an array (numpy array or nested lists), got a " +
                                std::string(pickle_kind_name(value.kind())));
  }
  std::vector<int64_t> shape;
  infer_shape(value, shape, 0, max_depth, what);
  std::vector<double> flat;
  flatten(value, shape, 0, flat, what);
  if (list_dtype == DType::kFloat32) {
    for (size_t i = 0; i < flat.size(); ++i) {
      if (std::isfinite(flat[i]) && std::fabs(flat[i]) > std::numeric_limits<float>::max()) {
        throw std::invalid_argument(what + ": value " + std::to_string(flat[i]) + " at index " +
                                    std::to_string(i) + " does not fit in float32");
      }
    }
  }
  return NdArray::from_doubles(list_dtype, shape, flat);
}

void require_shape(const NdArray& array, const std::vector<int64_t>& expected,
                   const std::string& what, const std::string& meaning) {
  bool ok = array.shape.size() == expected.size() && !array.is_scalar;
  for (size_t i = 0; ok && i < expected.size(); ++i) {
    if (expected[i] >= 0 && array.shape[i] != expected[i]) ok = false;
  }
  if (!ok) {
    throw std::invalid_argument(what + ": expected shape " + shape_string(expected) +
                                (meaning.empty() ? "" : " (" + meaning + ")") + ", got " +
                                shape_string(array.shape));
  }
}

PickleValue nested_list_from_ndarray(const NdArray& array) {
  const std::vector<double> values = array.to_doubles();
  const std::vector<int64_t> ints = array.dtype == DType::kInt64 ? array.to_int64() : std::vector<int64_t>();
  auto scalar = [&](size_t i) {
    switch (array.dtype) {
      case DType::kFloat32:
      case DType::kFloat64: return PickleValue::floating(values[i]);
      case DType::kBool: return PickleValue::boolean(values[i] != 0.0);
      case DType::kInt64: return PickleValue::integer(ints[i]);
      default: return PickleValue::integer(static_cast<int64_t>(values[i]));
    }
  };
  if (array.shape.empty()) return scalar(0);
  // Builds level by level from the innermost lists outwards.
  size_t index = 0;
  struct Builder {
    const std::vector<int64_t>& shape;
    decltype(scalar)& make;
    size_t& index;
    PickleValue build(size_t level) {
      std::vector<PickleValue> items;
      items.reserve(static_cast<size_t>(shape[level]));
      for (int64_t i = 0; i < shape[level]; ++i) {
        items.push_back(level + 1 == shape.size() ? make(index++) : build(level + 1));
      }
      return PickleValue::list(std::move(items));
    }
  } builder{array.shape, scalar, index};
  return builder.build(0);
}

}  // namespace motionopt
