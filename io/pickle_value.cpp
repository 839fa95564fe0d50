#include "io/pickle_value.h"

#include <cstring>
#include <stdexcept>

namespace motionopt {

const char* pickle_kind_name(PickleKind kind) {
  switch (kind) {
    case PickleKind::kNone: return "None";
    case PickleKind::kBool: return "bool";
    case PickleKind::kInt: return "int";
    case PickleKind::kFloat: return "float";
    case PickleKind::kString: return "str";
    case PickleKind::kBytes: return "bytes";
    case PickleKind::kList: return "list";
    case PickleKind::kTuple: return "tuple";
    case PickleKind::kDict: return "dict";
    case PickleKind::kArray: return "numpy array";
    case PickleKind::kObject: return "object";
  }
  return "?";
}

int dtype_size(DType dtype) {
  switch (dtype) {
    case DType::kFloat32: return 4;
    case DType::kFloat64: return 8;
    case DType::kInt8: return 1;
    case DType::kInt16: return 2;
    case DType::kInt32: return 4;
    case DType::kInt64: return 8;
    case DType::kUInt8: return 1;
    case DType::kBool: return 1;
  }
  return 1;
}

const char* dtype_code(DType dtype) {
  switch (dtype) {
    case DType::kFloat32: return "f4";
    case DType::kFloat64: return "f8";
    case DType::kInt8: return "i1";
    case DType::kInt16: return "i2";
    case DType::kInt32: return "i4";
    case DType::kInt64: return "i8";
    case DType::kUInt8: return "u1";
    case DType::kBool: return "b1";
  }
  return "?";
}

const char* dtype_name(DType dtype) {
  switch (dtype) {
    case DType::kFloat32: return "float32";
    case DType::kFloat64: return "float64";
    case DType::kInt8: return "int8";
    case DType::kInt16: return "int16";
    case DType::kInt32: return "int32";
    case DType::kInt64: return "int64";
    case DType::kUInt8: return "uint8";
    case DType::kBool: return "bool";
  }
  return "?";
}

bool dtype_from_string(std::string_view text, DType* dtype) {
  // A leading byte-order mark: '<' little, '|' not applicable, '=' native (little here).
  if (!text.empty() && (text[0] == '<' || text[0] == '|' || text[0] == '=')) text.remove_prefix(1);
  static const struct {
    const char* code;
    const char* name;
    DType dtype;
  } kTable[] = {
      {"f4", "float32", DType::kFloat32}, {"f8", "float64", DType::kFloat64},
      {"i1", "int8", DType::kInt8},       {"i2", "int16", DType::kInt16},
      {"i4", "int32", DType::kInt32},     {"i8", "int64", DType::kInt64},
      {"u1", "uint8", DType::kUInt8},     {"b1", "bool", DType::kBool},
  };
  for (const auto& entry : kTable) {
    if (text == entry.code || text == entry.name) {
      *dtype = entry.dtype;
      return true;
    }
  }
  if (text == "?") {
    *dtype = DType::kBool;
    return true;
  }
  return false;
}

int64_t NdArray::num_elements() const {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

double NdArray::element(int64_t i) const {
  const char* p = data.data() + i * dtype_size(dtype);
  switch (dtype) {
    case DType::kFloat32: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case DType::kFloat64: {
      double v;
      std::memcpy(&v, p, 8);
      return v;
    }
    case DType::kInt8: return static_cast<int8_t>(*p);
    case DType::kInt16: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case DType::kInt32: {
      int32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case DType::kInt64: {
      int64_t v;
      std::memcpy(&v, p, 8);
      return static_cast<double>(v);
    }
    case DType::kUInt8: return static_cast<uint8_t>(*p);
    case DType::kBool: return *p != 0 ? 1.0 : 0.0;
  }
  return 0.0;
}

namespace {

// Storage index of the i-th element in C order.
std::vector<int64_t> c_order_to_storage(const NdArray& a) {
  const int64_t n = a.num_elements();
  std::vector<int64_t> map(static_cast<size_t>(n));
  if (!a.fortran_order || a.ndim() <= 1) {
    for (int64_t i = 0; i < n; ++i) map[i] = i;
    return map;
  }
  const int nd = a.ndim();
  std::vector<int64_t> fstride(nd, 1);
  for (int k = 1; k < nd; ++k) fstride[k] = fstride[k - 1] * a.shape[k - 1];
  std::vector<int64_t> index(nd, 0);
  for (int64_t i = 0; i < n; ++i) {
    int64_t s = 0;
    for (int k = 0; k < nd; ++k) s += index[k] * fstride[k];
    map[i] = s;
    for (int k = nd - 1; k >= 0; --k) {  // C order: last index fastest
      if (++index[k] < a.shape[k]) break;
      index[k] = 0;
    }
  }
  return map;
}

}  // namespace

std::vector<double> NdArray::to_doubles() const {
  std::vector<int64_t> map = c_order_to_storage(*this);
  std::vector<double> out(map.size());
  for (size_t i = 0; i < map.size(); ++i) out[i] = element(map[i]);
  return out;
}

std::vector<int64_t> NdArray::to_int64() const {
  std::vector<int64_t> map = c_order_to_storage(*this);
  std::vector<int64_t> out(map.size());
  for (size_t i = 0; i < map.size(); ++i) {
    if (dtype == DType::kInt64) {
      std::memcpy(&out[i], data.data() + map[i] * 8, 8);
    } else {
      out[i] = static_cast<int64_t>(element(map[i]));
    }
  }
  return out;
}

NdArray NdArray::from_doubles(DType dtype, std::vector<int64_t> shape,
                              const std::vector<double>& values) {
  NdArray a;
  a.dtype = dtype;
  a.shape = std::move(shape);
  if (a.num_elements() != static_cast<int64_t>(values.size())) {
    throw std::invalid_argument("NdArray::from_doubles: shape holds " +
                                std::to_string(a.num_elements()) + " elements, got " +
                                std::to_string(values.size()));
  }
  const int size = dtype_size(dtype);
  a.data.resize(values.size() * size);
  char* p = a.data.data();
  for (double v : values) {
    switch (dtype) {
      case DType::kFloat32: {
        float f = static_cast<float>(v);
        std::memcpy(p, &f, 4);
        break;
      }
      case DType::kFloat64: std::memcpy(p, &v, 8); break;
      case DType::kInt8: *p = static_cast<char>(static_cast<int8_t>(v)); break;
      case DType::kInt16: {
        int16_t x = static_cast<int16_t>(v);
        std::memcpy(p, &x, 2);
        break;
      }
      case DType::kInt32: {
        int32_t x = static_cast<int32_t>(v);
        std::memcpy(p, &x, 4);
        break;
      }
      case DType::kInt64: {
        int64_t x = static_cast<int64_t>(v);
        std::memcpy(p, &x, 8);
        break;
      }
      case DType::kUInt8: *p = static_cast<char>(static_cast<uint8_t>(v)); break;
      case DType::kBool: *p = v != 0.0 ? 1 : 0; break;
    }
    p += size;
  }
  return a;
}

bool NdArray::operator==(const NdArray& o) const {
  return dtype == o.dtype && shape == o.shape && is_scalar == o.is_scalar &&
         (fortran_order == o.fortran_order || ndim() <= 1) && data == o.data;
}

PickleValue PickleValue::boolean(bool value) {
  PickleValue v;
  v.kind_ = PickleKind::kBool;
  v.bool_ = value;
  return v;
}
PickleValue PickleValue::integer(int64_t value) {
  PickleValue v;
  v.kind_ = PickleKind::kInt;
  v.int_ = value;
  return v;
}
PickleValue PickleValue::floating(double value) {
  PickleValue v;
  v.kind_ = PickleKind::kFloat;
  v.float_ = value;
  return v;
}
PickleValue PickleValue::string(std::string utf8) {
  PickleValue v;
  v.kind_ = PickleKind::kString;
  v.text_ = std::move(utf8);
  return v;
}
PickleValue PickleValue::bytes(std::string raw) {
  PickleValue v;
  v.kind_ = PickleKind::kBytes;
  v.text_ = std::move(raw);
  return v;
}
PickleValue PickleValue::list(std::vector<PickleValue> items) {
  PickleValue v;
  v.kind_ = PickleKind::kList;
  v.items_ = std::move(items);
  return v;
}
PickleValue PickleValue::tuple(std::vector<PickleValue> items) {
  PickleValue v;
  v.kind_ = PickleKind::kTuple;
  v.items_ = std::move(items);
  return v;
}
PickleValue PickleValue::dict() {
  PickleValue v;
  v.kind_ = PickleKind::kDict;
  return v;
}
PickleValue PickleValue::array(NdArray array) {
  PickleValue v;
  v.kind_ = PickleKind::kArray;
  v.array_.push_back(std::move(array));
  return v;
}
PickleValue PickleValue::object(std::string module, std::string name, PickleValue state) {
  PickleValue v;
  v.kind_ = PickleKind::kObject;
  v.text_ = std::move(module);
  v.name_ = std::move(name);
  v.items_.push_back(std::move(state));
  return v;
}

void PickleValue::require(PickleKind kind, const char* what) const {
  if (kind_ != kind) {
    throw std::invalid_argument(std::string("pickle value: ") + what + " needs a " +
                                pickle_kind_name(kind) + ", this is a " +
                                pickle_kind_name(kind_));
  }
}

bool PickleValue::as_bool() const {
  require(PickleKind::kBool, "as_bool");
  return bool_;
}
int64_t PickleValue::as_int() const {
  if (kind_ == PickleKind::kBool) return bool_ ? 1 : 0;
  require(PickleKind::kInt, "as_int");
  return int_;
}
double PickleValue::as_number() const {
  if (kind_ == PickleKind::kFloat) return float_;
  if (kind_ == PickleKind::kInt) return static_cast<double>(int_);
  if (kind_ == PickleKind::kBool) return bool_ ? 1.0 : 0.0;
  require(PickleKind::kFloat, "as_number");
  return 0.0;
}
const std::string& PickleValue::as_string() const {
  require(PickleKind::kString, "as_string");
  return text_;
}
const std::string& PickleValue::as_bytes() const {
  require(PickleKind::kBytes, "as_bytes");
  return text_;
}
const NdArray& PickleValue::as_array() const {
  require(PickleKind::kArray, "as_array");
  return array_[0];
}
NdArray& PickleValue::as_array() {
  require(PickleKind::kArray, "as_array");
  return array_[0];
}

const std::vector<PickleValue>& PickleValue::items() const {
  if (kind_ != PickleKind::kList && kind_ != PickleKind::kTuple) require(PickleKind::kList, "items");
  return items_;
}
std::vector<PickleValue>& PickleValue::items() {
  if (kind_ != PickleKind::kList && kind_ != PickleKind::kTuple) require(PickleKind::kList, "items");
  return items_;
}
void PickleValue::append(PickleValue item) { items().push_back(std::move(item)); }

size_t PickleValue::dict_size() const {
  require(PickleKind::kDict, "dict_size");
  return items_.size() / 2;
}
const PickleValue& PickleValue::dict_key(size_t i) const {
  require(PickleKind::kDict, "dict_key");
  return items_.at(2 * i);
}
const PickleValue& PickleValue::dict_value(size_t i) const {
  require(PickleKind::kDict, "dict_value");
  return items_.at(2 * i + 1);
}
PickleValue& PickleValue::dict_value(size_t i) {
  require(PickleKind::kDict, "dict_value");
  return items_.at(2 * i + 1);
}

void PickleValue::set(PickleValue key, PickleValue value) {
  require(PickleKind::kDict, "set");
  for (size_t i = 0; i < items_.size(); i += 2) {
    if (items_[i] == key) {
      items_[i + 1] = std::move(value);
      return;
    }
  }
  items_.push_back(std::move(key));
  items_.push_back(std::move(value));
}

void PickleValue::push_entry(PickleValue key, PickleValue value) {
  require(PickleKind::kDict, "push_entry");
  items_.push_back(std::move(key));
  items_.push_back(std::move(value));
}

const PickleValue* PickleValue::find(std::string_view key) const {
  require(PickleKind::kDict, "find");
  for (size_t i = 0; i < items_.size(); i += 2) {
    if (items_[i].kind_ == PickleKind::kString && items_[i].text_ == key) return &items_[i + 1];
  }
  return nullptr;
}

bool PickleValue::erase(std::string_view key) {
  require(PickleKind::kDict, "erase");
  for (size_t i = 0; i < items_.size(); i += 2) {
    if (items_[i].kind_ == PickleKind::kString && items_[i].text_ == key) {
      items_.erase(items_.begin() + i, items_.begin() + i + 2);
      return true;
    }
  }
  return false;
}

const std::string& PickleValue::object_module() const {
  require(PickleKind::kObject, "object_module");
  return text_;
}
const std::string& PickleValue::object_name() const {
  require(PickleKind::kObject, "object_name");
  return name_;
}
const PickleValue& PickleValue::object_state() const {
  require(PickleKind::kObject, "object_state");
  return items_[0];
}
PickleValue& PickleValue::object_state() {
  require(PickleKind::kObject, "object_state");
  return items_[0];
}

bool PickleValue::operator==(const PickleValue& o) const {
  if (kind_ != o.kind_) return false;
  switch (kind_) {
    case PickleKind::kNone: return true;
    case PickleKind::kBool: return bool_ == o.bool_;
    case PickleKind::kInt: return int_ == o.int_;
    case PickleKind::kFloat: return std::memcmp(&float_, &o.float_, sizeof(double)) == 0;
    case PickleKind::kString:
    case PickleKind::kBytes: return text_ == o.text_;
    case PickleKind::kList:
    case PickleKind::kTuple:
    case PickleKind::kDict: return items_ == o.items_;
    case PickleKind::kArray: return array_ == o.array_;
    case PickleKind::kObject: return text_ == o.text_ && name_ == o.name_ && items_ == o.items_;
  }
  return false;
}

}  // namespace motionopt
