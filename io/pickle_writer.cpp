#include "io/pickle_writer.h"

#include <cstring>
#include <stdexcept>

namespace motionopt {
namespace {

class Writer {
 public:
  std::string finish(const PickleValue& value) {
    out_ += '\x80';
    out_ += '\x04';
    write(value, 0);
    out_ += '.';
    return std::move(out_);
  }

 private:
  void op(uint8_t code) { out_ += static_cast<char>(code); }
  void uint_le(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_ += static_cast<char>((v >> (8 * i)) & 0xff);
  }
  void integer(int64_t v) {
    if (v >= 0 && v < 256) {
      op('K');
      uint_le(static_cast<uint64_t>(v), 1);
    } else if (v >= 0 && v < 65536) {
      op('M');
      uint_le(static_cast<uint64_t>(v), 2);
    } else if (v >= INT32_MIN && v <= INT32_MAX) {
      op('J');
      uint_le(static_cast<uint32_t>(static_cast<int32_t>(v)), 4);
    } else {
      // LONG1: the shortest two's complement that keeps the sign.
      int n = 8;
      while (n > 1) {
        int64_t shifted = v >> (8 * (n - 1) - 1);
        if (shifted != 0 && shifted != -1) break;
        --n;
      }
      op(0x8a);
      uint_le(static_cast<uint64_t>(n), 1);
      uint_le(static_cast<uint64_t>(v), n);
    }
  }
  void text(const std::string& s, bool is_bytes) {
    if (s.size() < 256) {
      op(is_bytes ? 'C' : 0x8c);
      uint_le(s.size(), 1);
    } else if (s.size() <= 0xffffffffu) {
      op(is_bytes ? 'B' : 'X');
      uint_le(s.size(), 4);
    } else {
      op(is_bytes ? 0x8e : 0x8d);
      uint_le(s.size(), 8);
    }
    out_ += s;
  }
  void global(const std::string& module, const std::string& name) {
    text(module, false);
    text(name, false);
    op(0x93);  // STACK_GLOBAL
  }
  void dtype(DType d) {
    // numpy.dtype('f4', False, True) with state (3, '<', None, None, None, -1, -1, 0).
    global("numpy", "dtype");
    text(dtype_code(d), false);
    op(0x89);
    op(0x88);
    op(0x87);  // TUPLE3
    op('R');
    op('(');
    integer(3);
    text(dtype_size(d) == 1 ? "|" : "<", false);
    op('N');
    op('N');
    op('N');
    integer(-1);
    integer(-1);
    integer(0);
    op('t');
    op('b');
  }
  void shape(const std::vector<int64_t>& dims) {
    op('(');
    for (int64_t d : dims) integer(d);
    op('t');
  }
  void array(const NdArray& a) {
    if (static_cast<int64_t>(a.data.size()) != a.num_elements() * dtype_size(a.dtype)) {
      throw std::invalid_argument("write_pickle: numpy array data size does not match its shape");
    }
    if (a.is_scalar) {
      global("numpy.core.multiarray", "scalar");
      dtype(a.dtype);
      text(a.data, true);
      op(0x86);  // TUPLE2
      op('R');
      return;
    }
    global("numpy.core.multiarray", "_reconstruct");
    global("numpy", "ndarray");
    integer(0);
    op(0x85);  // TUPLE1
    text("b", true);
    op(0x87);
    op('R');
    op('(');
    integer(1);
    shape(a.shape);
    dtype(a.dtype);
    op(a.fortran_order ? 0x88 : 0x89);
    text(a.data, true);
    op('t');
    op('b');
  }
  void write(const PickleValue& v, int depth) {
    if (depth > 1000) throw std::invalid_argument("write_pickle: nesting deeper than 1000 levels");
    switch (v.kind()) {
      case PickleKind::kNone: op('N'); break;
      case PickleKind::kBool: op(v.as_bool() ? 0x88 : 0x89); break;
      case PickleKind::kInt: integer(v.as_int()); break;
      case PickleKind::kFloat: {
        double d = v.as_number();
        uint64_t bits;
        std::memcpy(&bits, &d, 8);
        op('G');
        for (int i = 7; i >= 0; --i) out_ += static_cast<char>((bits >> (8 * i)) & 0xff);
        break;
      }
      case PickleKind::kString: text(v.as_string(), false); break;
      case PickleKind::kBytes: text(v.as_bytes(), true); break;
      case PickleKind::kList: {
        op(']');
        const auto& items = v.items();
        for (size_t start = 0; start < items.size(); start += 1000) {
          op('(');
          for (size_t i = start; i < items.size() && i < start + 1000; ++i) write(items[i], depth + 1);
          op('e');  // APPENDS
        }
        break;
      }
      case PickleKind::kTuple: {
        const auto& items = v.items();
        if (items.empty()) {
          op(')');
          break;
        }
        op('(');
        for (const auto& item : items) write(item, depth + 1);
        op('t');
        break;
      }
      case PickleKind::kDict: dict(v, depth); break;
      case PickleKind::kArray: array(v.as_array()); break;
      case PickleKind::kObject:
        global(v.object_module(), v.object_name());
        op(')');
        op(0x81);  // NEWOBJ
        dict(v.object_state(), depth + 1);
        op('b');
        break;
    }
  }
  void dict(const PickleValue& v, int depth) {
    op('}');
    const size_t n = v.dict_size();
    for (size_t start = 0; start < n; start += 1000) {
      op('(');
      for (size_t i = start; i < n && i < start + 1000; ++i) {
        write(v.dict_key(i), depth + 1);
        write(v.dict_value(i), depth + 1);
      }
      op('u');  // SETITEMS
    }
  }

  std::string out_;
};

}  // namespace

std::string write_pickle(const PickleValue& value) { return Writer().finish(value); }

}  // namespace motionopt
