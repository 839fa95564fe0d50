// An inert tree of the values a pickle can hold for us: Python scalars, containers, numpy
// arrays and plain objects (class name + state). Nothing in it refers to code; reading a
// pickle into it never executes anything (see pickle_reader.h).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace motionopt {

enum class PickleKind {
  kNone,
  kBool,
  kInt,
  kFloat,
  kString,
  kBytes,
  kList,
  kTuple,
  kDict,
  kArray,   // numpy ndarray or numpy scalar (NdArray::is_scalar)
  kObject,  // a plain Python object rebuilt from its state dict
};

const char* pickle_kind_name(PickleKind kind);

// The numpy dtypes we accept; all little-endian (or single byte).
enum class DType { kFloat32, kFloat64, kInt8, kInt16, kInt32, kInt64, kUInt8, kBool };

int dtype_size(DType dtype);
// numpy's short spelling without byte order: "f4", "f8", "i1", ..., "u1", "b1".
const char* dtype_code(DType dtype);
// "float32", "int64", ...
const char* dtype_name(DType dtype);
// From numpy's spelling ("f4", "<f4", "float32", "|b1", "bool", ...); false when unsupported.
bool dtype_from_string(std::string_view text, DType* dtype);

// A numpy array as pickled: raw little-endian element bytes in C or Fortran order.
struct NdArray {
  DType dtype = DType::kFloat64;
  std::vector<int64_t> shape;
  bool fortran_order = false;
  bool is_scalar = false;  // a numpy scalar (numpy.float32(1.0)); shape is empty
  std::string data;        // raw bytes, num_elements() * dtype_size(dtype)

  int64_t num_elements() const;
  int ndim() const { return static_cast<int>(shape.size()); }
  // Element at the given flat index in storage order, as a double (exact for all dtypes
  // except int64 beyond 2^53).
  double element(int64_t storage_index) const;
  // All elements in C (row-major) order, whatever the storage order.
  std::vector<double> to_doubles() const;
  std::vector<int64_t> to_int64() const;  // C order; floats are truncated

  // C-ordered array from doubles, converted to `dtype` (float32 rounds to nearest).
  static NdArray from_doubles(DType dtype, std::vector<int64_t> shape,
                              const std::vector<double>& values);
  bool operator==(const NdArray& other) const;  // same dtype, shape, order and bytes
};

class PickleValue {
 public:
  PickleValue() = default;  // None
  static PickleValue none() { return PickleValue(); }
  static PickleValue boolean(bool value);
  static PickleValue integer(int64_t value);
  static PickleValue floating(double value);
  static PickleValue string(std::string utf8);
  static PickleValue bytes(std::string raw);
  static PickleValue list(std::vector<PickleValue> items = {});
  static PickleValue tuple(std::vector<PickleValue> items = {});
  static PickleValue dict();
  static PickleValue array(NdArray array);
  // `module`.`name` with its __dict__ state (a dict value).
  static PickleValue object(std::string module, std::string name, PickleValue state);

  PickleKind kind() const { return kind_; }
  bool is_none() const { return kind_ == PickleKind::kNone; }
  bool is(PickleKind kind) const { return kind_ == kind; }

  // Typed access; each throws std::invalid_argument naming the actual kind on mismatch.
  bool as_bool() const;
  int64_t as_int() const;
  double as_number() const;  // int, float or bool
  const std::string& as_string() const;
  const std::string& as_bytes() const;
  const NdArray& as_array() const;
  NdArray& as_array();

  // List and tuple items; for dicts: keys and values alternate (use the dict accessors).
  const std::vector<PickleValue>& items() const;
  std::vector<PickleValue>& items();
  void append(PickleValue item);  // list or tuple

  // Dict: insertion ordered; keys may be any value (in practice strings).
  size_t dict_size() const;
  const PickleValue& dict_key(size_t i) const;
  const PickleValue& dict_value(size_t i) const;
  PickleValue& dict_value(size_t i);
  // Replaces the value of an equal key or appends; dict and object state.
  void set(PickleValue key, PickleValue value);
  void set(const std::string& key, PickleValue value) { set(string(key), std::move(value)); }
  // Appends without looking for an equal key (readers that deduplicate themselves).
  void push_entry(PickleValue key, PickleValue value);
  const PickleValue* find(std::string_view key) const;  // string keys; nullptr when absent
  bool erase(std::string_view key);

  // Object: class and state (a dict, possibly empty).
  const std::string& object_module() const;
  const std::string& object_name() const;
  const PickleValue& object_state() const;
  PickleValue& object_state();

  // Deep structural equality; floats compare bit for bit (NaN equals the same NaN).
  bool operator==(const PickleValue& other) const;
  bool operator!=(const PickleValue& other) const { return !(*this == other); }

 private:
  void require(PickleKind kind, const char* what) const;

  PickleKind kind_ = PickleKind::kNone;
  bool bool_ = false;
  int64_t int_ = 0;
  double float_ = 0.0;
  std::string text_;                // string, bytes, object module
  std::string name_;                // object class name
  std::vector<PickleValue> items_;  // list/tuple items; dict key, value, key, value...
  std::vector<NdArray> array_;      // one element for kArray (vector keeps the node small)
};

}  // namespace motionopt
