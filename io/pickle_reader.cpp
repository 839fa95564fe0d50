#include "io/pickle_reader.h"

#include <cstring>
#include <deque>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <unordered_map>

#include "io/printable_text.h"

namespace motionopt {

PickleError::PickleError(const std::string& source, size_t offset, const std::string& problem)
    : std::runtime_error(source + ": pickle error at byte " + std::to_string(offset) + ": " +
                         problem),
      offset_(offset),
      problem_(problem) {}

std::string read_file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open file for reading");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw std::runtime_error(path + ": read error");
  return buffer.str();
}

namespace {

// Globals we know how to rebuild without running any code.
enum class Global {
  kReconstruct,   // numpy.core.multiarray._reconstruct
  kNdarray,       // numpy.ndarray
  kDtype,         // numpy.dtype
  kScalar,        // numpy.core.multiarray.scalar
  kFromBuffer,    // numpy.core.numeric._frombuffer (protocol 5 arrays)
  kCodecsEncode,  // _codecs.encode: how protocol 2 spells bytes
  kReconstructor, // copyreg._reconstructor: plain objects, old protocols
  kObjectBase,    // builtins.object
  kBytesType,     // builtins.bytes / bytearray: protocol 2 spells b'' as bytes()
  kClass,         // an allowed plain class
};

enum class NodeKind {
  kNone, kBool, kInt, kFloat, kString, kBytes, kList, kTuple, kDict, kArray, kObject,
  kGlobal, kDtype, kPendingArray,
};

const char* node_kind_name(NodeKind kind) {
  switch (kind) {
    case NodeKind::kGlobal: return "global";
    case NodeKind::kDtype: return "numpy dtype";
    case NodeKind::kPendingArray: return "numpy array without state";
    default: return pickle_kind_name(static_cast<PickleKind>(kind));
  }
}

// Working nodes live in an arena owned by the reader: the memo may share them, and a
// hostile pickle may even make cycles, which the depth limit catches when converting.
struct Node {
  NodeKind kind = NodeKind::kNone;
  bool flag = false;       // bool value; dtype built
  int64_t integer = 0;     // int value; Global enum
  double real = 0.0;
  std::string text;        // str, bytes, module
  std::string name;        // global / object class name
  std::vector<Node*> items;  // list, tuple, dict (key, value, ...), object state (1 dict node)
  std::unique_ptr<NdArray> array;  // array, pending array; dtype (its dtype field)
  size_t offset = 0;       // opcode that made it, for errors found when converting
};

class Reader {
 public:
  Reader(const std::string& data, const std::string& source, const PickleReadOptions& options)
      : data_(data), source_(source), options_(options) {}

  PickleValue run() {
    Node* result = parse();
    value_budget_ = options_.max_values_per_byte * data_.size() + 1024;
    byte_budget_ = 4 * data_.size() + (1u << 20);
    return materialize(result, 0);
  }

 private:
  [[noreturn]] void fail(size_t offset, const std::string& problem) const {
    throw PickleError(source_, offset, problem);
  }

  // ---- raw reads, all bounded by what remains ----
  size_t remaining() const { return data_.size() - pos_; }
  void need(size_t n, const char* what) const {
    if (n > remaining()) {
      fail(pos_, std::string("truncated ") + what + ": needs " + std::to_string(n) +
                     " bytes, " + std::to_string(remaining()) + " remain");
    }
  }
  uint64_t read_uint(int n, const char* what) {
    need(n, what);
    uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<uint64_t>(static_cast<uint8_t>(data_[pos_ + i])) << (8 * i);
    pos_ += n;
    return v;
  }
  // A length field followed by that many bytes: checked before anything is allocated.
  std::string read_counted(uint64_t length, size_t field_offset, const char* what) {
    if (length > remaining()) {
      fail(field_offset, std::string(what) + " declares " + std::to_string(length) +
                             " bytes but only " + std::to_string(remaining()) + " remain");
    }
    std::string out = data_.substr(pos_, static_cast<size_t>(length));
    pos_ += static_cast<size_t>(length);
    return out;
  }
  std::string read_line(const char* what) {
    size_t end = data_.find('\n', pos_);
    if (end == std::string::npos) fail(pos_, std::string("truncated ") + what + ": no newline");
    std::string out = data_.substr(pos_, end - pos_);
    pos_ = end + 1;
    return out;
  }

  // ---- nodes and the stack ----
  Node* make(NodeKind kind) {
    nodes_.emplace_back();
    nodes_.back().kind = kind;
    nodes_.back().offset = op_at_;
    return &nodes_.back();
  }
  void push(Node* node) { stack_.push_back(node); }
  size_t stack_floor() const { return marks_.empty() ? 0 : marks_.back(); }
  Node* pop(size_t at, const char* opcode) {
    if (stack_.size() <= stack_floor()) fail(at, std::string(opcode) + ": stack underflow");
    Node* n = stack_.back();
    stack_.pop_back();
    return n;
  }
  Node* top(size_t at, const char* opcode) {
    if (stack_.size() <= stack_floor()) fail(at, std::string(opcode) + ": stack underflow");
    return stack_.back();
  }
  // Items pushed since the last MARK; removes them and the mark.
  std::vector<Node*> pop_mark(size_t at, const char* opcode) {
    if (marks_.empty()) fail(at, std::string(opcode) + ": no MARK on the stack");
    size_t mark = marks_.back();
    marks_.pop_back();
    std::vector<Node*> items(stack_.begin() + mark, stack_.end());
    stack_.resize(mark);
    return items;
  }
  Node* expect(Node* n, NodeKind kind, size_t at, const std::string& what) {
    if (n->kind != kind) {
      fail(at, what + " must be a " + node_kind_name(kind) + ", got a " + node_kind_name(n->kind));
    }
    return n;
  }

  // ---- globals ----
  Node* resolve_global(const std::string& module, const std::string& name, size_t at) {
    const std::string full = module + "." + name;
    // Python resolves globals by import: a control character or space can never name one.
    auto plausible = [](const std::string& s) {
      if (s.empty()) return false;
      for (unsigned char c : s) {
        if (c <= ' ' || c == 0x7f) return false;
      }
      return true;
    };
    if (!plausible(module) || !plausible(name)) {
      fail(at, "global name '" + printable_text(full) + "' is empty or holds a control character or space");
    }
    Node* g = make(NodeKind::kGlobal);
    g->text = module;
    g->name = name;
    auto is = [&](std::initializer_list<const char*> spellings) {
      for (const char* s : spellings) {
        if (full == s) return true;
      }
      return false;
    };
    if (is({"numpy.core.multiarray._reconstruct", "numpy._core.multiarray._reconstruct"})) {
      g->integer = static_cast<int>(Global::kReconstruct);
    } else if (is({"numpy.ndarray", "numpy.core.multiarray.ndarray",
                   "numpy._core.multiarray.ndarray"})) {
      g->integer = static_cast<int>(Global::kNdarray);
    } else if (is({"numpy.dtype", "numpy.core.multiarray.dtype", "numpy._core.multiarray.dtype"})) {
      g->integer = static_cast<int>(Global::kDtype);
    } else if (is({"numpy.core.multiarray.scalar", "numpy._core.multiarray.scalar"})) {
      g->integer = static_cast<int>(Global::kScalar);
    } else if (is({"numpy.core.numeric._frombuffer", "numpy._core.numeric._frombuffer"})) {
      g->integer = static_cast<int>(Global::kFromBuffer);
    } else if (is({"_codecs.encode"})) {
      g->integer = static_cast<int>(Global::kCodecsEncode);
    } else if (is({"copyreg._reconstructor", "copy_reg._reconstructor"})) {
      g->integer = static_cast<int>(Global::kReconstructor);
    } else if (is({"builtins.object", "__builtin__.object"})) {
      g->integer = static_cast<int>(Global::kObjectBase);
    } else if (is({"builtins.bytes", "__builtin__.bytes", "builtins.bytearray",
                   "__builtin__.bytearray"})) {
      g->integer = static_cast<int>(Global::kBytesType);
    } else if (class_allowed(module, name)) {
      g->integer = static_cast<int>(Global::kClass);
    } else {
      fail(at, "global '" + full + "' is not allowed (only numpy arrays, dtypes, scalars and "
               "plain objects of allowed classes are read)");
    }
    return g;
  }
  bool class_allowed(const std::string& module, const std::string& name) const {
    for (const std::string& pattern : options_.object_classes) {
      if (pattern == module + "." + name) return true;
      if (pattern.size() > 2 && pattern.compare(0, 2, "*.") == 0 && pattern.substr(2) == name) {
        return true;
      }
    }
    return false;
  }
  static Global global_of(const Node* n) { return static_cast<Global>(n->integer); }
  static std::string global_name(const Node* n) { return n->text + "." + n->name; }

  // ---- numpy pieces ----
  Node* make_dtype(const Node* code, size_t at) {
    expect(const_cast<Node*>(code), NodeKind::kString, at, "numpy.dtype argument");
    DType dtype;
    if (!code->text.empty() && code->text[0] == '>' && code->text.size() > 2) {
      fail(at, "big-endian numpy dtype '" + code->text + "' is not supported");
    }
    if (!dtype_from_string(code->text, &dtype)) {
      fail(at, "numpy dtype '" + code->text +
                   "' is not supported (float32/64, int8/16/32/64, uint8, bool only)");
    }
    Node* d = make(NodeKind::kDtype);
    d->array = std::make_unique<NdArray>();
    d->array->dtype = dtype;
    return d;
  }
  void build_dtype(Node* d, Node* state, size_t at) {
    expect(state, NodeKind::kTuple, at, "numpy.dtype state");
    const auto& s = state->items;
    if (s.size() < 2) fail(at, "numpy.dtype state has " + std::to_string(s.size()) + " items");
    expect(s[1], NodeKind::kString, at, "numpy.dtype byte order");
    const std::string& order = s[1]->text;
    if (order == ">") fail(at, "big-endian numpy dtype is not supported");
    if (order != "<" && order != "|" && order != "=") {
      fail(at, "numpy.dtype byte order '" + order + "' is not understood");
    }
    for (size_t i = 2; i < s.size() && i < 5; ++i) {
      if (s[i]->kind != NodeKind::kNone) fail(at, "structured or sub-array numpy dtypes are not supported");
    }
    d->flag = true;
  }
  DType dtype_of(Node* d, size_t at, const char* what) {
    expect(d, NodeKind::kDtype, at, what);
    return d->array->dtype;
  }
  std::vector<int64_t> shape_of(Node* shape, size_t at) {
    if (shape->kind == NodeKind::kInt) return {shape->integer};
    expect(shape, NodeKind::kTuple, at, "numpy array shape");
    if (shape->items.size() > 32) fail(at, "numpy array has " + std::to_string(shape->items.size()) + " dimensions (at most 32)");
    std::vector<int64_t> dims;
    for (Node* d : shape->items) {
      expect(d, NodeKind::kInt, at, "numpy array dimension");
      if (d->integer < 0) fail(at, "numpy array dimension " + std::to_string(d->integer) + " is negative");
      dims.push_back(d->integer);
    }
    return dims;
  }
  static std::string shape_text(const std::vector<int64_t>& shape) {
    std::string s = "(";
    for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
    return s + (shape.size() == 1 ? ",)" : ")");
  }
  // The element count must match the bytes we hold; computed without overflow.
  void check_size(const NdArray& a, size_t at) {
    const uint64_t item = dtype_size(a.dtype);
    uint64_t n = 1;
    bool overflow = false;
    for (int64_t d : a.shape) {
      if (d != 0 && n > std::numeric_limits<uint64_t>::max() / item / static_cast<uint64_t>(d)) overflow = true;
      n *= static_cast<uint64_t>(d);
      if (overflow) break;
    }
    if (overflow || n * item != a.data.size()) {
      fail(at, "numpy array shape " + shape_text(a.shape) + " of " + dtype_name(a.dtype) +
                   (overflow ? " is too large" : " needs " + std::to_string(n * item) + " bytes") +
                   ", the data holds " + std::to_string(a.data.size()));
    }
  }
  std::string bytes_of(Node* n, size_t at, const char* what) {
    if (n->kind != NodeKind::kBytes) fail(at, std::string(what) + " must be bytes, got a " + node_kind_name(n->kind));
    return n->text;
  }
  void build_array(Node* a, Node* state, size_t at) {
    expect(state, NodeKind::kTuple, at, "numpy array state");
    std::vector<Node*> s = state->items;
    if (s.size() == 5) {
      expect(s[0], NodeKind::kInt, at, "numpy array state version");
      s.erase(s.begin());
    }
    if (s.size() != 4) fail(at, "numpy array state has " + std::to_string(state->items.size()) + " items, expected 5");
    NdArray& arr = *a->array;
    arr.shape = shape_of(s[0], at);
    arr.dtype = dtype_of(s[1], at, "numpy array dtype");
    if (s[2]->kind != NodeKind::kBool) fail(at, "numpy array is_fortran flag must be a bool");
    arr.fortran_order = s[2]->flag;
    if (s[3]->kind == NodeKind::kList) fail(at, "numpy array holds Python objects (object dtype), not supported");
    if (s[3]->kind == NodeKind::kString) {
      arr.data = latin1_bytes(s[3], at);
    } else {
      arr.data = bytes_of(s[3], at, "numpy array data");
    }
    check_size(arr, at);
    a->kind = NodeKind::kArray;
  }
  // Python 2 style byte strings arrive as text with code points below 256.
  std::string latin1_bytes(const Node* text, size_t at) {
    std::string out;
    const std::string& s = text->text;
    for (size_t i = 0; i < s.size();) {
      unsigned char c = s[i];
      uint32_t cp;
      if (c < 0x80) {
        cp = c;
        i += 1;
      } else if ((c & 0xE0) == 0xC0 && i + 1 < s.size()) {
        cp = ((c & 0x1F) << 6) | (static_cast<unsigned char>(s[i + 1]) & 0x3F);
        i += 2;
      } else {
        fail(at, "latin-1 text holds a character above U+00FF");
      }
      if (cp > 0xFF) fail(at, "latin-1 text holds a character above U+00FF");
      out.push_back(static_cast<char>(cp));
    }
    return out;
  }

  Node* reduce(Node* callable, Node* args, size_t at) {
    expect(callable, NodeKind::kGlobal, at, "REDUCE callable");
    expect(args, NodeKind::kTuple, at, "REDUCE arguments of " + global_name(callable));
    const auto& a = args->items;
    auto arity = [&](size_t n) {
      if (a.size() != n) {
        fail(at, global_name(callable) + " expects " + std::to_string(n) + " arguments, got " +
                     std::to_string(a.size()));
      }
    };
    switch (global_of(callable)) {
      case Global::kReconstruct: {
        arity(3);
        expect(a[0], NodeKind::kGlobal, at, "_reconstruct class");
        if (global_of(a[0]) != Global::kNdarray) fail(at, "_reconstruct of " + global_name(a[0]) + " is not supported");
        Node* n = make(NodeKind::kPendingArray);
        n->array = std::make_unique<NdArray>();
        return n;
      }
      case Global::kDtype:
        if (a.empty() || a.size() > 3) arity(3);
        return make_dtype(a[0], at);
      case Global::kScalar: {
        arity(2);
        Node* n = make(NodeKind::kArray);
        n->array = std::make_unique<NdArray>();
        n->array->dtype = dtype_of(a[0], at, "numpy scalar dtype");
        n->array->is_scalar = true;
        n->array->data = a[1]->kind == NodeKind::kString ? latin1_bytes(a[1], at)
                                                          : bytes_of(a[1], at, "numpy scalar data");
        check_size(*n->array, at);
        return n;
      }
      case Global::kFromBuffer: {
        arity(4);
        Node* n = make(NodeKind::kArray);
        n->array = std::make_unique<NdArray>();
        n->array->data = bytes_of(a[0], at, "_frombuffer buffer");
        n->array->dtype = dtype_of(a[1], at, "_frombuffer dtype");
        n->array->shape = shape_of(a[2], at);
        expect(a[3], NodeKind::kString, at, "_frombuffer order");
        if (a[3]->text != "C" && a[3]->text != "F") fail(at, "_frombuffer order '" + a[3]->text + "' is not C or F");
        n->array->fortran_order = a[3]->text == "F";
        check_size(*n->array, at);
        return n;
      }
      case Global::kCodecsEncode: {
        arity(2);
        expect(a[0], NodeKind::kString, at, "_codecs.encode text");
        expect(a[1], NodeKind::kString, at, "_codecs.encode encoding");
        if (a[1]->text != "latin1" && a[1]->text != "latin-1") {
          fail(at, "_codecs.encode with encoding '" + a[1]->text + "' is not supported");
        }
        Node* n = make(NodeKind::kBytes);
        n->text = latin1_bytes(a[0], at);
        return n;
      }
      case Global::kReconstructor: {
        arity(3);
        expect(a[0], NodeKind::kGlobal, at, "_reconstructor class");
        expect(a[1], NodeKind::kGlobal, at, "_reconstructor base");
        if (global_of(a[0]) != Global::kClass || global_of(a[1]) != Global::kObjectBase ||
            a[2]->kind != NodeKind::kNone) {
          fail(at, "_reconstructor of " + global_name(a[0]) + " is not supported");
        }
        return make_object(a[0]);
      }
      case Global::kBytesType: {
        if (a.size() > 1) arity(1);
        Node* n = make(NodeKind::kBytes);
        if (!a.empty()) n->text = bytes_of(a[0], at, "bytes() argument");
        return n;
      }
      case Global::kClass:
        if (!a.empty()) fail(at, global_name(callable) + " called with arguments is not supported");
        return make_object(callable);
      default:
        fail(at, "global '" + global_name(callable) + "' cannot be called");
    }
  }
  Node* make_object(const Node* cls) {
    Node* n = make(NodeKind::kObject);
    n->text = cls->text;
    n->name = cls->name;
    n->items.push_back(make(NodeKind::kDict));
    return n;
  }
  void build(Node* target, Node* state, size_t at) {
    switch (target->kind) {
      case NodeKind::kPendingArray:
      case NodeKind::kArray:
        if (target->array->is_scalar) fail(at, "BUILD on a numpy scalar");
        build_array(target, state, at);
        return;
      case NodeKind::kDtype: build_dtype(target, state, at); return;
      case NodeKind::kObject: {
        Node* dict = target->items[0];
        auto merge = [&](Node* d) {
          if (d->kind == NodeKind::kNone) return;
          expect(d, NodeKind::kDict, at, "object state");
          dict->items.insert(dict->items.end(), d->items.begin(), d->items.end());
        };
        if (state->kind == NodeKind::kTuple && state->items.size() == 2) {
          merge(state->items[0]);
          merge(state->items[1]);
        } else {
          merge(state);
        }
        return;
      }
      default: fail(at, std::string("BUILD on a ") + node_kind_name(target->kind) + " is not supported");
    }
  }

  Node* parse() {
    pos_ = 0;
    while (true) {
      if (pos_ >= data_.size()) fail(pos_, "truncated pickle: no STOP opcode");
      const size_t at = pos_;
      op_at_ = at;
      const uint8_t op = static_cast<uint8_t>(data_[pos_++]);
      switch (op) {
        case 0x80: {  // PROTO
          uint64_t v = read_uint(1, "PROTO");
          if (v > 5) fail(at, "pickle protocol " + std::to_string(v) + " is not supported (2 to 5)");
          break;
        }
        case 0x95: {  // FRAME: only a hint for buffering; its length must fit
          size_t field = pos_;
          uint64_t n = read_uint(8, "FRAME");
          if (n > remaining()) {
            fail(field, "FRAME declares " + std::to_string(n) + " bytes but only " +
                            std::to_string(remaining()) + " remain");
          }
          break;
        }
        case '.': {  // STOP
          if (stack_.empty()) fail(at, "STOP with an empty stack");
          return stack_.back();
        }
        case '(': marks_.push_back(stack_.size()); break;
        case '0': pop(at, "POP"); break;
        case '1': pop_mark(at, "POP_MARK"); break;
        case '2': push(top(at, "DUP")); break;
        case 'N': push(make(NodeKind::kNone)); break;
        case 0x88:
        case 0x89: {
          Node* n = make(NodeKind::kBool);
          n->flag = op == 0x88;
          push(n);
          break;
        }
        case 'K': push_int(static_cast<int64_t>(read_uint(1, "BININT1"))); break;
        case 'M': push_int(static_cast<int64_t>(read_uint(2, "BININT2"))); break;
        case 'J': push_int(static_cast<int32_t>(static_cast<uint32_t>(read_uint(4, "BININT")))); break;
        case 0x8a:
        case 0x8b: {  // LONG1, LONG4: little-endian two's complement
          size_t field = pos_;
          uint64_t n = op == 0x8a ? read_uint(1, "LONG1") : read_uint(4, "LONG4");
          if (op == 0x8b && n > 0x7fffffffu) fail(field, "LONG4 with a negative length");
          if (n > 8) fail(field, "integer of " + std::to_string(n) + " bytes does not fit in 64 bits");
          need(n, "LONG");
          uint64_t v = 0;
          for (uint64_t i = 0; i < n; ++i) v |= static_cast<uint64_t>(static_cast<uint8_t>(data_[pos_ + i])) << (8 * i);
          if (n > 0 && n < 8 && (static_cast<uint8_t>(data_[pos_ + n - 1]) & 0x80)) v |= ~uint64_t{0} << (8 * n);
          pos_ += n;
          push_int(static_cast<int64_t>(v));
          break;
        }
        case 'G': {  // BINFLOAT, big-endian
          need(8, "BINFLOAT");
          uint64_t bits = 0;
          for (int i = 0; i < 8; ++i) bits = (bits << 8) | static_cast<uint8_t>(data_[pos_ + i]);
          pos_ += 8;
          Node* n = make(NodeKind::kFloat);
          std::memcpy(&n->real, &bits, 8);
          push(n);
          break;
        }
        case 0x8c: push_text(NodeKind::kString, 1, "SHORT_BINUNICODE"); break;
        case 'X': push_text(NodeKind::kString, 4, "BINUNICODE"); break;
        case 0x8d: push_text(NodeKind::kString, 8, "BINUNICODE8"); break;
        case 'C': push_text(NodeKind::kBytes, 1, "SHORT_BINBYTES"); break;
        case 'B': push_text(NodeKind::kBytes, 4, "BINBYTES"); break;
        case 0x8e: push_text(NodeKind::kBytes, 8, "BINBYTES8"); break;
        case 0x96: push_text(NodeKind::kBytes, 8, "BYTEARRAY8"); break;
        case 'U': push_text(NodeKind::kBytes, 1, "SHORT_BINSTRING"); break;
        case 'T': {  // BINSTRING: a signed 4-byte length
          need(4, "BINSTRING");
          if (static_cast<uint8_t>(data_[pos_ + 3]) & 0x80) fail(pos_, "BINSTRING with a negative length");
          push_text(NodeKind::kBytes, 4, "BINSTRING");
          break;
        }
        case ']': push(make(NodeKind::kList)); break;
        case ')': push(make(NodeKind::kTuple)); break;
        case '}': push(make(NodeKind::kDict)); break;
        case 'l': {
          Node* n = make(NodeKind::kList);
          n->items = pop_mark(at, "LIST");
          push(n);
          break;
        }
        case 't': {
          Node* n = make(NodeKind::kTuple);
          n->items = pop_mark(at, "TUPLE");
          push(n);
          break;
        }
        case 0x85:
        case 0x86:
        case 0x87: {
          const size_t count = op - 0x84;
          if (stack_.size() < stack_floor() + count) fail(at, "TUPLE" + std::to_string(count) + ": stack underflow");
          Node* n = make(NodeKind::kTuple);
          n->items.assign(stack_.end() - count, stack_.end());
          stack_.resize(stack_.size() - count);
          push(n);
          break;
        }
        case 'd': {
          std::vector<Node*> items = pop_mark(at, "DICT");
          if (items.size() % 2) fail(at, "DICT with an odd number of items");
          Node* n = make(NodeKind::kDict);
          n->items = std::move(items);
          push(n);
          break;
        }
        case 'a': {
          Node* value = pop(at, "APPEND");
          Node* list = expect(top(at, "APPEND"), NodeKind::kList, at, "APPEND target");
          list->items.push_back(value);
          break;
        }
        case 'e': {
          std::vector<Node*> items = pop_mark(at, "APPENDS");
          Node* list = expect(top(at, "APPENDS"), NodeKind::kList, at, "APPENDS target");
          list->items.insert(list->items.end(), items.begin(), items.end());
          break;
        }
        case 's': {
          Node* value = pop(at, "SETITEM");
          Node* key = pop(at, "SETITEM");
          Node* dict = expect(top(at, "SETITEM"), NodeKind::kDict, at, "SETITEM target");
          dict->items.push_back(key);
          dict->items.push_back(value);
          break;
        }
        case 'u': {
          std::vector<Node*> items = pop_mark(at, "SETITEMS");
          if (items.size() % 2) fail(at, "SETITEMS with an odd number of items");
          Node* dict = expect(top(at, "SETITEMS"), NodeKind::kDict, at, "SETITEMS target");
          dict->items.insert(dict->items.end(), items.begin(), items.end());
          break;
        }
        case 'q': memo_put(read_uint(1, "BINPUT"), at); break;
        case 'r': memo_put(read_uint(4, "LONG_BINPUT"), at); break;
        case 0x94: memo_put(memo_.size(), at); break;
        case 'h': memo_get(read_uint(1, "BINGET"), at); break;
        case 'j': memo_get(read_uint(4, "LONG_BINGET"), at); break;
        case 'c': {  // GLOBAL: "module\nname\n"
          std::string module = read_line("GLOBAL module");
          std::string name = read_line("GLOBAL name");
          push(resolve_global(module, name, at));
          break;
        }
        case 0x93: {  // STACK_GLOBAL
          Node* name = pop(at, "STACK_GLOBAL");
          Node* module = pop(at, "STACK_GLOBAL");
          expect(module, NodeKind::kString, at, "STACK_GLOBAL module");
          expect(name, NodeKind::kString, at, "STACK_GLOBAL name");
          push(resolve_global(module->text, name->text, at));
          break;
        }
        case 'R': {
          Node* args = pop(at, "REDUCE");
          Node* callable = pop(at, "REDUCE");
          push(reduce(callable, args, at));
          break;
        }
        case 0x81:
        case 0x92: {  // NEWOBJ, NEWOBJ_EX
          Node* kwargs = op == 0x92 ? pop(at, "NEWOBJ_EX") : nullptr;
          Node* args = pop(at, "NEWOBJ");
          Node* cls = pop(at, "NEWOBJ");
          expect(cls, NodeKind::kGlobal, at, "NEWOBJ class");
          expect(args, NodeKind::kTuple, at, "NEWOBJ arguments");
          if (global_of(cls) != Global::kClass) fail(at, "NEWOBJ of '" + global_name(cls) + "' is not supported");
          if (!args->items.empty() || (kwargs && !kwargs->items.empty())) {
            fail(at, "NEWOBJ of " + global_name(cls) + " with arguments is not supported");
          }
          push(make_object(cls));
          break;
        }
        case 'b': {
          Node* state = pop(at, "BUILD");
          build(top(at, "BUILD"), state, at);
          break;
        }
        default: fail(at, unsupported_opcode(op));
      }
    }
  }

  static std::string unsupported_opcode(uint8_t op) {
    const char* name = nullptr;
    switch (op) {
      case 'P': name = "PERSID"; break;
      case 'Q': name = "BINPERSID"; break;
      case 'i': name = "INST"; break;
      case 'o': name = "OBJ"; break;
      case 0x82: case 0x83: case 0x84: name = "EXT"; break;
      case 0x8f: name = "EMPTY_SET"; break;
      case 0x90: name = "ADDITEMS"; break;
      case 0x91: name = "FROZENSET"; break;
      case 0x97: name = "NEXT_BUFFER (out-of-band data)"; break;
      case 0x98: name = "READONLY_BUFFER"; break;
      case 'I': case 'L': case 'F': case 'S': case 'V': case 'g': case 'p':
        name = "protocol 0 text opcode"; break;
    }
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02x", op);
    return std::string("unsupported opcode ") + hex + (name ? std::string(" (") + name + ")" : "");
  }

  void push_int(int64_t v) {
    Node* n = make(NodeKind::kInt);
    n->integer = v;
    push(n);
  }
  void push_text(NodeKind kind, int length_bytes, const char* opcode) {
    size_t field = pos_;
    uint64_t length = read_uint(length_bytes, opcode);
    Node* n = make(kind);
    const size_t start = pos_;
    n->text = read_counted(length, field, opcode);
    if (kind == NodeKind::kString) {
      size_t bad = utf8_error(n->text);
      if (bad != std::string::npos) fail(start + bad, std::string(opcode) + " holds invalid UTF-8");
    }
    push(n);
  }
  // Index of the first byte that is not valid UTF-8, or npos. Surrogates pass, as in
  // Python's 'surrogatepass' decoding of pickled str.
  static size_t utf8_error(const std::string& s) {
    size_t i = 0;
    while (i < s.size()) {
      const unsigned char c = s[i];
      int extra;
      uint32_t cp;
      if (c < 0x80) {
        ++i;
        continue;
      } else if ((c & 0xE0) == 0xC0) {
        extra = 1;
        cp = c & 0x1F;
      } else if ((c & 0xF0) == 0xE0) {
        extra = 2;
        cp = c & 0x0F;
      } else if ((c & 0xF8) == 0xF0) {
        extra = 3;
        cp = c & 0x07;
      } else {
        return i;
      }
      if (i + extra >= s.size()) return i;  // truncated sequence
      for (int k = 1; k <= extra; ++k) {
        const unsigned char cc = s[i + k];
        if ((cc & 0xC0) != 0x80) return i;
        cp = (cp << 6) | (cc & 0x3F);
      }
      static const uint32_t kMin[4] = {0, 0x80, 0x800, 0x10000};
      if (cp < kMin[extra] || cp > 0x10FFFF) return i;  // overlong or out of range
      i += extra + 1;
    }
    return std::string::npos;
  }
  void memo_put(uint64_t index, size_t at) {
    if (stack_.empty()) fail(at, "memo put with an empty stack");
    memo_[index] = stack_.back();
  }
  void memo_get(uint64_t index, size_t at) {
    auto it = memo_.find(index);
    if (it == memo_.end()) {
      fail(at, "memo index " + std::to_string(index) + " is not defined (the memo holds " +
                   std::to_string(memo_.size()) + " entries)");
    }
    push(it->second);
  }

  // ---- conversion to the value tree, bounded in depth and size ----
  void spend(const Node* n, size_t values, size_t bytes) {
    if (values > value_budget_ || bytes > byte_budget_) {
      fail(n->offset, "the pickle expands to too many values (shared references repeated)");
    }
    value_budget_ -= values;
    byte_budget_ -= bytes;
  }
  PickleValue materialize(const Node* n, int depth) {
    if (depth > options_.max_depth) {
      fail(n->offset, "nesting deeper than " + std::to_string(options_.max_depth) +
                             " levels (or a recursive structure)");
    }
    spend(n, 1, n->text.size() + (n->array ? n->array->data.size() : 0));
    switch (n->kind) {
      case NodeKind::kNone: return PickleValue();
      case NodeKind::kBool: return PickleValue::boolean(n->flag);
      case NodeKind::kInt: return PickleValue::integer(n->integer);
      case NodeKind::kFloat: return PickleValue::floating(n->real);
      case NodeKind::kString: return PickleValue::string(n->text);
      case NodeKind::kBytes: return PickleValue::bytes(n->text);
      case NodeKind::kList:
      case NodeKind::kTuple: {
        std::vector<PickleValue> items;
        items.reserve(n->items.size());
        for (const Node* c : n->items) items.push_back(materialize(c, depth + 1));
        return n->kind == NodeKind::kList ? PickleValue::list(std::move(items))
                                          : PickleValue::tuple(std::move(items));
      }
      case NodeKind::kDict: return materialize_dict(n, depth);
      case NodeKind::kArray: return PickleValue::array(*n->array);
      case NodeKind::kObject:
        return PickleValue::object(n->text, n->name, materialize_dict(n->items[0], depth + 1));
      case NodeKind::kGlobal:
        fail(n->offset, "global '" + global_name(n) + "' appears as a value");
      case NodeKind::kDtype:
        fail(n->offset, "a numpy dtype appears as a value (not supported)");
      case NodeKind::kPendingArray:
        fail(n->offset, "a numpy array was never given its state (BUILD missing)");
    }
    return PickleValue();
  }
  // Later keys replace earlier equal ones, as in Python; string and int keys are found by
  // hash, other keys are kept as they come.
  PickleValue materialize_dict(const Node* n, int depth) {
    PickleValue dict = PickleValue::dict();
    std::unordered_map<std::string, size_t> index;
    std::vector<PickleValue> flat;
    for (size_t i = 0; i + 1 < n->items.size(); i += 2) {
      const Node* k = n->items[i];
      std::string hash_key;
      if (k->kind == NodeKind::kString) hash_key = "s" + k->text;
      if (k->kind == NodeKind::kInt) hash_key = "i" + std::to_string(k->integer);
      PickleValue value = materialize(n->items[i + 1], depth + 1);
      if (!hash_key.empty()) {
        auto it = index.find(hash_key);
        if (it != index.end()) {
          flat[it->second + 1] = std::move(value);
          continue;
        }
        index.emplace(hash_key, flat.size());
      }
      flat.push_back(materialize(k, depth + 1));
      flat.push_back(std::move(value));
    }
    for (size_t i = 0; i < flat.size(); i += 2) dict.push_entry(std::move(flat[i]), std::move(flat[i + 1]));
    return dict;
  }

  const std::string& data_;
  const std::string& source_;
  const PickleReadOptions& options_;
  size_t pos_ = 0;
  size_t op_at_ = 0;
  std::deque<Node> nodes_;
  std::vector<Node*> stack_;
  std::vector<size_t> marks_;
  std::unordered_map<uint64_t, Node*> memo_;
  size_t value_budget_ = 0;
  size_t byte_budget_ = 0;
};

}  // namespace

PickleValue read_pickle(const std::string& data, const std::string& source,
                        const PickleReadOptions& options) {
  return Reader(data, source, options).run();
}

PickleValue read_pickle_file(const std::string& path, const PickleReadOptions& options) {
  return read_pickle(read_file_bytes(path), path, options);
}

}  // namespace motionopt
