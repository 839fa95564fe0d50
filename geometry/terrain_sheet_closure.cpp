#include "geometry/terrain_sheet_closure.h"

#include <Eigen/Core>
#include <algorithm>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace motionopt {
namespace {

std::invalid_argument sheet_error(const TriangleMesh& sheet, const std::string& what) {
  return std::invalid_argument((sheet.source.empty() ? std::string("mesh") : sheet.source) +
                               ": cannot close the open terrain sheet: " + what);
}

// The rim as one loop of vertex indices, in the direction the sheet's faces traverse it.
std::vector<int> rim_loop(const TriangleMesh& sheet) {
  std::map<std::pair<int, int>, int> directed;
  for (const Eigen::Vector3i& t : sheet.triangles)
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  std::map<int, int> next;
  for (const auto& [edge, count] : directed) {
    if (directed.count({edge.second, edge.first})) continue;
    if (count > 1 || next.count(edge.first)) {
      throw sheet_error(sheet, "vertex " + std::to_string(edge.first) +
                                   " has two rim edges leaving it (a non-manifold rim)");
    }
    next[edge.first] = edge.second;
  }
  if (next.empty()) throw sheet_error(sheet, "it has no boundary (it is closed already)");
  std::vector<int> loop = {next.begin()->first};
  while (true) {
    const auto it = next.find(loop.back());
    if (it == next.end()) throw sheet_error(sheet, "its rim does not close into a loop");
    if (it->second == loop.front()) break;
    loop.push_back(it->second);
    if (loop.size() > next.size()) throw sheet_error(sheet, "its rim does not close into a loop");
  }
  if (loop.size() != next.size()) {
    throw sheet_error(sheet, "it has more than one boundary loop (holes); only a sheet with a "
                             "single rim can be closed");
  }
  return loop;
}

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}

// Ear clipping of a counter-clockwise simple polygon; triangles as positions in `poly`.
// Ears need a strictly convex tip and no other vertex inside or on them, so collinear rim
// vertices (straight scan edges) never give degenerate triangles.
std::vector<Eigen::Vector3i> triangulate_ccw(const std::vector<Eigen::Vector2d>& poly,
                                             const TriangleMesh& sheet) {
  std::vector<int> ring(poly.size());
  for (size_t i = 0; i < ring.size(); ++i) ring[i] = static_cast<int>(i);
  std::vector<Eigen::Vector3i> out;
  size_t at = 0, tried = 0;
  while (ring.size() > 3) {
    const size_t n = ring.size();
    const int a = ring[(at + n - 1) % n], b = ring[at % n], c = ring[(at + 1) % n];
    bool ear = cross2(poly[a], poly[b], poly[c]) > 0.0;
    for (size_t k = 0; ear && k < n; ++k) {
      const int p = ring[k];
      if (p == a || p == b || p == c) continue;
      if (cross2(poly[ring[(k + n - 1) % n]], poly[p], poly[ring[(k + 1) % n]]) > 0.0) continue;
      ear = !(cross2(poly[a], poly[b], poly[p]) >= 0.0 && cross2(poly[b], poly[c], poly[p]) >= 0.0 &&
              cross2(poly[c], poly[a], poly[p]) >= 0.0);
    }
    if (ear) {
      out.emplace_back(a, b, c);
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(at % n));
      tried = 0;
      at = at % ring.size();
      continue;
    }
    if (++tried > n) throw sheet_error(sheet, "its rim is not a simple polygon seen from above");
    at = (at + 1) % n;
  }
  if (cross2(poly[ring[0]], poly[ring[1]], poly[ring[2]]) <= 0.0) {
    throw sheet_error(sheet, "its rim is not a simple polygon seen from above");
  }
  out.emplace_back(ring[0], ring[1], ring[2]);
  return out;
}

}  // namespace

TriangleMesh close_terrain_sheet(const TriangleMesh& sheet, double floor_depth) {
  const std::vector<int> loop = rim_loop(sheet);
  std::vector<Eigen::Vector2d> poly;
  double area = 0.0, lowest = std::numeric_limits<double>::infinity();
  for (int v : loop) poly.push_back(sheet.vertices[v].head<2>());
  for (size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& p = poly[i];
    const Eigen::Vector2d& q = poly[(i + 1) % poly.size()];
    area += p.x() * q.y() - q.x() * p.y();
  }
  if (!(area > 0.0)) {
    throw sheet_error(sheet, "its rim runs clockwise seen from above (the sheet faces down, "
                             "or its rim is not simple)");
  }
  for (const Eigen::Vector3d& v : sheet.vertices) lowest = std::min(lowest, v.z());
  const double floor_z = lowest - floor_depth;

  TriangleMesh closed = sheet;
  const int base = static_cast<int>(closed.vertices.size());
  for (int v : loop) closed.vertices.emplace_back(sheet.vertices[v].x(), sheet.vertices[v].y(), floor_z);
  const int n = static_cast<int>(loop.size());
  for (int i = 0; i < n; ++i) {
    // The sheet traverses the rim a -> b, so the wall takes b -> a; outward faces.
    const int a = loop[i], b = loop[(i + 1) % n];
    const int fa = base + i, fb = base + (i + 1) % n;
    closed.triangles.emplace_back(b, a, fa);
    closed.triangles.emplace_back(b, fa, fb);
  }
  // The walls traverse the floor's rim counter-clockwise, so the floor faces down.
  for (const Eigen::Vector3i& t : triangulate_ccw(poly, sheet))
    closed.triangles.emplace_back(base + t[0], base + t[2], base + t[1]);
  closed.source = sheet.source;
  return closed;
}

}  // namespace motionopt
