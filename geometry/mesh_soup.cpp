#include "geometry/mesh_soup.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "geometry/mesh_file_extension.h"
#include "geometry/mesh_file_precheck.h"

namespace motionopt {
namespace {

std::string read_whole_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open mesh file");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.empty()) throw std::runtime_error(path + ": empty mesh file (0 bytes)");
  return bytes;
}

std::vector<std::string> words_of(const std::string& line) {
  std::vector<std::string> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    size_t j = i;
    while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
    if (j > i) words.emplace_back(line, i, j - i);
    i = j;
  }
  return words;
}

// Splits into lines (with "\r\n" or "\n"); lines keep no terminator.
std::vector<std::string> lines_of(const std::string& text, size_t from = 0) {
  std::vector<std::string> lines;
  size_t i = from;
  while (i < text.size()) {
    size_t j = text.find('\n', i);
    if (j == std::string::npos) j = text.size();
    lines.emplace_back(text, i, j - i);
    i = j + 1;
  }
  return lines;
}

// Collects faces and counts degenerate and repeated ones (left out unless kEvery).
class SoupBuilder {
 public:
  SoupBuilder(std::string path, SoupFaces faces) : path_(std::move(path)), faces_(faces) {
    soup_.mesh.source = path_;
  }

  std::runtime_error error(const std::string& where, const std::string& what) const {
    return std::runtime_error(path_ + ": " + where + ": " + what);
  }

  double number(const std::string& word, const std::string& where) const {
    errno = 0;
    char* end = nullptr;
    const double x = std::strtod(word.c_str(), &end);
    if (end == word.c_str() || *end != '\0' || errno == ERANGE)
      throw error(where, "'" + word + "' is not a number");
    if (!std::isfinite(x))
      throw error(where, "a coordinate is not a finite number ('" + word + "')");
    return x;
  }

  int add_vertex(const Eigen::Vector3d& v, const std::string& where) {
    if (!v.allFinite()) throw error(where, "a vertex coordinate is not a finite number");
    soup_.mesh.vertices.push_back(v);
    return static_cast<int>(soup_.mesh.vertices.size()) - 1;
  }
  int num_vertices() const { return static_cast<int>(soup_.mesh.vertices.size()); }

  // A polygon of vertex indices (already range-checked), fanned from its first corner.
  void add_polygon(const std::vector<int>& corners) {
    for (size_t k = 1; k + 1 < corners.size(); ++k)
      add_triangle(corners[0], corners[k], corners[k + 1]);
  }

  MeshSoup finish(const std::string& what_was_read) {
    if (soup_.stats.faces_in_file == 0)
      throw std::runtime_error(path_ + ": empty mesh: " + what_was_read + " but no faces");
    if (soup_.stats.kept() == 0)
      throw std::runtime_error(path_ + ": no face of non-zero area (" +
                               describe_soup_problems(soup_.stats) + ")");
    return std::move(soup_);
  }

 private:
  void add_triangle(int a, int b, int c) {
    ++soup_.stats.faces_in_file;
    const std::vector<Eigen::Vector3d>& v = soup_.mesh.vertices;
    const Eigen::Vector3d ab = v[b] - v[a], ac = v[c] - v[a], bc = v[c] - v[b];
    const double longest2 = std::max({ab.squaredNorm(), ac.squaredNorm(), bc.squaredNorm()});
    // Twice the area against the longest edge squared: 0 for collinear corners, scale free.
    if (a == b || b == c || a == c || !(ab.cross(ac).norm() > 1e-12 * longest2)) {
      ++soup_.stats.degenerate;
      if (faces_ == SoupFaces::kEvery) soup_.mesh.triangles.emplace_back(a, b, c);
      return;
    }
    std::array<std::array<double, 3>, 3> key;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& p = v[k == 0 ? a : (k == 1 ? b : c)];
      key[k] = {p.x(), p.y(), p.z()};
    }
    std::sort(key.begin(), key.end());
    if (!seen_.insert(key).second) {
      ++soup_.stats.duplicate;
      if (faces_ == SoupFaces::kEvery) soup_.mesh.triangles.emplace_back(a, b, c);
      return;
    }
    soup_.mesh.triangles.emplace_back(a, b, c);
  }

  std::string path_;
  SoupFaces faces_;
  MeshSoup soup_;
  std::set<std::array<std::array<double, 3>, 3>> seen_;
};

// ---- STL ----------------------------------------------------------------------------------

uint32_t little_u32(const char* p) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(p[i]);
  return v;
}

float little_f32(const char* p) {
  const uint32_t bits = little_u32(p);
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

MeshSoup read_binary_stl(const std::string& path, const std::string& bytes, uint32_t count, SoupFaces faces) {
  SoupBuilder soup(path, faces);
  for (uint32_t i = 0; i < count; ++i) {
    const char* facet = bytes.data() + 84 + 50 * static_cast<size_t>(i);
    std::vector<int> corners;
    for (int k = 0; k < 3; ++k) {
      const char* p = facet + 12 + 12 * k;
      const Eigen::Vector3d v(little_f32(p), little_f32(p + 4), little_f32(p + 8));
      corners.push_back(soup.add_vertex(v, "facet " + std::to_string(i)));
    }
    soup.add_polygon(corners);
  }
  return soup.finish("a binary STL header counting 0 triangles");
}

MeshSoup read_ascii_stl(const std::string& path, const std::string& text, SoupFaces faces) {
  SoupBuilder soup(path, faces);
  std::vector<int> facet;
  bool in_facet = false;
  int64_t line_number = 0;
  for (const std::string& line : lines_of(text)) {
    ++line_number;
    const std::string where = "line " + std::to_string(line_number);
    const std::vector<std::string> w = words_of(line);
    if (w.empty()) continue;
    const std::string& key = w[0];
    if (key == "solid" || key == "endsolid" || key == "outer" || key == "endloop") continue;
    if (key == "facet") {
      if (in_facet) throw soup.error(where, "'facet' before the previous facet's 'endfacet'");
      in_facet = true;
      facet.clear();
    } else if (key == "vertex") {
      if (!in_facet) throw soup.error(where, "'vertex' outside a facet");
      if (w.size() != 4) throw soup.error(where, "a vertex needs three coordinates");
      facet.push_back(
          soup.add_vertex(Eigen::Vector3d(soup.number(w[1], where), soup.number(w[2], where),
                                          soup.number(w[3], where)),
                          where));
    } else if (key == "endfacet") {
      if (!in_facet) throw soup.error(where, "'endfacet' without 'facet'");
      if (facet.size() < 3)
        throw soup.error(
            where, "a facet needs three vertices, this one has " + std::to_string(facet.size()));
      soup.add_polygon(facet);
      in_facet = false;
    } else {
      throw soup.error(where, "unexpected '" + key.substr(0, 40) +
                                  "' in an ASCII STL (expected facet, vertex, endfacet...)");
    }
  }
  if (in_facet)
    throw std::runtime_error(path + ": truncated ASCII STL: the last facet has no 'endfacet'");
  return soup.finish("an ASCII STL");
}

MeshSoup read_stl(const std::string& path, SoupFaces faces) {
  const std::string bytes = read_whole_file(path);
  const size_t size = bytes.size();
  if (size >= 84) {
    const uint32_t count = little_u32(bytes.data() + 80);
    if (size == 84 + 50 * static_cast<uint64_t>(count)) return read_binary_stl(path, bytes, count, faces);
  }
  size_t start = 0;
  while (start < size && std::isspace(static_cast<unsigned char>(bytes[start]))) ++start;
  const bool says_solid = bytes.compare(start, 5, "solid") == 0;
  const bool has_facets = says_solid && bytes.find("facet", start + 5) != std::string::npos;
  if (has_facets && bytes.find('\0') == std::string::npos) return read_ascii_stl(path, bytes, faces);
  if (size < 84)
    throw std::runtime_error(path + ": not an STL: " + std::to_string(size) +
                             " bytes, too short for a binary STL (84 at least) and not ASCII "
                             "('solid' ... 'facet')");
  const uint64_t count = little_u32(bytes.data() + 80);
  throw std::runtime_error(path +
                           ": binary STL size disagrees with its triangle count: the header "
                           "counts " +
                           std::to_string(count) + " triangles (" +
                           std::to_string(84 + 50 * count) + " bytes) but the file has " +
                           std::to_string(size) + " bytes");
}

// ---- OBJ ----------------------------------------------------------------------------------

MeshSoup read_obj(const std::string& path, SoupFaces faces) {
  precheck_mesh_file(path, "obj");
  const std::string text = read_whole_file(path);
  SoupBuilder soup(path, faces);
  int64_t line_number = 0;
  for (const std::string& line : lines_of(text)) {
    ++line_number;
    const std::vector<std::string> w = words_of(line);
    if (w.empty()) continue;
    const std::string where = "line " + std::to_string(line_number);
    if (w[0] == "v") {
      if (w.size() < 4) throw soup.error(where, "a vertex needs three coordinates");
      soup.add_vertex(Eigen::Vector3d(soup.number(w[1], where), soup.number(w[2], where),
                                      soup.number(w[3], where)),
                      where);
    } else if (w[0] == "f") {
      std::vector<int> corners;
      for (size_t k = 1; k < w.size(); ++k) {
        const std::string index = w[k].substr(0, w[k].find('/'));
        errno = 0;
        char* end = nullptr;
        const long long i = std::strtoll(index.c_str(), &end, 10);
        const long long n = soup.num_vertices();
        const long long v = i < 0 ? n + i : i - 1;
        if (index.empty() || *end != '\0' || errno != 0 || i == 0 || v < 0 || v >= n)
          throw soup.error(where, "face corner '" + w[k] + "' names no vertex defined before it (" +
                                      std::to_string(n) + " so far)");
        corners.push_back(static_cast<int>(v));
      }
      if (corners.size() < 3) throw soup.error(where, "a face needs three vertices");
      soup.add_polygon(corners);
    }
  }
  return soup.finish(std::to_string(soup.num_vertices()) + " vertices");
}

// ---- PLY ----------------------------------------------------------------------------------

struct PlyProperty {
  std::string name, type, count_type;  // count_type empty: a scalar
};
struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

int ply_bytes(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32")
    return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

// Reads PLY values one by one from the body, ASCII or binary.
class PlyBody {
 public:
  PlyBody(const std::string& path, const std::string& bytes, size_t at, int format)
      : path_(path), bytes_(bytes), at_(at), format_(format) {}

  double value(const std::string& type) {
    if (format_ == 0) return ascii_value();
    const int n = ply_bytes(type);
    if (at_ + n > bytes_.size()) throw std::runtime_error(path_ + ": truncated PLY body");
    unsigned char b[8];
    for (int i = 0; i < n; ++i) b[i] = static_cast<unsigned char>(bytes_[at_ + i]);
    if (format_ == 2) std::reverse(b, b + n);  // big endian -> little
    at_ += n;
    const bool is_signed = type[0] != 'u';
    if (type == "float" || type == "float32") {
      float f;
      std::memcpy(&f, b, 4);
      return f;
    }
    if (type == "double" || type == "float64") {
      double d;
      std::memcpy(&d, b, 8);
      return d;
    }
    uint64_t u = 0;
    for (int i = n - 1; i >= 0; --i) u = (u << 8) | b[i];
    if (is_signed && n < 8 && (u >> (8 * n - 1)) != 0)
      return static_cast<double>(u) - std::ldexp(1.0, 8 * n);
    return static_cast<double>(u);
  }

 private:
  double ascii_value() {
    while (at_ < bytes_.size() && std::isspace(static_cast<unsigned char>(bytes_[at_]))) ++at_;
    size_t end = at_;
    while (end < bytes_.size() && !std::isspace(static_cast<unsigned char>(bytes_[end]))) ++end;
    if (end == at_) throw std::runtime_error(path_ + ": truncated PLY body");
    const std::string word = bytes_.substr(at_, end - at_);
    at_ = end;
    errno = 0;
    char* stop = nullptr;
    const double x = std::strtod(word.c_str(), &stop);
    if (*stop != '\0' || errno == ERANGE)
      throw std::runtime_error(path_ + ": PLY value '" + word.substr(0, 40) + "' is not a number");
    return x;
  }

  const std::string& path_;
  const std::string& bytes_;
  size_t at_;
  int format_;  // 0 ascii, 1 binary little endian, 2 binary big endian
};

MeshSoup read_ply(const std::string& path, SoupFaces faces) {
  precheck_mesh_file(path, "ply");
  const std::string bytes = read_whole_file(path);
  const size_t end_header = bytes.find("end_header");
  if (end_header == std::string::npos) throw std::runtime_error(path + ": PLY without end_header");
  size_t body = bytes.find('\n', end_header);
  body = body == std::string::npos ? bytes.size() : body + 1;
  int format = -1;
  std::vector<PlyElement> elements;
  for (const std::string& line : lines_of(bytes.substr(0, end_header))) {
    const std::vector<std::string> w = words_of(line);
    if (w.empty()) continue;
    if (w[0] == "format" && w.size() >= 2) {
      format = w[1] == "ascii"                  ? 0
               : w[1] == "binary_little_endian" ? 1
               : w[1] == "binary_big_endian"    ? 2
                                                : -1;
    } else if (w[0] == "element" && w.size() == 3) {
      elements.push_back({w[1], std::strtoull(w[2].c_str(), nullptr, 10), {}});
    } else if (w[0] == "property" && !elements.empty()) {
      if (w.size() == 5 && w[1] == "list")
        elements.back().properties.push_back({w[4], w[3], w[2]});
      else if (w.size() == 3)
        elements.back().properties.push_back({w[2], w[1], ""});
      else
        throw std::runtime_error(path + ": PLY property line '" + line.substr(0, 80) +
                                 "' is neither 'property TYPE NAME' nor 'property list C T NAME'");
      const PlyProperty& p = elements.back().properties.back();
      if (ply_bytes(p.type) == 0 || (!p.count_type.empty() && ply_bytes(p.count_type) == 0))
        throw std::runtime_error(path + ": PLY property '" + p.name + "' has an unknown type");
    }
  }
  if (format < 0) throw std::runtime_error(path + ": PLY format must be ascii or binary");
  SoupBuilder soup(path, faces);
  PlyBody reader(path, bytes, body, format);
  for (const PlyElement& e : elements) {
    int xyz[3] = {-1, -1, -1};
    int face_list = -1;
    for (size_t k = 0; k < e.properties.size(); ++k) {
      const PlyProperty& p = e.properties[k];
      if (p.count_type.empty() && (p.name == "x" || p.name == "y" || p.name == "z"))
        xyz[p.name[0] - 'x'] = static_cast<int>(k);
      if (!p.count_type.empty() && (p.name == "vertex_indices" || p.name == "vertex_index"))
        face_list = static_cast<int>(k);
    }
    const bool vertex = e.name == "vertex", face = e.name == "face";
    if (vertex && (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0))
      throw std::runtime_error(path + ": PLY vertex element without x, y and z");
    for (uint64_t i = 0; i < e.count; ++i) {
      const std::string where = e.name + " " + std::to_string(i);
      Eigen::Vector3d position = Eigen::Vector3d::Zero();
      std::vector<int> corners;
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const PlyProperty& p = e.properties[k];
        if (p.count_type.empty()) {
          const double x = reader.value(p.type);
          for (int c = 0; c < 3; ++c)
            if (xyz[c] == static_cast<int>(k)) position[c] = x;
          continue;
        }
        const double n = reader.value(p.count_type);
        if (!(n >= 0 && n <= 1e6) || n != std::floor(n))
          throw soup.error(where, "list count " + std::to_string(n) + " is not a small count");
        for (int c = 0; c < static_cast<int>(n); ++c) {
          const double index = reader.value(p.type);
          if (face && static_cast<int>(k) == face_list) {
            if (!(index >= 0 && index < soup.num_vertices()) || index != std::floor(index))
              throw soup.error(where, "index " + std::to_string(index) + " names no vertex (" +
                                          std::to_string(soup.num_vertices()) + " read)");
            corners.push_back(static_cast<int>(index));
          }
        }
      }
      if (vertex) soup.add_vertex(position, where);
      if (face && face_list >= 0) {
        if (corners.size() < 3) throw soup.error(where, "a face needs three vertices");
        soup.add_polygon(corners);
      }
    }
  }
  return soup.finish(std::to_string(soup.num_vertices()) + " vertices");
}

// ---- OFF ----------------------------------------------------------------------------------

MeshSoup read_off(const std::string& path, SoupFaces faces) {
  precheck_mesh_file(path, "off");
  const std::string text = read_whole_file(path);
  SoupBuilder soup(path, faces);
  std::vector<std::vector<std::string>> lines;
  std::vector<int64_t> numbers;
  int64_t line_number = 0;
  for (const std::string& line : lines_of(text)) {
    ++line_number;
    std::vector<std::string> w = words_of(line);
    if (w.empty()) continue;
    lines.push_back(std::move(w));
    numbers.push_back(line_number);
  }
  if (lines.size() < 2 || lines[0][0] != "OFF" || lines[1].size() < 2)
    throw std::runtime_error(path + ": expected 'OFF' then the vertex and face counts");
  const std::string counts = "line " + std::to_string(numbers[1]);
  const double nv = soup.number(lines[1][0], counts), nf = soup.number(lines[1][1], counts);
  if (!(nv >= 0 && nf >= 0) || lines.size() < 2 + nv + nf)
    throw std::runtime_error(path +
                             ": truncated OFF: it declares more vertices or faces than it has");
  size_t at = 2;
  for (int64_t i = 0; i < static_cast<int64_t>(nv); ++i, ++at) {
    const std::string where = "line " + std::to_string(numbers[at]);
    if (lines[at].size() < 3) throw soup.error(where, "a vertex needs three coordinates");
    soup.add_vertex(
        Eigen::Vector3d(soup.number(lines[at][0], where), soup.number(lines[at][1], where),
                        soup.number(lines[at][2], where)),
        where);
  }
  for (int64_t i = 0; i < static_cast<int64_t>(nf); ++i, ++at) {
    const std::string where = "line " + std::to_string(numbers[at]);
    const std::vector<std::string>& w = lines[at];
    const double n = soup.number(w[0], where);
    if (!(n >= 3) || n + 1 > w.size())
      throw soup.error(where, "a face needs its corner count and corners");
    std::vector<int> corners;
    for (int k = 1; k <= static_cast<int>(n); ++k) {
      const double index = soup.number(w[k], where);
      if (!(index >= 0 && index < nv) || index != std::floor(index))
        throw soup.error(where, "index " + w[k] + " names no vertex");
      corners.push_back(static_cast<int>(index));
    }
    soup.add_polygon(corners);
  }
  return soup.finish(std::to_string(soup.num_vertices()) + " vertices");
}

}  // namespace

MeshSoup read_mesh_soup(const std::string& path, SoupFaces faces) {
  const std::string ext = readable_mesh_extension(path);
  if (ext == "stl") return read_stl(path, faces);
  if (ext == "obj") return read_obj(path, faces);
  if (ext == "ply") return read_ply(path, faces);
  return read_off(path, faces);
}

std::string describe_soup_problems(const MeshSoupStats& s) {
  if (s.clean()) return "";
  std::ostringstream out;
  if (s.degenerate > 0) out << s.degenerate << " degenerate";
  if (s.degenerate > 0 && s.duplicate > 0) out << " and ";
  if (s.duplicate > 0) out << s.duplicate << " duplicate";
  out << " of " << s.faces_in_file << " faces left out";
  return out.str();
}

}  // namespace motionopt
