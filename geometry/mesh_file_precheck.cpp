#include "geometry/mesh_file_precheck.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace motionopt {
namespace {

std::runtime_error error_at(const std::string& path, int64_t line, const std::string& what) {
  return std::runtime_error(path + ": line " + std::to_string(line) + ": " + what);
}

std::vector<std::string> tokens_of(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> tokens;
  for (std::string t; in >> t;) tokens.push_back(t);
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
        if (*end != '\0') {
          throw error_at(path, line_number, "vertex coordinate '" + word + "' is not a number");
        }
        if (!std::isfinite(x)) {
          throw error_at(path, line_number, "vertex coordinate '" + word + "' is not a finite number");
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
  if (text.empty() || text[0] == '-' || errno != 0 || *end != '\0') {
    throw error_at(path, line, what + " '" + text + "' is not a count");
  }
  return n;
}

void check_fits(const std::string& path, int64_t line, uint64_t count, const std::string& what,
                uint64_t file_bytes) {
  // Every element takes at least one byte, in ASCII and in binary files.
  if (count > file_bytes) {
    throw error_at(path, line, what + " declares " + std::to_string(count) +
                                   " entries but the whole file holds " +
                                   std::to_string(file_bytes) + " bytes");
  }
}

MeshFileDeclared precheck_ply(const std::string& path, uint64_t file_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open mesh file");
  MeshFileDeclared declared;
  uint64_t total = 0;
  int64_t line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_number == 1 && line != "ply") throw error_at(path, 1, "a PLY file starts with 'ply'");
    if (line == "end_header") return declared;
    const std::vector<std::string> t = tokens_of(line);
    if (t.size() >= 3 && t[0] == "element") {
      const uint64_t n = parse_count(path, line_number, t[2], "element '" + t[1] + "' count");
      total += n;
      check_fits(path, line_number, total, "the header (up to element '" + t[1] + "')", file_bytes);
      if (t[1] == "vertex") declared.vertices = static_cast<int64_t>(n);
    }
    if (line_number > 10000) break;
  }
  throw std::runtime_error(path + ": PLY header has no 'end_header' line");
}

MeshFileDeclared precheck_off(const std::string& path, uint64_t file_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open mesh file");
  std::vector<std::string> header;  // the words after the OFF keyword, then the counts
  int64_t line_number = 0;
  bool seen_keyword = false;
  for (std::string line; std::getline(in, line) && header.size() < 3;) {
    ++line_number;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::vector<std::string> t = tokens_of(line);
    if (t.empty()) continue;
    if (!seen_keyword) {
      const std::string& key = t[0];
      if (key.size() < 3 || key.compare(key.size() - 3, 3, "OFF") != 0) {
        throw error_at(path, line_number, "an OFF file starts with 'OFF'");
      }
      if (key.find("nOFF") != std::string::npos) return MeshFileDeclared{};  // dimension first
      seen_keyword = true;
      t.erase(t.begin());
      if (!t.empty() && t[0] == "BINARY") return MeshFileDeclared{};  // counts are binary
    }
    for (const std::string& word : t) header.push_back(word);
  }
  if (header.size() < 2) throw std::runtime_error(path + ": OFF header has no vertex and face counts");
  MeshFileDeclared declared;
  const uint64_t nv = parse_count(path, line_number, header[0], "vertex count");
  const uint64_t nf = parse_count(path, line_number, header[1], "face count");
  check_fits(path, line_number, nv + nf, "the header", file_bytes);
  declared.vertices = static_cast<int64_t>(nv);
  return declared;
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
