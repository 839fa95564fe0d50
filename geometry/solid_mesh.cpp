#include "geometry/solid_mesh.h"

#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <vector>

namespace motionopt {
namespace {

using Vec = Eigen::Vector3d;
using Piece = std::array<Vec, 3>;

constexpr std::size_t kMaxPiecesPerFace = 16384;
// A piece crossed by more than three faces is halved (4 triangles) at most this often.
constexpr int kMaxHalvings = 8;
// A side of a piece whose winding number lies within this of 0.5 is neither clearly solid nor
// clearly air: just behind a dangling fin w is 0.5 less a hair, beyond the evaluation's error.
constexpr double kUnclearWinding = 0.05;

std::string where(const TriangleMesh& mesh) { return "solid of mesh '" + mesh.source + "'"; }

// A bounding-box tree over triangles, for "which faces come near this one".
class BoxTree {
 public:
  explicit BoxTree(const std::vector<Eigen::AlignedBox3d>& boxes) : boxes_(boxes) {
    order_.resize(boxes.size());
    std::iota(order_.begin(), order_.end(), 0);
    if (!boxes.empty()) build(0, static_cast<int>(boxes.size()));
  }
  // Indices of the boxes that intersect `query`, ascending.
  std::vector<int> overlapping(const Eigen::AlignedBox3d& query) const {
    std::vector<int> out;
    if (nodes_.empty()) return out;
    std::vector<int> stack{0};
    while (!stack.empty()) {
      const Node& n = nodes_[stack.back()];
      stack.pop_back();
      if (!n.box.intersects(query)) continue;
      if (n.left < 0) {
        for (int i = n.begin; i < n.end; ++i)
          if (boxes_[order_[i]].intersects(query)) out.push_back(order_[i]);
      } else {
        stack.push_back(n.left);
        stack.push_back(n.right);
      }
    }
    std::sort(out.begin(), out.end());
    return out;
  }

 private:
  struct Node {
    Eigen::AlignedBox3d box;
    int begin, end, left = -1, right = -1;
  };
  int build(int begin, int end) {
    const int index = static_cast<int>(nodes_.size());
    nodes_.push_back({Eigen::AlignedBox3d(), begin, end});
    Eigen::AlignedBox3d box;
    for (int i = begin; i < end; ++i) box.extend(boxes_[order_[i]]);
    nodes_[index].box = box;
    if (end - begin > 8) {
      int axis;
      box.sizes().maxCoeff(&axis);
      const int mid = begin + (end - begin) / 2;
      std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                       [&](int a, int b) {
                         const double ca = boxes_[a].center()[axis], cb = boxes_[b].center()[axis];
                         return ca < cb || (ca == cb && a < b);
                       });
      const int left = build(begin, mid);
      const int right = build(mid, end);
      nodes_[index].left = left;
      nodes_[index].right = right;
    }
    return index;
  }
  const std::vector<Eigen::AlignedBox3d>& boxes_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

Eigen::AlignedBox3d box_of(const Piece& p, double pad) {
  Eigen::AlignedBox3d b(p[0]);
  b.extend(p[1]);
  b.extend(p[2]);
  b.min().array() -= pad;
  b.max().array() += pad;
  return b;
}

struct Plane {
  Vec normal;  // unit
  Vec point;
  double distance(const Vec& x) const { return normal.dot(x - point); }
};

// Signed distances of the piece's corners to the plane, snapped to 0 within tol.
std::array<double, 3> distances(const Piece& p, const Plane& plane, double tol) {
  std::array<double, 3> d;
  for (int k = 0; k < 3; ++k) {
    d[k] = plane.distance(p[k]);
    if (std::abs(d[k]) <= tol) d[k] = 0.0;
  }
  return d;
}

bool straddles(const std::array<double, 3>& d) {
  const double lo = std::min({d[0], d[1], d[2]}), hi = std::max({d[0], d[1], d[2]});
  return lo < 0.0 && hi > 0.0;
}

// The piece cut by the plane into triangles that each lie on one side, CCW order kept.
void split_by_plane(const Piece& p, const Plane& plane, double tol, std::vector<Piece>& out) {
  const std::array<double, 3> d = distances(p, plane, tol);
  if (!straddles(d)) {
    out.push_back(p);
    return;
  }
  auto cross_point = [&](int i, int j) {
    return Vec(p[i] + (d[i] / (d[i] - d[j])) * (p[j] - p[i]));
  };
  for (int k = 0; k < 3; ++k) {
    const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
    if (d[k] == 0.0) {  // the plane passes through corner k and the opposite edge
      const Vec x = cross_point(k1, k2);
      out.push_back({p[k], p[k1], x});
      out.push_back({p[k], x, p[k2]});
      return;
    }
  }
  for (int k = 0; k < 3; ++k) {
    const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
    if ((d[k] > 0.0) != (d[k1] > 0.0) && (d[k] > 0.0) != (d[k2] > 0.0)) {  // k alone
      const Vec x1 = cross_point(k, k1), x2 = cross_point(k2, k);
      out.push_back({p[k], x1, x2});
      out.push_back({x1, p[k1], p[k2]});
      out.push_back({x1, p[k2], x2});
      return;
    }
  }
}

Plane plane_of(const Piece& p) { return {(p[1] - p[0]).cross(p[2] - p[0]).normalized(), p[0]}; }

// Where triangle t meets plane (as distances d of its corners): the interval of those
// points projected on `axis`; false when it does not meet the plane.
bool contact_interval(const Piece& t, const std::array<double, 3>& d, const Vec& axis, double& lo,
                      double& hi) {
  lo = std::numeric_limits<double>::infinity();
  hi = -lo;
  for (int k = 0; k < 3; ++k) {
    const int k1 = (k + 1) % 3;
    if (d[k] == 0.0) {
      const double s = axis.dot(t[k]);
      lo = std::min(lo, s), hi = std::max(hi, s);
    }
    if ((d[k] > 0.0 && d[k1] < 0.0) || (d[k] < 0.0 && d[k1] > 0.0)) {
      const double s = axis.dot(t[k] + (d[k] / (d[k] - d[k1])) * (t[k1] - t[k]));
      lo = std::min(lo, s), hi = std::max(hi, s);
    }
  }
  return lo <= hi;
}

// The planes along which `other` may change which side of the piece is solid: its own
// plane where it crosses the piece's interior, or, where coplanar, its edges' planes.
// Appends nothing when it cannot change anything inside the piece.
void cutting_planes(const Piece& piece, const Piece& other, double tol, std::vector<Plane>& out) {
  const Plane po = plane_of(other);
  if (!po.normal.allFinite()) return;  // degenerate: no area, no solid angle
  const std::array<double, 3> d = distances(piece, po, tol);
  if (d[0] == 0.0 && d[1] == 0.0 && d[2] == 0.0) {
    // Coplanar: nothing to cut unless the two overlap (no edge of either separates them).
    auto separated = [&](const Piece& a, const Piece& b) {
      const Vec n = (a[1] - a[0]).cross(a[2] - a[0]);
      for (int k = 0; k < 3; ++k) {
        const Plane outward{(a[(k + 1) % 3] - a[k]).cross(n).normalized(), a[k]};
        const std::array<double, 3> db = distances(b, outward, tol);
        if (outward.normal.allFinite() && std::min({db[0], db[1], db[2]}) >= 0.0) return true;
      }
      return false;
    };
    if (separated(other, piece) || separated(piece, other)) return;
    for (int k = 0; k < 3; ++k) {
      const Vec edge = other[(k + 1) % 3] - other[k];
      const Plane e{po.normal.cross(edge).normalized(), other[k]};
      if (e.normal.allFinite() && straddles(distances(piece, e, tol))) out.push_back(e);
    }
    return;
  }
  if (!straddles(d)) return;
  const Plane pp = plane_of(piece);
  if (!pp.normal.allFinite()) return;
  const std::array<double, 3> e = distances(other, pp, tol);
  const double lo_e = std::min({e[0], e[1], e[2]}), hi_e = std::max({e[0], e[1], e[2]});
  if (lo_e > 0.0 || hi_e < 0.0) return;  // other lies off the piece's plane
  const Vec axis = pp.normal.cross(po.normal);
  double a0, a1, b0, b1;
  if (!contact_interval(piece, d, axis, a0, a1) || !contact_interval(other, e, axis, b0, b1))
    return;
  const double slack = tol * (1.0 + axis.norm());
  if (a1 < b0 - slack || b1 < a0 - slack) return;  // they meet the line apart
  out.push_back(po);
}

double twice_area(const Piece& p) { return (p[1] - p[0]).cross(p[2] - p[0]).norm(); }

}  // namespace

SolidMesh make_solid_mesh(const TriangleMesh& input) {
  if (input.triangles.empty() || input.vertices.empty())
    throw std::invalid_argument(where(input) + ": vertices and triangles must not be empty");
  SolidMesh out;
  SolidMeshReport& report = out.report;
  report.topology = check_mesh(input);
  if (report.topology.invalid_indices > 0)
    throw std::invalid_argument(where(input) + ": " +
                                std::to_string(report.topology.invalid_indices) +
                                " triangles index a missing vertex");
  if (report.topology.non_finite_vertices > 0)
    throw std::invalid_argument(where(input) + ": " +
                                std::to_string(report.topology.non_finite_vertices) +
                                " vertices have a NaN or infinite coordinate");
  out.oriented = input;
  TriangleMesh& mesh = out.oriented;
  const std::vector<int> welded = weld_by_position(mesh);
  report.topology = check_mesh_by_position(mesh);
  {  // A face repeated with the same corners in the same turn stands for one face.
    std::unordered_map<std::uint64_t, std::vector<std::array<int, 3>>> seen;
    std::vector<Eigen::Vector3i> distinct;
    distinct.reserve(mesh.triangles.size());
    for (const Eigen::Vector3i& t : mesh.triangles) {
      std::array<int, 3> c{welded[t[0]], welded[t[1]], welded[t[2]]};
      std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
      const std::uint64_t h =
          (static_cast<std::uint64_t>(c[0]) * 1000003u + c[1]) * 1000003u + c[2];
      std::vector<std::array<int, 3>>& same_hash = seen[h];
      if (std::find(same_hash.begin(), same_hash.end(), c) != same_hash.end()) {
        ++report.repeated_triangles;
        continue;
      }
      same_hash.push_back(c);
      distinct.push_back(t);
    }
    mesh.triangles = std::move(distinct);
  }
  const int nt = static_cast<int>(mesh.triangles.size());
  auto wid = [&](int t, int k) { return welded[mesh.triangles[t][k]]; };

  // Components by shared (welded) vertices.
  const std::vector<int> component = triangle_components(mesh, welded);
  const int nc = component.empty() ? 0 : *std::max_element(component.begin(), component.end()) + 1;
  report.components = static_cast<std::size_t>(nc);

  // Algebraic boundary: an undirected edge used more often one way than the other leaves
  // that many directed rim edges.
  std::vector<std::pair<std::uint64_t, int>> uses;  // (low, high) key, +1 for low -> high
  uses.reserve(3 * static_cast<std::size_t>(nt));
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      const int u = wid(t, k), v = wid(t, (k + 1) % 3);
      if (u == v) continue;
      const std::uint64_t key = (static_cast<std::uint64_t>(std::min(u, v)) << 32) |
                                static_cast<std::uint32_t>(std::max(u, v));
      uses.emplace_back(key, u < v ? 1 : -1);
    }
  std::sort(uses.begin(), uses.end());
  std::vector<std::array<int, 2>> rim;
  std::vector<int> non_manifold_edges;  // a (welded) vertex of each edge not used once each way
  for (std::size_t begin = 0; begin < uses.size();) {
    std::size_t end = begin;
    int count = 0;
    while (end < uses.size() && uses[end].first == uses[begin].first) count += uses[end++].second;
    const int lo = static_cast<int>(uses[begin].first >> 32);
    const int hi = static_cast<int>(uses[begin].first & 0xffffffffu);
    if (end - begin != 2 || count != 0) non_manifold_edges.push_back(lo);
    for (int c = 0; c < std::abs(count); ++c)
      rim.push_back(count > 0 ? std::array<int, 2>{lo, hi} : std::array<int, 2>{hi, lo});
    begin = end;
  }
  std::vector<char> open(nc, 0);
  std::vector<int> vertex_component(mesh.vertices.size(), -1);
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) vertex_component[wid(t, k)] = component[t];
  for (const auto& e : rim) open[vertex_component[e[0]]] = 1;
  std::vector<char> manifold(nc, 1);
  for (int v : non_manifold_edges) manifold[vertex_component[v]] = 0;
  report.open_components = static_cast<std::size_t>(std::count(open.begin(), open.end(), 1));

  // Closed components oriented inward are flipped.
  std::vector<double> volume(nc, 0.0);
  for (int t = 0; t < nt; ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    volume[component[t]] +=
        mesh.vertices[tri[0]].dot(mesh.vertices[tri[1]].cross(mesh.vertices[tri[2]]));
  }
  for (int c = 0; c < nc; ++c)
    if (!open[c] && volume[c] < 0.0) ++report.flipped_components;
  for (int t = 0; t < nt; ++t)
    if (!open[component[t]] && volume[component[t]] < 0.0)
      std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);

  // Rim loops: chain the directed rim edges (deterministically: lowest unused edge first).
  std::multimap<int, int> outgoing;  // start vertex -> rim edge
  for (int e = 0; e < static_cast<int>(rim.size()); ++e) outgoing.emplace(rim[e][0], e);
  std::vector<char> used(rim.size(), 0);
  std::vector<std::array<int, 2>> curtains;
  for (int first = 0; first < static_cast<int>(rim.size()); ++first) {
    if (used[first]) continue;
    std::vector<int> loop;
    for (int e = first; e >= 0;) {
      used[e] = 1;
      loop.push_back(e);
      int next = -1;
      const auto range = outgoing.equal_range(rim[e][1]);
      for (auto it = range.first; it != range.second; ++it)
        if (!used[it->second]) {
          next = it->second;
          break;
        }
      e = next;
    }
    ++report.rim_loops;
    Vec area = Vec::Zero();
    for (int e : loop) area += 0.5 * mesh.vertices[rim[e][0]].cross(mesh.vertices[rim[e][1]]);
    const bool curtained = area.z() > 0.5 * area.norm();
    if (curtained) {
      ++report.curtained_loops;
      for (int e : loop) curtains.push_back(rim[e]);
    }
    for (int e : loop)
      (curtained ? out.curtained_rim : out.open_rim)
          .push_back({mesh.vertices[rim[e][0]], mesh.vertices[rim[e][1]]});
  }
  out.winding = std::make_shared<WindingNumber>(mesh, curtains);

  // The union surface.
  Eigen::AlignedBox3d bounds;
  for (const Vec& v : mesh.vertices) bounds.extend(v);
  const double scale = std::max(bounds.diagonal().norm(), 1e-12);
  const double tol = 1e-9 * scale, hair = 1e-6 * scale;
  TriangleMesh& surface = out.surface;
  std::vector<Piece> faces(nt);
  std::vector<Eigen::AlignedBox3d> boxes(nt);
  for (int t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) faces[t][k] = mesh.vertices[mesh.triangles[t][k]];
    boxes[t] = box_of(faces[t], tol);
  }
  const BoxTree tree(boxes);
  // Per face: its pieces, cut where other faces cross it, and the kept ones (flipped to
  // face outward).
  struct Result {
    std::vector<Piece> pieces, kept;
    // Left uncut at the split cap, or with solid on one side and an unclear winding number on
    // the other: kept, but not trusted to sign.
    std::vector<Piece> unjudged;
    bool whole = false, capped = false, unclear = false;
    bool self_cut = false;  // a face of its own component crosses it
    bool air_only = false;  // no piece has solid on either side (a dangling fin)
  };
  std::vector<Result> results(nt);
  tbb::parallel_for(0, nt, [&](int t) {
    Result& r = results[t];
    const Piece& face = faces[t];
    if (twice_area(face) == 0.0) return;  // degenerate: no area to be surface
    std::vector<int> others;
    for (int o : tree.overlapping(boxes[t])) {
      bool shares = false;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) shares |= wid(t, i) == wid(o, j);
      if (!shares) others.push_back(o);
    }
    std::vector<std::pair<Piece, int>> stack{{face, 0}};  // piece, times halved
    std::vector<Plane> planes;
    while (!stack.empty()) {
      const auto [piece, halvings] = stack.back();
      stack.pop_back();
      planes.clear();
      int crossing = 0;
      if (r.pieces.size() + stack.size() < kMaxPiecesPerFace) {
        const Eigen::AlignedBox3d box = box_of(piece, tol);
        for (int o : others) {
          if (!boxes[o].intersects(box)) continue;
          const std::size_t before = planes.size();
          cutting_planes(piece, faces[o], tol, planes);
          if (planes.size() > before && component[o] == component[t]) r.self_cut = true;
          if (planes.size() > before && ++crossing > 3) break;
        }
      } else {
        r.capped = true;
        r.unjudged.push_back(piece);
        continue;
      }
      if (planes.empty()) {
        r.pieces.push_back(piece);
        continue;
      }
      std::vector<Piece> parts;
      if (crossing > 3 && halvings < kMaxHalvings) {  // halve first: cuts stay local
        const Vec ab = 0.5 * (piece[0] + piece[1]), bc = 0.5 * (piece[1] + piece[2]),
                  ca = 0.5 * (piece[2] + piece[0]);
        parts = {{piece[0], ab, ca}, {ab, piece[1], bc}, {ca, bc, piece[2]}, {ab, bc, ca}};
      } else {
        split_by_plane(piece, planes.front(), tol, parts);
      }
      const int next = crossing > 3 && halvings < kMaxHalvings ? halvings + 1 : halvings;
      for (const Piece& part : parts)
        if (twice_area(part) > 0.0) stack.emplace_back(part, next);
    }
  });
  bool any_split = false;
  for (const Result& r : results) any_split |= r.pieces.size() + r.unjudged.size() > 1;
  // One closed, edge-manifold component that no face crosses bounds its solid face by face.
  report.judged =
      nc > 1 || report.open_components > 0 || report.topology.non_manifold_edges > 0 || any_split;
  if (!report.judged) {
    surface = mesh;
    surface.source = mesh.source + " (union surface)";
    report.surface_triangles = surface.triangles.size();
    out.judged_faces.assign(surface.triangles.size(), 1);
    return out;
  }
  // Where every component is closed, the winding number is a sum of per-component ones, each
  // 0 outside its component's box; a closed, edge-manifold component that no face of its own
  // crosses adds exactly 0 in front of its face and 1 behind. So a piece needs only the
  // components whose box holds it, the face's own one excepted: near its own fine faces the
  // whole tree would open leaf after leaf. (Open components spread fractional winding
  // everywhere: then every piece is judged by the whole tree.)
  std::vector<char> self_crossing(nc, 0);
  for (int t = 0; t < nt; ++t) self_crossing[component[t]] |= results[t].self_cut;
  std::vector<Eigen::AlignedBox3d> component_box(nc);
  std::vector<std::unique_ptr<WindingNumber>> component_winding;
  if (report.open_components == 0) {
    std::vector<TriangleMesh> parts(nc);
    std::vector<int> local(mesh.vertices.size(), -1);  // vertex index within its part
    for (int t = 0; t < nt; ++t) {
      TriangleMesh& part = parts[component[t]];
      Eigen::Vector3i tri;
      for (int k = 0; k < 3; ++k) {
        int& v = local[mesh.triangles[t][k]];
        if (v < 0) {
          v = static_cast<int>(part.vertices.size());
          part.vertices.push_back(mesh.vertices[mesh.triangles[t][k]]);
        }
        tri[k] = v;
      }
      part.triangles.push_back(tri);
      component_box[component[t]].extend(boxes[t]);
    }
    for (TriangleMesh& part : parts) part.source = mesh.source;
    component_winding.resize(nc);
    tbb::parallel_for(0, nc, [&](int c) {
      component_winding[c] = std::make_unique<WindingNumber>(parts[c]);
      parts[c] = TriangleMesh();
    });
  }
  auto by_components = [&](int t) {
    return !component_winding.empty() && manifold[component[t]] && !self_crossing[component[t]];
  };
  // Winding number at x of every component but `own`, those whose box holds x only.
  auto others_winding = [&](const Vec& x, int own) {
    double sum = 0.0;
    for (int c = 0; c < nc; ++c)
      if (c != own && component_box[c].contains(x)) sum += (*component_winding[c])(x);
    return sum;
  };
  const WindingNumber& w = *out.winding;
  tbb::parallel_for(0, nt, [&](int t) {
    Result& r = results[t];
    if (r.pieces.empty()) return;
    const Piece& face = faces[t];
    const Vec normal = (face[1] - face[0]).cross(face[2] - face[0]).normalized();
    const bool split = r.pieces.size() + r.unjudged.size() > 1;
    // +1 solid, -1 air, 0 unclear.
    auto side = [](double winding) {
      return winding > 0.5 + kUnclearWinding ? 1 : winding < 0.5 - kUnclearWinding ? -1 : 0;
    };
    r.air_only = !r.capped;
    for (const Piece& piece : r.pieces) {
      const Vec centroid = (piece[0] + piece[1] + piece[2]) / 3.0;
      const bool own = by_components(t);
      const int front = side(own ? others_winding(centroid + hair * normal, component[t])
                                 : w(centroid + hair * normal));
      const int back = side(own ? others_winding(centroid - hair * normal, component[t]) + 1.0
                                : w(centroid - hair * normal));
      if (front > 0 || back > 0) r.air_only = false;
      if (front == back) continue;
      const Piece flipped{piece[0], piece[2], piece[1]};
      if (front == 0 || back == 0) {  // solid beside an unclear side: distance, not sign
        if (front < 0 || back < 0) continue;  // air beside unclear: no solid to bound
        r.unclear = true;
        r.unjudged.push_back(front > 0 ? flipped : piece);
        continue;
      }
      if (!split && front < 0) r.whole = true;  // the face as it is
      r.kept.push_back(front > 0 ? flipped : piece);
    }
  });
  // Whole faces keep their vertices; pieces get vertices of their own.
  surface.source = mesh.source + " (union surface)";
  surface.vertices = mesh.vertices;
  for (int t = 0; t < nt; ++t) {
    const Result& r = results[t];
    if (r.kept.empty() && r.unjudged.empty()) ++report.dropped_triangles;
    if (r.pieces.size() > 1) ++report.split_triangles;
    if (r.capped) ++report.capped_triangles;
    if (r.unclear) ++report.unclear_triangles;
    if (r.whole) {
      surface.triangles.push_back(mesh.triangles[t]);
      out.judged_faces.push_back(1);
      continue;
    }
    auto add = [&](const Piece& piece, char judged) {
      const int base = static_cast<int>(surface.vertices.size());
      for (const Vec& v : piece) surface.vertices.push_back(v);
      surface.triangles.emplace_back(base, base + 1, base + 2);
      out.judged_faces.push_back(judged);
    };
    for (const Piece& piece : r.kept) add(piece, 1);
    // Kept whatever lies beside them: a surface face wrongly dropped would leave a hole in the
    // boundary; one wrongly kept only makes depths shallower, and the sign never reads it.
    for (const Piece& piece : r.unjudged) add(piece, 0);
  }
  // What is left open once faces with air on both sides are set aside: a grid signed by flood
  // fill leaks through these.
  {
    std::map<std::uint64_t, int> count;
    for (int t = 0; t < nt; ++t) {
      if (results[t].air_only) continue;
      for (int k = 0; k < 3; ++k) {
        const int u = wid(t, k), v = wid(t, (k + 1) % 3);
        if (u == v) continue;
        const std::uint64_t key = (static_cast<std::uint64_t>(std::min(u, v)) << 32) |
                                  static_cast<std::uint32_t>(std::max(u, v));
        count[key] += u < v ? 1 : -1;
      }
    }
    for (const auto& [key, c] : count) report.open_rim_edges += static_cast<std::size_t>(std::abs(c));
  }
  report.surface_triangles = surface.triangles.size();
  if (surface.triangles.empty())
    throw std::invalid_argument(where(input) +
                                ": no face lies on the solid's boundary (every face has solid "
                                "or air on both sides by the winding number)");
  return out;
}

std::string SolidMeshReport::summary() const {
  std::ostringstream s;
  s << topology.num_triangles << " triangles";
  // What is odd about the input, in the order a person would fix it.
  if (repeated_triangles) s << ", " << repeated_triangles << " repeated (counted once)";
  if (topology.degenerate_triangles)
    s << ", " << topology.degenerate_triangles << " of zero area";
  if (topology.non_manifold_edges)
    s << ", " << topology.non_manifold_edges << " edges shared by more than two faces";
  if (topology.boundary_edges) s << ", " << topology.boundary_edges << " open edges";
  if (topology.inconsistent_edges)
    s << ", " << topology.inconsistent_edges << " edges between faces turned opposite ways";
  s << "; " << components << " components (" << open_components << " open, "
    << flipped_components << " flipped to face outward), " << rim_loops << " rim loops ("
    << curtained_loops << " closed by a curtain down to -infinity)";
  if (judged)
    s << "; union surface " << surface_triangles << " triangles: " << dropped_triangles
      << " faces inside the solid or in air dropped, " << split_triangles
      << " split where other faces cross them" << (capped_triangles ? ", " : "")
      << (capped_triangles ? std::to_string(capped_triangles) + " at the split cap" : "")
      << (unclear_triangles ? ", " + std::to_string(unclear_triangles) +
                                  " beside an unclear side (distance only, signed by winding "
                                  "number)"
                            : "");
  else
    s << "; one closed component: every face is surface";
  return s.str();
}

}  // namespace motionopt
