#include "geometry/heightfield_mesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace motionopt {
namespace {

// Builds the mesh; nodes are the grid corners (a, b), a in [0, nx], b in [0, ny].
class BlockyMeshBuilder {
 public:
  BlockyMeshBuilder(const Heightfield& hf, double floor_z) : hf_(hf), floor_z_(floor_z) {
    x0_ = hf.min_point.x() - 0.5 * hf.dx;
    y0_ = hf.min_point.y() - 0.5 * hf.dx;
  }

  TriangleMesh build() {
    create_vertices();
    for (int i = 0; i < hf_.nx; ++i) {
      for (int j = 0; j < hf_.ny; ++j) add_top(i, j);
    }
    for (int i = -1; i < hf_.nx; ++i) {
      for (int j = 0; j < hf_.ny; ++j) add_x_wall(i, j);
    }
    for (int i = 0; i < hf_.nx; ++i) {
      for (int j = -1; j < hf_.ny; ++j) add_y_wall(i, j);
    }
    for (int i = 0; i < hf_.nx; ++i) add_floor_strip(i);
    mesh_.source = "heightfield_to_mesh";
    return std::move(mesh_);
  }

 private:
  // Cells outside the grid stand at the floor: walls down to it, nothing below.
  double cell_height(int i, int j) const {
    if (i < 0 || j < 0 || i >= hf_.nx || j >= hf_.ny) return floor_z_;
    return hf_.height(i, j);
  }
  // Quadrants of node (a, b) counter-clockwise from south-west: (a-1,b-1), (a,b-1), (a,b), (a-1,b).
  std::array<double, 4> quadrant_heights(int a, int b) const {
    return {cell_height(a - 1, b - 1), cell_height(a, b - 1), cell_height(a, b),
            cell_height(a - 1, b)};
  }
  // The surface near node (a, b) just above height z has one sheet per cyclic run of
  // quadrants that are air there (height <= z). A vertex belongs to the sheet of quadrant q;
  // the run's smallest quadrant index names the sheet.
  static int sheet(const std::array<double, 4>& h, double z, int q) {
    int rep = q;
    for (int k = 1; k < 4; ++k) {  // forward
      const int r = (q + k) % 4;
      if (h[r] > z) break;
      rep = std::min(rep, r);
    }
    for (int k = 1; k < 4; ++k) {  // backward
      const int r = (q + 4 - k) % 4;
      if (h[r] > z) break;
      rep = std::min(rep, r);
    }
    return rep;
  }

  // Node (a, b) owns one vertex per (distinct quadrant height, sheet at that height),
  // ordered by height, then sheet. Calls f(z, sheet) in that order.
  template <typename F>
  static void for_node_vertices(const std::array<double, 4>& h, F&& f) {
    std::array<double, 4> levels = h;
    std::sort(levels.begin(), levels.end());
    const int n = static_cast<int>(std::unique(levels.begin(), levels.end()) - levels.begin());
    for (int l = 0; l < n; ++l) {
      bool seen[4] = {false, false, false, false};
      for (int q = 0; q < 4; ++q) {
        if (h[q] <= levels[l]) seen[sheet(h, levels[l], q)] = true;
      }
      for (int s = 0; s < 4; ++s) {
        if (seen[s]) f(levels[l], s);
      }
    }
  }

  // Creates every node's vertices up front (all of them are used by some face).
  void create_vertices() {
    const int nodes = (hf_.nx + 1) * (hf_.ny + 1);
    node_base_.assign(static_cast<size_t>(nodes) + 1, 0);
    for (int a = 0; a <= hf_.nx; ++a) {
      for (int b = 0; b <= hf_.ny; ++b) {
        const int node = a * (hf_.ny + 1) + b;
        node_base_[node] = static_cast<int>(mesh_.vertices.size());
        const double x = x0_ + a * hf_.dx, y = y0_ + b * hf_.dx;
        for_node_vertices(quadrant_heights(a, b), [&](double z, int sheet) {
          mesh_.vertices.emplace_back(x, y, z);
          vertex_sheet_.push_back(sheet);
        });
      }
    }
    node_base_[nodes] = static_cast<int>(mesh_.vertices.size());
  }

  // The node's vertices are in for_node_vertices order, each with its sheet.
  int vertex(int a, int b, double z, int quadrant) {
    const int wanted = sheet(quadrant_heights(a, b), z, quadrant);
    const int node = a * (hf_.ny + 1) + b;
    for (int v = node_base_[node]; v < node_base_[node + 1]; ++v) {
      if (mesh_.vertices[v].z() == z && vertex_sheet_[v] == wanted) return v;
    }
    throw std::logic_error("heightfield_to_mesh: missing node vertex");
  }

  void add_triangle(int a, int b, int c, const Eigen::Vector3d& outward) {
    const Eigen::Vector3d& pa = mesh_.vertices[a];
    const Eigen::Vector3d n = (mesh_.vertices[b] - pa).cross(mesh_.vertices[c] - pa);
    if (n.dot(outward) < 0.0) std::swap(b, c);
    mesh_.triangles.emplace_back(a, b, c);
  }

  // Triangulates the strip between two parallel chains of vertices, each sorted by t.
  void zip(const std::vector<int>& left, const std::vector<double>& tl,
           const std::vector<int>& right, const std::vector<double>& tr,
           const Eigen::Vector3d& outward) {
    size_t i = 0, j = 0;
    while (i + 1 < left.size() || j + 1 < right.size()) {
      const bool advance_left =
          j + 1 == right.size() || (i + 1 < left.size() && tl[i + 1] <= tr[j + 1]);
      if (advance_left) {
        add_triangle(left[i], left[i + 1], right[j], outward);
        ++i;
      } else {
        add_triangle(left[i], right[j + 1], right[j], outward);
        ++j;
      }
    }
  }

  void add_top(int i, int j) {
    const double h = hf_.height(i, j);
    const int v0 = vertex(i, j, h, 2), v1 = vertex(i + 1, j, h, 3);
    const int v2 = vertex(i + 1, j + 1, h, 0), v3 = vertex(i, j + 1, h, 1);
    add_triangle(v0, v1, v2, Eigen::Vector3d::UnitZ());
    add_triangle(v0, v2, v3, Eigen::Vector3d::UnitZ());
  }

  // Vertical chain at node (a, b) from low to high through every incident height, on the
  // sheet of the lower cell's quadrant q_low.
  void chain(int a, int b, double low, double high, int q_low, std::vector<int>& ids,
             std::vector<double>& ts) {
    std::array<double, 4> h = quadrant_heights(a, b);
    std::array<double, 6> levels;
    levels.fill(std::numeric_limits<double>::infinity());  // unused slots sort last
    int n = 0;
    levels[n++] = low;
    levels[n++] = high;
    for (double v : h) {
      if (v > low && v < high) levels[n++] = v;
    }
    std::sort(levels.begin(), levels.end());
    n = static_cast<int>(std::unique(levels.begin(), levels.begin() + n) - levels.begin());
    ids.clear();
    ts.clear();
    for (int k = 0; k < n; ++k) {
      ids.push_back(vertex(a, b, levels[k], q_low));
      ts.push_back(levels[k]);
    }
  }

  // Wall on the line x = x_{i+1} between cells (i, j) and (i+1, j).
  void add_x_wall(int i, int j) {
    const double h1 = cell_height(i, j), h2 = cell_height(i + 1, j);
    if (h1 == h2) return;
    const bool first_high = h1 > h2;
    // At node A = (i+1, j) the cells are quadrants 3 and 2; at B = (i+1, j+1), 0 and 1.
    chain(i + 1, j, std::min(h1, h2), std::max(h1, h2), first_high ? 2 : 3, ids_a_, ts_a_);
    chain(i + 1, j + 1, std::min(h1, h2), std::max(h1, h2), first_high ? 1 : 0, ids_b_, ts_b_);
    zip(ids_a_, ts_a_, ids_b_, ts_b_, Eigen::Vector3d(first_high ? 1.0 : -1.0, 0.0, 0.0));
  }

  // Wall on the line y = y_{j+1} between cells (i, j) and (i, j+1).
  void add_y_wall(int i, int j) {
    const double h1 = cell_height(i, j), h2 = cell_height(i, j + 1);
    if (h1 == h2) return;
    const bool first_high = h1 > h2;
    // At node A = (i, j+1) the cells are quadrants 1 and 2; at B = (i+1, j+1), 0 and 3.
    chain(i, j + 1, std::min(h1, h2), std::max(h1, h2), first_high ? 2 : 1, ids_a_, ts_a_);
    chain(i + 1, j + 1, std::min(h1, h2), std::max(h1, h2), first_high ? 3 : 0, ids_b_, ts_b_);
    zip(ids_a_, ts_a_, ids_b_, ts_b_, Eigen::Vector3d(0.0, first_high ? 1.0 : -1.0, 0.0));
  }

  // A boundary node's floor vertex lies on the sheet of an outside quadrant.
  int floor_vertex(int a, int b) {
    const std::array<double, 4> h = quadrant_heights(a, b);
    int q = 0;
    while (q < 4 && h[q] != floor_z_) ++q;
    return vertex(a, b, floor_z_, q);
  }

  // The floor under column strip i (x in [x_i, x_{i+1}]); the outermost strips take every
  // boundary node of their side so that the outer walls' bottom edges are matched.
  void add_floor_strip(int i) {
    auto side = [&](int a, std::vector<int>& ids, std::vector<double>& ts) {
      ids.clear();
      ts.clear();
      const bool outer = a == 0 || a == hf_.nx;
      for (int b = 0; b <= hf_.ny; ++b) {
        if (!outer && b != 0 && b != hf_.ny) continue;
        ids.push_back(floor_vertex(a, b));
        ts.push_back(b);
      }
    };
    side(i, ids_a_, ts_a_);
    side(i + 1, ids_b_, ts_b_);
    zip(ids_a_, ts_a_, ids_b_, ts_b_, -Eigen::Vector3d::UnitZ());
  }

  const Heightfield& hf_;
  double floor_z_, x0_ = 0.0, y0_ = 0.0;
  TriangleMesh mesh_;
  std::vector<int> node_base_;  // first vertex of each node
  std::vector<int> vertex_sheet_;  // per vertex: the sheet it belongs to at its node
  std::vector<int> ids_a_, ids_b_;
  std::vector<double> ts_a_, ts_b_;
};

}  // namespace

TriangleMesh heightfield_to_mesh(const Heightfield& heightfield, double floor_depth) {
  heightfield.validate("heightfield_to_mesh");
  if (!(floor_depth > 0.0) || !std::isfinite(floor_depth)) {
    throw std::invalid_argument("heightfield_to_mesh: floor_depth must be a positive number, got " +
                                std::to_string(floor_depth));
  }
  const double lowest = *std::min_element(heightfield.heights.begin(), heightfield.heights.end());
  return BlockyMeshBuilder(heightfield, lowest - floor_depth).build();
}

}  // namespace motionopt
