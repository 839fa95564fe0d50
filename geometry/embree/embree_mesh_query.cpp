#include "geometry/embree/embree_mesh_query.h"

#include <embree3/rtcore.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace motionopt {
namespace {

ClosestPointOnMesh closest_point_on_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                            const Eigen::Vector3d& b, int edge, int vertex_a,
                                            int vertex_b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
  ClosestPointOnMesh r;
  if (t <= 0.0) {
    r.point = a;
    r.feature = TriangleFeature::kVertex;
    r.feature_index = vertex_a;
  } else if (t >= 1.0) {
    r.point = b;
    r.feature = TriangleFeature::kVertex;
    r.feature_index = vertex_b;
  } else {
    r.point = a + t * ab;
    r.feature = TriangleFeature::kEdge;
    r.feature_index = edge;
  }
  r.squared_distance = (p - r.point).squaredNorm();
  return r;
}

ClosestPointOnMesh make_result(const Eigen::Vector3d& p, const Eigen::Vector3d& point,
                               TriangleFeature feature, int index) {
  ClosestPointOnMesh r;
  r.point = point;
  r.squared_distance = (p - point).squaredNorm();
  r.feature = feature;
  r.feature_index = index;
  return r;
}

}  // namespace

ClosestPointOnMesh closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                             const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a;
  const double area2 = ab.cross(ac).squaredNorm();
  if (!(area2 > 1e-24 * ab.squaredNorm() * ac.squaredNorm()) || area2 == 0.0) {
    ClosestPointOnMesh best = closest_point_on_segment(p, a, b, 0, 0, 1);
    for (const ClosestPointOnMesh& r :
         {closest_point_on_segment(p, b, c, 1, 1, 2), closest_point_on_segment(p, c, a, 2, 2, 0)})
      if (r.squared_distance < best.squared_distance) best = r;
    return best;
  }
  const Eigen::Vector3d ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return make_result(p, a, TriangleFeature::kVertex, 0);
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return make_result(p, b, TriangleFeature::kVertex, 1);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
    return make_result(p, a + (d1 / (d1 - d3)) * ab, TriangleFeature::kEdge, 0);
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return make_result(p, c, TriangleFeature::kVertex, 2);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
    return make_result(p, a + (d2 / (d2 - d6)) * ac, TriangleFeature::kEdge, 2);
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return make_result(p, b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b),
                       TriangleFeature::kEdge, 1);
  const double denom = 1.0 / (va + vb + vc);
  return make_result(p, a + ab * (vb * denom) + ac * (vc * denom), TriangleFeature::kFace, 0);
}

struct EmbreeMeshQuery::Impl {
  TriangleMesh mesh;
  Eigen::Vector3d origin;              // world position of the local origin
  std::vector<Eigen::Vector3d> local;  // vertices - origin, double
  // Per triangle, its box (local): lets distances_near skip most near triangles.
  std::vector<Eigen::AlignedBox3d> boxes;
  float radius_pad = 0.0f;             // covers float rounding of the query point
  std::atomic<long long> embree_bytes{0};
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

namespace {

struct PointQueryState {
  const std::vector<Eigen::Vector3i>* triangles;
  const std::vector<Eigen::Vector3d>* local;
  float radius_pad;
  Eigen::Vector3d p;  // local, double
  ClosestPointOnMesh best;
};

bool closest_point_callback(RTCPointQueryFunctionArguments* args) {
  auto* s = static_cast<PointQueryState*>(args->userPtr);
  const int t = static_cast<int>(args->primID);
  const Eigen::Vector3i& tri = (*s->triangles)[t];
  const auto& v = *s->local;
  ClosestPointOnMesh r = closest_point_on_triangle(s->p, v[tri[0]], v[tri[1]], v[tri[2]]);
  const bool better = r.squared_distance < s->best.squared_distance ||
                      (r.squared_distance == s->best.squared_distance && t < s->best.triangle);
  if (!better) return false;
  r.triangle = t;
  s->best = r;
  // Pad the radius so triangles at the same distance are still visited (tie-break).
  const float radius =
      static_cast<float>(std::sqrt(r.squared_distance)) * (1.0f + 1e-6f) + s->radius_pad;
  if (radius < args->query->radius) {
    args->query->radius = radius;
    return true;
  }
  return false;
}

struct GatherState {
  const std::vector<Eigen::AlignedBox3d>* boxes;
  Eigen::Vector3d p;  // local, double
  double squared_reach;
  std::vector<int>* found;
};

// Every triangle whose box lies within the reach (in double); the radius never shrinks.
bool gather_callback(RTCPointQueryFunctionArguments* args) {
  auto* s = static_cast<GatherState*>(args->userPtr);
  const int t = static_cast<int>(args->primID);
  if ((*s->boxes)[t].squaredExteriorDistance(s->p) <= s->squared_reach) s->found->push_back(t);
  return false;
}

bool memory_monitor(void* user, ssize_t bytes, bool /*post*/) {
  static_cast<std::atomic<long long>*>(user)->fetch_add(bytes);
  return true;
}

std::string where(const TriangleMesh& mesh) {
  return "EmbreeMeshQuery (mesh '" + mesh.source + "')";
}

}  // namespace

EmbreeMeshQuery::EmbreeMeshQuery(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.mesh = mesh;
  if (mesh.vertices.empty() || mesh.triangles.empty())
    throw std::invalid_argument(where(mesh) + ": vertices and triangles must not be empty");
  const int nv = static_cast<int>(mesh.vertices.size());
  for (const Eigen::Vector3i& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || t[k] >= nv)
        throw std::invalid_argument(where(mesh) + ": triangles index vertex " +
                                    std::to_string(t[k]) + ", expected 0.." +
                                    std::to_string(nv - 1));
  Eigen::Vector3d lo = mesh.vertices[0], hi = mesh.vertices[0];
  for (const Eigen::Vector3d& v : mesh.vertices) {
    if (!v.allFinite()) throw std::invalid_argument(where(mesh) + ": a vertex is not finite");
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  m.origin = 0.5 * (lo + hi);
  m.local.reserve(nv);
  for (const Eigen::Vector3d& v : mesh.vertices) m.local.push_back(v - m.origin);
  m.boxes.reserve(mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    m.boxes.emplace_back(m.local[t[0]]);
    m.boxes.back().extend(m.local[t[1]]).extend(m.local[t[2]]);
  }
  const double extent = (hi - lo).maxCoeff();
  m.radius_pad = static_cast<float>(1e-6 * (extent + 1.0));

  m.device = rtcNewDevice(nullptr);
  if (!m.device) throw std::runtime_error(where(mesh) + ": rtcNewDevice failed");
  rtcSetDeviceMemoryMonitorFunction(m.device, memory_monitor, &m.embree_bytes);
  m.scene = rtcNewScene(m.device);
  rtcSetSceneFlags(m.scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(m.scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geom = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                         RTC_FORMAT_FLOAT3, 3 * sizeof(float), nv));
  auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0,
                                                            RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                                            mesh.triangles.size()));
  if (!vb || !ib) throw std::runtime_error(where(mesh) + ": Embree buffer allocation failed");
  for (int i = 0; i < nv; ++i)
    for (int k = 0; k < 3; ++k) vb[3 * i + k] = static_cast<float>(m.local[i][k]);
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) ib[3 * t + k] = static_cast<unsigned>(mesh.triangles[t][k]);
  rtcCommitGeometry(geom);
  rtcAttachGeometry(m.scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(m.scene);
  if (rtcGetDeviceError(m.device) != RTC_ERROR_NONE)
    throw std::runtime_error(where(mesh) + ": Embree scene build failed");
}

EmbreeMeshQuery::~EmbreeMeshQuery() = default;

ClosestPointOnMesh EmbreeMeshQuery::closest_point(const Eigen::Vector3d& p,
                                                  double max_distance) const {
  PointQueryState state{
      &impl_->mesh.triangles, &impl_->local, impl_->radius_pad, p - impl_->origin, {}};
  RTCPointQuery query;
  query.x = static_cast<float>(state.p.x());
  query.y = static_cast<float>(state.p.y());
  query.z = static_cast<float>(state.p.z());
  query.radius = std::isfinite(max_distance)
                     ? static_cast<float>(max_distance) * (1.0f + 1e-6f) + impl_->radius_pad
                     : std::numeric_limits<float>::infinity();
  query.time = 0.0f;
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(impl_->scene, &query, &context, closest_point_callback, &state);
  ClosestPointOnMesh r = state.best;
  if (r.triangle >= 0 && r.squared_distance > max_distance * max_distance) r = {};
  if (r.triangle >= 0) r.point += impl_->origin;
  return r;
}

void EmbreeMeshQuery::distances_near(const Eigen::Vector3d* points, std::size_t count, double cap,
                                     double* distances) const {
  // Groups of at most this many points gather their near triangles together: smaller groups
  // reach fewer triangles, at one closest_point and one gather each.
  constexpr std::size_t kGroup = 64;
  std::vector<std::size_t> all(count);
  for (std::size_t i = 0; i < count; ++i) all[i] = i;
  // Octants of the points' box, until groups are small enough.
  std::vector<std::vector<std::size_t>> pending{std::move(all)};
  while (!pending.empty()) {
    std::vector<std::size_t> group = std::move(pending.back());
    pending.pop_back();
    if (group.empty()) continue;
    Eigen::Vector3d lo = points[group[0]], hi = lo;
    for (std::size_t i : group) lo = lo.cwiseMin(points[i]), hi = hi.cwiseMax(points[i]);
    if (group.size() == 1) {
      distances[group[0]] = std::min(std::sqrt(closest_point(lo).squared_distance), cap);
      continue;
    }
    if (group.size() <= kGroup || lo == hi) {
      distances_of_group(points, group, lo, hi, cap, distances);
      continue;
    }
    const Eigen::Vector3d mid = 0.5 * (lo + hi);
    std::vector<std::vector<std::size_t>> octant(8);
    for (std::size_t i : group) {
      const Eigen::Vector3d& p = points[i];
      octant[(p.x() > mid.x()) + 2 * (p.y() > mid.y()) + 4 * (p.z() > mid.z())].push_back(i);
    }
    for (auto& o : octant) pending.push_back(std::move(o));
  }
}

void EmbreeMeshQuery::distances_of_group(const Eigen::Vector3d* points,
                                         const std::vector<std::size_t>& group,
                                         const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                         double cap, double* distances) const {
  // Beyond this many triangles near, a closest_point per point (Embree's BVH) is faster.
  constexpr std::size_t kMaxNear = 192;
  const Impl& m = *impl_;
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const double spread = 0.5 * (hi - lo).norm();
  // Every point lies within `spread` of the centre, so its distance is at most the centre's
  // plus spread, and a closest triangle under cap lies within reach of the centre.
  const ClosestPointOnMesh at_centre = closest_point(centre);
  // (Padded: the closest triangle's own distance squared may round above reach squared.)
  const double reach =
      (std::min(std::sqrt(at_centre.squared_distance) + spread, cap) + spread) * (1.0 + 1e-9);
  if (std::sqrt(at_centre.squared_distance) - spread >= cap) {  // every point at cap or beyond
    for (std::size_t i : group) distances[i] = cap;
    return;
  }
  std::vector<int> near;
  if (std::isfinite(reach)) {
    GatherState state{&m.boxes, centre - m.origin, reach * reach, &near};
    RTCPointQuery query;
    query.x = static_cast<float>(state.p.x());
    query.y = static_cast<float>(state.p.y());
    query.z = static_cast<float>(state.p.z());
    query.radius = static_cast<float>(reach) * (1.0f + 1e-6f) + m.radius_pad;
    query.time = 0.0f;
    RTCPointQueryContext context;
    rtcInitPointQueryContext(&context);
    rtcPointQuery(m.scene, &query, &context, gather_callback, &state);
  }
  if (!std::isfinite(reach) || near.size() > kMaxNear) {
    for (std::size_t i : group)
      distances[i] = std::min(std::sqrt(closest_point(points[i]).squared_distance), cap);
    return;
  }
  // Nearest to the centre first: each point then finds its closest early, and stops where the
  // rest lie farther than its best even allowing for its offset from the centre (a box's
  // distance changes by at most that offset).
  std::vector<std::pair<double, int>> by_distance(near.size());
  for (std::size_t k = 0; k < near.size(); ++k)
    by_distance[k] = {std::sqrt(m.boxes[near[k]].squaredExteriorDistance(centre - m.origin)),
                      near[k]};
  std::sort(by_distance.begin(), by_distance.end());
  for (std::size_t k = 0; k < near.size(); ++k) near[k] = by_distance[k].second;
  const double offset = spread * (1.0 + 1e-9);  // never short by rounding
  std::size_t previous = 0;  // the previous point's closest: a tight start for its neighbour
  for (std::size_t i : group) {
    const Eigen::Vector3d p = points[i] - m.origin;
    double best = std::numeric_limits<double>::infinity(), best_root = best;
    auto measure = [&](std::size_t k) {
      const Eigen::Vector3i& t = m.mesh.triangles[near[k]];
      const double d2 = closest_point_on_triangle(p, m.local[t[0]], m.local[t[1]], m.local[t[2]])
                            .squared_distance;
      if (d2 < best) best = d2, best_root = std::sqrt(d2), previous = k;
    };
    if (!near.empty()) measure(previous);
    const std::size_t first = previous;
    // A triangle whose box lies farther than the best so far is ruled out (the margin keeps
    // rounding from ruling out a tie).
    for (std::size_t k = 0; k < near.size(); ++k) {
      if (by_distance[k].first - offset > best_root * (1.0 + 1e-12)) break;
      if (k == first || m.boxes[near[k]].squaredExteriorDistance(p) > best * (1.0 + 1e-12))
        continue;
      measure(k);
    }
    distances[i] = std::min(std::sqrt(best), cap);
  }
}

std::optional<RayHitOnMesh> EmbreeMeshQuery::cast_ray(const Eigen::Vector3d& origin,
                                                      const Eigen::Vector3d& direction,
                                                      bool up_facing_only) const {
  const Impl& m = *impl_;
  const Eigen::Vector3d d = direction.normalized();
  const Eigen::Vector3d o = origin - m.origin;
  float tnear = 0.0f;
  for (int attempt = 0; attempt < 1000; ++attempt) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh;
    rh.ray.org_x = static_cast<float>(o.x());
    rh.ray.org_y = static_cast<float>(o.y());
    rh.ray.org_z = static_cast<float>(o.z());
    rh.ray.dir_x = static_cast<float>(d.x());
    rh.ray.dir_y = static_cast<float>(d.y());
    rh.ray.dir_z = static_cast<float>(d.z());
    rh.ray.tnear = tnear;
    rh.ray.tfar = std::numeric_limits<float>::infinity();
    rh.ray.time = 0.0f;
    rh.ray.mask = static_cast<unsigned>(-1);
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(m.scene, &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
    const int t = static_cast<int>(rh.hit.primID);
    const Eigen::Vector3i& tri = m.mesh.triangles[t];
    const Eigen::Vector3d& a = m.local[tri[0]];
    const Eigen::Vector3d n = (m.local[tri[1]] - a).cross(m.local[tri[2]] - a);
    if (up_facing_only && !(n.z() > 0.0)) {
      tnear = rh.ray.tfar * (1.0f + 1e-6f) + m.radius_pad;
      continue;
    }
    // Refine the float hit on the triangle's plane in double.
    const double nd = n.dot(d);
    double dist = rh.ray.tfar;
    if (std::abs(nd) > 1e-12 * n.norm()) dist = n.dot(a - o) / nd;
    return RayHitOnMesh{origin + dist * d, dist, t};
  }
  return std::nullopt;
}

const TriangleMesh& EmbreeMeshQuery::mesh() const { return impl_->mesh; }

std::size_t EmbreeMeshQuery::memory_bytes() const {
  const Impl& m = *impl_;
  return static_cast<std::size_t>(std::max(0LL, m.embree_bytes.load())) +
         m.local.size() * sizeof(Eigen::Vector3d) +
         m.mesh.vertices.size() * sizeof(Eigen::Vector3d) +
         m.mesh.triangles.size() * sizeof(Eigen::Vector3i) +
         m.boxes.size() * sizeof(Eigen::AlignedBox3d);
}

}  // namespace motionopt
