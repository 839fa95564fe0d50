#include "geometry/mesh_file_precheck.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace motionopt {
namespace {

std::runtime_error error_at(const std::string& path, int64_t line, const std::string& what) {
  return std::runtime_error(path + ": line " + std::to_string(line) + ": " + what);
}

// Words as `stream >> word` reads them (split on " \t\n\v\f\r"), without a stream per line:
// the PLY body check calls this once per element.
std::vector<std::string> tokens_of(const std::string& line) {
  std::vector<std::string> tokens;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    size_t j = i;
    while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
    if (j > i) tokens.emplace_back(line, i, j - i);
    i = j;
  }
  return tokens;
}

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

// The next whitespace-separated word of `line` from `*at`, moving `*at` past it; empty at the end.
std::string next_word(const std::string& line, size_t* at) {
  size_t i = *at;
  while (i < line.size() && is_blank(line[i])) ++i;
  size_t j = i;
  while (j < line.size() && !is_blank(line[j])) ++j;
  *at = j;
  return line.substr(i, j - i);
}

// An OBJ face corner "v", "v/vt", "v//vn" or "v/vt/vn": the vertex index, 1-based or negative
// (relative to the vertices so far); 0 when it does not parse.
int64_t corner_vertex_index(const std::string& corner) {
  const std::string index = corner.substr(0, corner.find('/'));
  if (index.empty()) return 0;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(index.c_str(), &end, 10);
  if (errno != 0 || *end != '\0') return 0;
  return v;
}

// Hand-split rather than through streams: a 2M-triangle OBJ has millions of lines.
MeshFileDeclared precheck_obj(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open mesh file");
  MeshFileDeclared declared;
  declared.vertices = 0;
  int64_t line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    size_t at = 0;
    while (at < line.size() && is_blank(line[at])) ++at;
    if (at + 1 >= line.size() || !is_blank(line[at + 1])) continue;
    const char kind = line[at];
    at += 1;
    if (kind == 'v') {
      for (int k = 0; k < 3; ++k) {
        const std::string word = next_word(line, &at);
        if (word.empty()) throw error_at(path, line_number, "a vertex needs three coordinates");
        char* end = nullptr;
        const double x = std::strtod(word.c_str(), &end);
        if (end != word.c_str() + word.size()) {
          throw error_at(path, line_number, "vertex coordinate '" + word + "' is not a number");
        }
        if (!std::isfinite(x)) {
          throw error_at(path, line_number,
                         "vertex coordinate '" + word + "' is not a finite number");
        }
      }
      ++declared.vertices;
    } else if (kind == 'f') {
      int corners = 0;
      for (std::string word = next_word(line, &at); !word.empty() && word[0] != '#';
           word = next_word(line, &at)) {
        const int64_t v = corner_vertex_index(word);
        const int64_t resolved = v < 0 ? declared.vertices + v + 1 : v;
        if (v == 0 || resolved < 1 || resolved > declared.vertices) {
          throw error_at(path, line_number,
                         "face corner '" + word + "' names no vertex (" +
                             std::to_string(declared.vertices) + " defined before this line)");
        }
        ++corners;
      }
      if (corners < 3) throw error_at(path, line_number, "a face needs at least three vertices");
    }
  }
  return declared;
}

uint64_t parse_count(const std::string& path, int64_t line, const std::string& text,
                     const std::string& what) {
  char* end = nullptr;
  errno = 0;
  const unsigned long long n = std::strtoull(text.c_str(), &end, 10);
  // The whole word: a NUL inside it must not end the number early (fuzzing: "\0D..." read as 0).
  if (text.empty() || text[0] == '-' || errno != 0 || end != text.c_str() + text.size()) {
    throw error_at(path, line, what + " '" + text + "' is not a count");
  }
  return n;
}

void check_fits(const std::string& path, int64_t line, uint64_t count, const std::string& what,
                uint64_t file_bytes) {
  // Every element takes at least one byte, in ASCII and in binary files.
  if (count > file_bytes) {
    throw error_at(path, line,
                   what + " declares " + std::to_string(count) +
                       " entries but the whole file holds " + std::to_string(file_bytes) +
                       " bytes");
  }
}

bool is_ply_type(const std::string& t) {
  static const char* types[] = {"char",  "uchar",  "short",   "ushort", "int",   "uint",
                                "float", "double", "int8",    "uint8",  "int16", "uint16",
                                "int32", "uint32", "float32", "float64"};
  for (const char* type : types) {
    if (t == type) return true;
  }
  return false;
}

int ply_type_bytes(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "double" || t == "float64") return 8;
  return 4;
}

bool is_ply_integer(const std::string& t) {
  return is_ply_type(t) && t.find("float") == std::string::npos && t != "double";
}

struct PlyProperty {
  std::string count_type;  // empty: a scalar
  std::string type;
};
struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

std::runtime_error ply_body_error(const std::string& path, const PlyElement& e, uint64_t k,
                                  const std::string& what) {
  return std::runtime_error(path + ": element '" + e.name + "' #" + std::to_string(k) + ": " +
                            what);
}

// ASCII body: one element per line, a list's count no more than the words after it. OpenMesh
// reads a list's declared count of values even past the end of the file (fuzzing: a face
// "3000...0 0 1" spun for minutes).
void check_ply_ascii_body(const std::string& path, std::istream& in,
                          const std::vector<PlyElement>& elements) {
  for (const PlyElement& e : elements) {
    for (uint64_t k = 0; k < e.count; ++k) {
      std::string line;
      std::vector<std::string> t;
      while (t.empty()) {
        if (!std::getline(in, line)) throw ply_body_error(path, e, k, "the file ends before it");
        t = tokens_of(line);
      }
      size_t at = 0;
      for (const PlyProperty& p : e.properties) {
        if (at >= t.size()) throw ply_body_error(path, e, k, "fewer values than its properties");
        if (p.count_type.empty()) {
          ++at;
          continue;
        }
        char* end = nullptr;
        errno = 0;
        const unsigned long long n = std::strtoull(t[at].c_str(), &end, 10);
        if (t[at][0] == '-' || errno != 0 || end != t[at].c_str() + t[at].size() ||
            n > t.size() - at - 1) {
          throw ply_body_error(path, e, k,
                               "list count '" + t[at] + "' is not a count of the values after it");
        }
        at += 1 + n;
      }
    }
  }
}

uint64_t read_unsigned(std::istream& in, int bytes, bool big_endian, bool* negative,
                       bool is_signed) {
  unsigned char b[8] = {};
  in.read(reinterpret_cast<char*>(b), bytes);
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= uint64_t{b[big_endian ? bytes - 1 - i : i]} << (8 * i);
  *negative = is_signed && (v >> (8 * bytes - 1)) != 0;
  return v;
}

// Binary body: every list fits in what remains of the file. Reads forward only (a seek per
// face would cost a system call each on meshes of millions of faces).
void check_ply_binary_body(const std::string& path, std::istream& in, uint64_t file_bytes,
                           bool big_endian, const std::vector<PlyElement>& elements) {
  uint64_t at = static_cast<uint64_t>(in.tellg());
  for (const PlyElement& e : elements) {
    bool has_list = false;
    uint64_t row = 0;
    for (const PlyProperty& p : e.properties) {
      has_list = has_list || !p.count_type.empty();
      row += ply_type_bytes(p.type);
    }
    if (!has_list) {  // fixed-size rows: one multiplication
      if (e.count > (file_bytes - at) / std::max<uint64_t>(row, 1)) {
        throw ply_body_error(path, e, (file_bytes - at) / std::max<uint64_t>(row, 1),
                             "the file ends before it");
      }
      at += e.count * row;
      in.seekg(static_cast<std::streamoff>(at));
      continue;
    }
    for (uint64_t k = 0; k < e.count; ++k) {
      for (const PlyProperty& p : e.properties) {
        if (p.count_type.empty()) {
          at += ply_type_bytes(p.type);
          in.ignore(ply_type_bytes(p.type));
          continue;
        }
        const int count_bytes = ply_type_bytes(p.count_type);
        if (at + count_bytes > file_bytes) throw ply_body_error(path, e, k, "the file ends before it");
        bool negative = false;
        const uint64_t n = read_unsigned(in, count_bytes, big_endian, &negative,
                                         p.count_type[0] != 'u');
        at += count_bytes;
        if (negative || n > (file_bytes - at) / ply_type_bytes(p.type)) {
          throw ply_body_error(path, e, k,
                               negative ? std::string("a list count is negative")
                                        : "list count " + std::to_string(n) +
                                              " runs past the end of the file");
        }
        at += n * ply_type_bytes(p.type);
        in.ignore(static_cast<std::streamsize>(n * ply_type_bytes(p.type)));
      }
      if (at > file_bytes) throw ply_body_error(path, e, k, "the file ends inside it");
    }
  }
}

MeshFileDeclared precheck_ply(const std::string& path, uint64_t file_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open mesh file");
  MeshFileDeclared declared;
  uint64_t total = 0;
  int64_t line_number = 0;
  std::string format;
  std::vector<PlyElement> elements;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_number == 1 && line != "ply") throw error_at(path, 1, "a PLY file starts with 'ply'");
    if (line_number == 1) continue;
    if (line == "end_header") {
      if (format == "ascii") {
        check_ply_ascii_body(path, in, elements);
      } else if (!format.empty()) {
        check_ply_binary_body(path, in, file_bytes, format == "binary_big_endian", elements);
      }
      return declared;
    }
    // Only the header lines PLY defines: OpenMesh loops forever on some it does not expect
    // (found by fuzzing: "element vertex/3").
    const std::vector<std::string> t = tokens_of(line);
    const std::string keyword = t.empty() ? "" : t[0];
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "format") {
      // Version 1.0 is the only one; OpenMesh loops forever on others ("ascii u\x1e0").
      if (t.size() != 3 || t[2] != "1.0" ||
          (t[1] != "ascii" && t[1] != "binary_little_endian" && t[1] != "binary_big_endian"))
        throw error_at(path, line_number,
                       "expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      format = t[1];
    } else if (keyword == "element") {
      if (t.size() != 3) throw error_at(path, line_number, "expected 'element <name> <count>'");
      const uint64_t n = parse_count(path, line_number, t[2], "element '" + t[1] + "' count");
      total += n;
      check_fits(path, line_number, total, "the header (up to element '" + t[1] + "')", file_bytes);
      if (t[1] == "vertex") declared.vertices = static_cast<int64_t>(n);
      elements.push_back(PlyElement{t[1], n, {}});
    } else if (keyword == "property") {
      const bool list =
          t.size() == 5 && t[1] == "list" && is_ply_integer(t[2]) && is_ply_type(t[3]);
      const bool scalar = t.size() == 3 && is_ply_type(t[1]);
      if (!list && !scalar)
        throw error_at(path, line_number,
                       "expected 'property <type> <name>' or 'property list <integer type> "
                       "<type> <name>'");
      // OpenMesh reads past its (empty) element list otherwise (fuzzing: a crash).
      if (elements.empty()) throw error_at(path, line_number, "a property before any 'element' line");
      elements.back().properties.push_back(list ? PlyProperty{t[2], t[3]} : PlyProperty{"", t[1]});
    } else {
      throw error_at(path, line_number, "'" + line.substr(0, 40) + "' is not a PLY header line");
    }
    if (line_number > 10000) break;
  }
  throw std::runtime_error(path + ": PLY header has no 'end_header' line");
}

// Split on spaces and tabs only: OpenMesh does not read other whitespace as a separator.
std::vector<std::string> words_of(const std::string& line) {
  std::vector<std::string> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
    if (j > i) words.push_back(line.substr(i, j - i));
    i = j;
  }
  return words;
}

bool is_off_keyword(const std::string& key) {
  // [ST][C][N][4][n]OFF, the prefixes in this order.
  static const char* prefixes[] = {"ST", "C", "N", "4", "n"};
  size_t at = 0;
  for (const char* prefix : prefixes) {
    const std::string p(prefix);
    if (key.compare(at, p.size(), p) == 0) at += p.size();
  }
  return key.substr(at) == "OFF";
}

// The layout OpenMesh reads: the keyword alone on its line (or with BINARY), then
// "<vertices> <faces> <edges>" on the next line that is not a comment.
// The words of an OFF line. OpenMesh's OFF reader does not skip '#' comments: it misreads
// the numbers after one (seen: faces silently dropped; counts read as garbage and a 2 GB
// allocation, found by fuzzing), so a comment is an error here.
std::vector<std::string> off_words(const std::string& path, int64_t line_number,
                                   std::string line) {
  if (line.find('#') != std::string::npos) {
    throw error_at(path, line_number,
                   "a '#' comment: the OFF reader (OpenMesh) does not skip comments and would "
                   "misread the file; remove the comment lines");
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return words_of(line);
}

// One vertex or face per line. OpenMesh reads a face's corner count and then that many
// indices even past the end of the file (fuzzing: "66666666621" spun for minutes).
void check_off_body(const std::string& path, std::istream& in, int64_t line_number, uint64_t nv,
                    uint64_t nf) {
  uint64_t vertices = 0, faces = 0;
  for (std::string line; faces < nf && std::getline(in, line);) {
    ++line_number;
    const std::vector<std::string> words = off_words(path, line_number, line);
    if (words.empty()) continue;
    if (vertices < nv) {
      if (words.size() < 3) throw error_at(path, line_number, "a vertex needs three coordinates");
      ++vertices;
      continue;
    }
    const uint64_t corners = parse_count(path, line_number, words[0], "face corner count");
    if (corners < 3 || corners > words.size() - 1) {
      throw error_at(
          path, line_number,
          "a face lists its corner count (at least 3) and then that many vertex indices");
    }
    for (uint64_t k = 1; k <= corners; ++k) {
      if (parse_count(path, line_number, words[k], "vertex index") >= nv) {
        throw error_at(
            path, line_number,
            "vertex index '" + words[k] + "' is not below the vertex count " + std::to_string(nv));
      }
    }
    ++faces;
  }
  if (vertices < nv || faces < nf) {
    throw std::runtime_error(path + ": OFF header declares " + std::to_string(nv) +
                             " vertices and " + std::to_string(nf) + " faces but the file holds " +
                             std::to_string(vertices) + " and " + std::to_string(faces));
  }
}

MeshFileDeclared precheck_off(const std::string& path, uint64_t file_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open mesh file");
  int64_t line_number = 0;
  bool seen_keyword = false;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    const std::vector<std::string> words = off_words(path, line_number, line);
    if (words.empty()) continue;
    if (!seen_keyword) {
      const bool binary = words.size() == 2 && words[1] == "BINARY";
      if (!is_off_keyword(words[0]) || (words.size() != 1 && !binary)) {
        throw error_at(path, line_number,
                       "expected the OFF keyword (e.g. 'OFF') alone on the first line");
      }
      // Binary counts, or a dimension line first: left to the reader.
      if (binary || words[0].find("nOFF") != std::string::npos) return MeshFileDeclared{};
      seen_keyword = true;
      continue;
    }
    if (words.size() != 3)
      throw error_at(path, line_number, "expected '<vertices> <faces> <edges>'");
    const uint64_t nv = parse_count(path, line_number, words[0], "vertex count");
    const uint64_t nf = parse_count(path, line_number, words[1], "face count");
    parse_count(path, line_number, words[2], "edge count");
    check_fits(path, line_number, nv + nf, "the header", file_bytes);
    check_off_body(path, in, line_number, nv, nf);
    MeshFileDeclared declared;
    declared.vertices = static_cast<int64_t>(nv);
    return declared;
  }
  throw std::runtime_error(path + ": OFF header has no vertex and face counts");
}

}  // namespace

MeshFileDeclared precheck_mesh_file(const std::string& path, const std::string& extension) {
  std::error_code ec;
  const uint64_t bytes = std::filesystem::file_size(path, ec);
  if (ec) throw std::runtime_error(path + ": cannot open mesh file (" + ec.message() + ")");
  if (extension == "obj") return precheck_obj(path);
  if (extension == "ply") return precheck_ply(path, bytes);
  if (extension == "off") return precheck_off(path, bytes);
  return MeshFileDeclared{};
}

}  // namespace motionopt
