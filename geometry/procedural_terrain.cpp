#include "geometry/procedural_terrain.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace motionopt {
namespace {

// Uniform in [0, 1) from the top 53 bits: the same on every platform, unlike std distributions.
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }
double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * uniform01(rng);
}
int uniform_int(std::mt19937_64& rng, int lo, int hi) {  // inclusive
  return lo + static_cast<int>(rng() % static_cast<std::uint64_t>(hi - lo + 1));
}

Heightfield empty_heightfield(const HeightfieldGrid& grid, double height, const char* what) {
  if (grid.nx <= 0 || grid.ny <= 0 || !(grid.dx > 0.0)) {
    throw std::invalid_argument(std::string(what) + ": grid needs nx, ny > 0 and dx > 0, got " +
                                std::to_string(grid.nx) + " x " + std::to_string(grid.ny) +
                                ", dx=" + std::to_string(grid.dx));
  }
  Heightfield hf;
  hf.nx = grid.nx;
  hf.ny = grid.ny;
  hf.dx = grid.dx;
  hf.min_point = grid.min_point;
  hf.heights.assign(static_cast<size_t>(grid.nx) * grid.ny, height);
  return hf;
}

// Random rectangles of 1..max_cells cells a side; calls f(i, j) for every covered cell.
template <typename F>
void for_random_rectangles(const HeightfieldGrid& grid, int count, int max_cells,
                           std::mt19937_64& rng, F&& per_rectangle) {
  max_cells = std::max(1, max_cells);
  for (int r = 0; r < count; ++r) {
    const int w = uniform_int(rng, 1, std::min(max_cells, grid.nx));
    const int h = uniform_int(rng, 1, std::min(max_cells, grid.ny));
    const int i0 = uniform_int(rng, 0, grid.nx - w);
    const int j0 = uniform_int(rng, 0, grid.ny - h);
    per_rectangle(i0, j0, w, h);
  }
}

struct Box {
  Eigen::Vector3d lo, hi;
  bool contains(const Eigen::Vector3d& p) const {
    return (p.array() > lo.array()).all() && (p.array() < hi.array()).all();
  }
};

void add_oriented(TriangleMesh& m, int a, int b, int c, const Eigen::Vector3d& outward) {
  const Eigen::Vector3d n = (m.vertices[b] - m.vertices[a]).cross(m.vertices[c] - m.vertices[a]);
  if (n.dot(outward) < 0.0) std::swap(b, c);
  m.triangles.emplace_back(a, b, c);
}

// The boundary of (union of `solid`) minus (union of `holes`), on the rectilinear grid of all
// box planes: neighbouring faces share grid nodes, so the surface is closed with no
// T-junctions (edge-manifold as long as no two solid cells touch only along an edge).
TriangleMesh boxes_mesh(const std::vector<Box>& solid, const std::vector<Box>& holes,
                        const std::string& source) {
  std::vector<double> axes[3];
  for (const auto* list : {&solid, &holes}) {
    for (const Box& b : *list) {
      for (int a = 0; a < 3; ++a) {
        axes[a].push_back(b.lo[a]);
        axes[a].push_back(b.hi[a]);
      }
    }
  }
  for (auto& v : axes) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  }
  const int n[3] = {static_cast<int>(axes[0].size()) - 1, static_cast<int>(axes[1].size()) - 1,
                    static_cast<int>(axes[2].size()) - 1};
  auto filled = [&](int i, int j, int k) {
    if (i < 0 || j < 0 || k < 0 || i >= n[0] || j >= n[1] || k >= n[2]) return false;
    const Eigen::Vector3d c(0.5 * (axes[0][i] + axes[0][i + 1]),
                            0.5 * (axes[1][j] + axes[1][j + 1]),
                            0.5 * (axes[2][k] + axes[2][k + 1]));
    bool in = false;
    for (const Box& b : solid) in = in || b.contains(c);
    for (const Box& b : holes) in = in && !b.contains(c);
    return in;
  };
  TriangleMesh m;
  m.source = source;
  std::vector<int> node_index(static_cast<size_t>(n[0] + 1) * (n[1] + 1) * (n[2] + 1), -1);
  auto node = [&](int i, int j, int k) {
    int& id = node_index[(static_cast<size_t>(i) * (n[1] + 1) + j) * (n[2] + 1) + k];
    if (id < 0) {
      id = static_cast<int>(m.vertices.size());
      m.vertices.emplace_back(axes[0][i], axes[1][j], axes[2][k]);
    }
    return id;
  };
  for (int i = 0; i < n[0]; ++i) {
    for (int j = 0; j < n[1]; ++j) {
      for (int k = 0; k < n[2]; ++k) {
        if (!filled(i, j, k)) continue;
        for (int axis = 0; axis < 3; ++axis) {
          for (int side = 0; side < 2; ++side) {
            int c[3] = {i, j, k};
            c[axis] += side ? 1 : -1;
            if (filled(c[0], c[1], c[2])) continue;
            // Face on the plane axes[axis][cell + side], spanning the other two axes.
            int lo[3] = {i, j, k};
            lo[axis] += side;
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            int q[4][3];
            for (int corner = 0; corner < 4; ++corner) {
              std::copy(lo, lo + 3, q[corner]);
              q[corner][u] += (corner == 1 || corner == 2);
              q[corner][v] += (corner >= 2);
            }
            Eigen::Vector3d outward = Eigen::Vector3d::Zero();
            outward[axis] = side ? 1.0 : -1.0;
            const int a = node(q[0][0], q[0][1], q[0][2]), b = node(q[1][0], q[1][1], q[1][2]);
            const int cc = node(q[2][0], q[2][1], q[2][2]), d = node(q[3][0], q[3][1], q[3][2]);
            add_oriented(m, a, b, cc, outward);
            add_oriented(m, a, cc, d, outward);
          }
        }
      }
    }
  }
  return m;
}

Box ground_slab(const StructureOptions& o) {
  if (!(o.size_x > 0 && o.size_y > 0 && o.slab_depth > 0)) {
    throw std::invalid_argument("StructureOptions: size_x, size_y and slab_depth must be positive");
  }
  return Box{{-0.5 * o.size_x, -0.5 * o.size_y, -o.slab_depth},
             {0.5 * o.size_x, 0.5 * o.size_y, 0.0}};
}

void require_positive(std::initializer_list<double> values, const char* what) {
  for (double v : values) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string(what) + ": every size must be a positive number");
    }
  }
}

}  // namespace

Heightfield flat_heightfield(const HeightfieldGrid& grid, double height) {
  return empty_heightfield(grid, height, "flat_heightfield");
}

Heightfield stairs_heightfield(const HeightfieldGrid& grid, double step_height, int step_cells) {
  if (step_cells <= 0) throw std::invalid_argument("stairs_heightfield: step_cells must be > 0");
  Heightfield hf = empty_heightfield(grid, 0.0, "stairs_heightfield");
  for (int i = 0; i < hf.nx; ++i) {
    for (int j = 0; j < hf.ny; ++j) hf.height(i, j) = (i / step_cells) * step_height;
  }
  return hf;
}

Heightfield boxes_heightfield(const HeightfieldGrid& grid, int count, double min_height,
                              double max_height, int max_cells, std::uint64_t seed) {
  Heightfield hf = empty_heightfield(grid, 0.0, "boxes_heightfield");
  std::mt19937_64 rng(seed);
  for_random_rectangles(grid, count, max_cells, rng, [&](int i0, int j0, int w, int h) {
    const double top = uniform(rng, min_height, max_height);
    for (int i = i0; i < i0 + w; ++i) {
      for (int j = j0; j < j0 + h; ++j) hf.height(i, j) = std::max(hf.height(i, j), top);
    }
  });
  return hf;
}

Heightfield pits_heightfield(const HeightfieldGrid& grid, int count, double depth, int max_cells,
                             std::uint64_t seed) {
  Heightfield hf = empty_heightfield(grid, 0.0, "pits_heightfield");
  std::mt19937_64 rng(seed);
  for_random_rectangles(grid, count, max_cells, rng, [&](int i0, int j0, int w, int h) {
    for (int i = i0; i < i0 + w; ++i) {
      for (int j = j0; j < j0 + h; ++j) hf.height(i, j) = -depth;
    }
  });
  return hf;
}

Heightfield random_heightfield(const HeightfieldGrid& grid, double min_height, double max_height,
                               std::uint64_t seed) {
  Heightfield hf = empty_heightfield(grid, 0.0, "random_heightfield");
  std::mt19937_64 rng(seed);
  for (double& h : hf.heights) h = uniform(rng, min_height, max_height);
  return hf;
}

TriangleMesh overhang_ledge_mesh(const StructureOptions& o, double clearance, double thickness) {
  require_positive({clearance, thickness}, "overhang_ledge_mesh");
  const double top = clearance + thickness;
  // A pillar near -x carries a slab that reaches out over open ground towards +x.
  const double x0 = -0.3 * o.size_x, wy = 0.3 * o.size_y;
  return boxes_mesh(
      {ground_slab(o), Box{{x0, -0.5 * wy, 0.0}, {x0 + 0.1 * o.size_x, 0.5 * wy, top}},
       Box{{x0, -wy, clearance}, {x0 + 0.6 * o.size_x, wy, top}}},
      {}, "overhang_ledge_mesh");
}

TriangleMesh tunnel_mesh(const StructureOptions& o, double tunnel_width, double tunnel_height,
                         double block_height) {
  require_positive({tunnel_width, tunnel_height, block_height}, "tunnel_mesh");
  if (tunnel_height >= block_height || tunnel_width >= 0.8 * o.size_y) {
    throw std::invalid_argument(
        "tunnel_mesh: the tunnel must be lower than the block and "
        "narrower than 0.8 * size_y");
  }
  const double half_len = 0.25 * o.size_x, half_w = 0.4 * o.size_y;
  // The cut starts at z = 0 so the ground slab stays under it as the tunnel floor.
  return boxes_mesh(
      {ground_slab(o), Box{{-half_len, -half_w, 0.0}, {half_len, half_w, block_height}}},
      {Box{{-half_len - 1.0, -0.5 * tunnel_width, 0.0},
           {half_len + 1.0, 0.5 * tunnel_width, tunnel_height}}},
      "tunnel_mesh");
}

TriangleMesh bridge_mesh(const StructureOptions& o, double clearance, double deck_thickness,
                         double deck_width) {
  require_positive({clearance, deck_thickness, deck_width}, "bridge_mesh");
  if (deck_width >= o.size_y)
    throw std::invalid_argument("bridge_mesh: deck_width must be < size_y");
  const double half_span = 0.35 * o.size_x, abutment = 0.1 * o.size_x, hw = 0.5 * deck_width;
  const double top = clearance + deck_thickness;
  return boxes_mesh(
      {ground_slab(o), Box{{-half_span, -hw, 0.0}, {-half_span + abutment, hw, clearance}},
       Box{{half_span - abutment, -hw, 0.0}, {half_span, hw, clearance}},
       Box{{-half_span, -hw, clearance}, {half_span, hw, top}}},
      {}, "bridge_mesh");
}

TriangleMesh bumpy_terrain_mesh(double size, std::size_t target_triangles, double bump_height,
                                double depth, std::uint64_t seed) {
  if (!(size > 0.0) || !(depth > bump_height) || bump_height < 0.0) {
    throw std::invalid_argument("bumpy_terrain_mesh: need size > 0 and depth > bump_height >= 0");
  }
  // 2 n^2 top + 8 n wall + 4 n bottom triangles.
  const int n =
      std::max(1, static_cast<int>((-12.0 + std::sqrt(144.0 + 8.0 * target_triangles)) / 4.0));
  std::mt19937_64 rng(seed);
  constexpr int kWaves = 12;
  double fx[kWaves], fy[kWaves], px[kWaves], py[kWaves];
  for (int k = 0; k < kWaves; ++k) {
    const double wavelength = uniform(rng, 0.1, 0.5) * size;
    const double angle = uniform(rng, 0.0, 6.283185307179586);
    fx[k] = 6.283185307179586 / wavelength * std::cos(angle);
    fy[k] = 6.283185307179586 / wavelength * std::sin(angle);
    px[k] = uniform(rng, 0.0, 6.283185307179586);
    py[k] = uniform(rng, 0.0, 6.283185307179586);
  }
  auto height = [&](double x, double y) {
    double z = 0.0;
    for (int k = 0; k < kWaves; ++k) z += std::sin(fx[k] * x + px[k]) * std::cos(fy[k] * y + py[k]);
    return bump_height * z / kWaves;
  };
  TriangleMesh m;
  m.source = "bumpy_terrain_mesh";
  m.vertices.reserve(static_cast<size_t>(n + 1) * (n + 1) + 4 * n + 1);
  m.triangles.reserve(2 * static_cast<size_t>(n) * n + 12 * n);
  const double h = size / n, x0 = -0.5 * size;
  auto top = [&](int i, int j) { return i * (n + 1) + j; };
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      const double x = x0 + i * h, y = x0 + j * h;
      m.vertices.emplace_back(x, y, height(x, y));
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      m.triangles.emplace_back(top(i, j), top(i + 1, j), top(i + 1, j + 1));
      m.triangles.emplace_back(top(i, j), top(i + 1, j + 1), top(i, j + 1));
    }
  }
  // Boundary loop counter-clockwise seen from above, with the outward normal of each side.
  std::vector<int> loop;
  std::vector<Eigen::Vector3d> normals;
  for (int i = 0; i < n; ++i)
    loop.push_back(top(i, 0)), normals.push_back(-Eigen::Vector3d::UnitY());
  for (int j = 0; j < n; ++j)
    loop.push_back(top(n, j)), normals.push_back(Eigen::Vector3d::UnitX());
  for (int i = n; i > 0; --i)
    loop.push_back(top(i, n)), normals.push_back(Eigen::Vector3d::UnitY());
  for (int j = n; j > 0; --j)
    loop.push_back(top(0, j)), normals.push_back(-Eigen::Vector3d::UnitX());
  const int bottom0 = static_cast<int>(m.vertices.size());
  for (int t : loop) m.vertices.emplace_back(m.vertices[t].x(), m.vertices[t].y(), -depth);
  const int centre = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0.0, 0.0, -depth);
  const int count = static_cast<int>(loop.size());
  for (int k = 0; k < count; ++k) {
    const int a = loop[k], b = loop[(k + 1) % count];
    const int c = bottom0 + k, d = bottom0 + (k + 1) % count;
    add_oriented(m, a, c, d, normals[k]);
    add_oriented(m, a, d, b, normals[k]);
    add_oriented(m, centre, c, d, -Eigen::Vector3d::UnitZ());
  }
  return m;
}

Heightfield upper_envelope_heightfield(const TriangleMesh& mesh, const HeightfieldGrid& grid,
                                       double empty_height) {
  Heightfield hf = empty_heightfield(grid, -std::numeric_limits<double>::infinity(),
                                     "upper_envelope_heightfield");
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices.at(t[0]);
    const Eigen::Vector3d& b = mesh.vertices.at(t[1]);
    const Eigen::Vector3d& c = mesh.vertices.at(t[2]);
    const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (std::abs(det) < 1e-300) continue;  // vertical: no area seen from above
    const double xmin = std::min({a.x(), b.x(), c.x()}), xmax = std::max({a.x(), b.x(), c.x()});
    const double ymin = std::min({a.y(), b.y(), c.y()}), ymax = std::max({a.y(), b.y(), c.y()});
    const int i0 =
        std::max(0, static_cast<int>(std::ceil((xmin - hf.min_point.x()) / hf.dx - 1e-9)));
    const int i1 =
        std::min(hf.nx - 1, static_cast<int>(std::floor((xmax - hf.min_point.x()) / hf.dx + 1e-9)));
    const int j0 =
        std::max(0, static_cast<int>(std::ceil((ymin - hf.min_point.y()) / hf.dx - 1e-9)));
    const int j1 =
        std::min(hf.ny - 1, static_cast<int>(std::floor((ymax - hf.min_point.y()) / hf.dx + 1e-9)));
    for (int i = i0; i <= i1; ++i) {
      for (int j = j0; j <= j1; ++j) {
        const double x = hf.min_point.x() + i * hf.dx, y = hf.min_point.y() + j * hf.dx;
        // Barycentric coordinates of the cell centre in the projected triangle.
        const double l1 = ((x - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (y - a.y())) / det;
        const double l2 = ((b.x() - a.x()) * (y - a.y()) - (x - a.x()) * (b.y() - a.y())) / det;
        const double l0 = 1.0 - l1 - l2;
        const double tol = -1e-12;
        if (l0 < tol || l1 < tol || l2 < tol) continue;
        // Relative to a: exact for horizontal triangles.
        hf.height(i, j) =
            std::max(hf.height(i, j), a.z() + l1 * (b.z() - a.z()) + l2 * (c.z() - a.z()));
      }
    }
  }
  for (double& h : hf.heights) {
    if (!std::isfinite(h)) h = empty_height;
  }
  return hf;
}

}  // namespace motionopt
