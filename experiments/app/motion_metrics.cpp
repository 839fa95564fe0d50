#include "experiments/app/motion_metrics.h"

#include <algorithm>
#include <limits>
#include <vector>

#include "kinematics/forward_kinematics.h"

namespace motionopt {
namespace {

// A motion's world sample points and their signed distances, T * P.
struct SampledMotion {
  BodyStates states;
  BodyPointLayout layout;
  std::vector<Vec3> world;
  std::vector<double> phi;
  int P = 0;
  const Vec3& x(int t, int p) const { return world[static_cast<size_t>(t) * P + p]; }
  double d(int t, int p) const { return phi[static_cast<size_t>(t) * P + p]; }
};

// `reads_closest[b]`: some metric reads body b's closest point (else only its depth).
SampledMotion sample_motion(const Model& model, const MotionFrames& motion,
                            const BodyPoints& body_points, const SignedDistance& terrain,
                            const std::vector<char>& reads_closest) {
  SampledMotion s;
  const int T = motion.num_frames();
  forward_kinematics(model, motion, s.states);
  s.layout = make_body_point_layout(body_points, model.num_bodies());
  s.P = s.layout.num_points();
  s.world.resize(static_cast<size_t>(T) * s.P);
  for (int t = 0; t < T; ++t)
    for (int p = 0; p < s.P; ++p) {
      const int b = s.layout.point_body[p];
      s.world[static_cast<size_t>(t) * s.P + p] =
          s.states.rotation(t, b) * s.layout.local[p] + s.states.position(t, b);
    }
  const DistanceBound* bound = terrain.exact() ? terrain.distance_bound() : nullptr;
  if (!bound) {
    s.phi.resize(s.world.size());
    terrain.query(s.world.data(), s.world.size(), s.phi.data(), nullptr);
    return s;
  }
  // A point's phi is read where it is <= 0 (depth) and, of a body whose closest point is read,
  // where it is <= kSkateContactHeight (near) or the body's minimum. A point the terrain's
  // bounds prove above all these stays +inf, unqueried. Frame by frame, each point's search
  // starts from its cell in the frame before.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  s.phi.assign(s.world.size(), kInf);
  std::vector<double> lower(s.P), upper(s.P), values(s.P);
  std::vector<int> queried(s.P), hints(s.P, -1), query_hints(s.P);
  std::vector<Vec3> positions(s.P);
  for (int t = 0; t < T; ++t) {
    const Vec3* frame = s.world.data() + static_cast<size_t>(t) * s.P;
    int n = 0;
    for (int b = 0; b < model.num_bodies(); ++b) {
      const int first = s.layout.body_offset[b], end = s.layout.body_offset[b + 1];
      if (first == end) continue;
      const bool closest = reads_closest[b] != 0;
      if (!closest) {  // a ball around the body's points, proven clear of the terrain
        Vec3 lo = frame[first], hi = frame[first];
        bool finite = true;  // a NaN point must reach the metrics
        for (int p = first; p < end; ++p) {
          lo = lo.cwiseMin(frame[p]);
          hi = hi.cwiseMax(frame[p]);
          finite = finite && frame[p].allFinite();
        }
        const Vec3 centre = 0.5 * (lo + hi);
        double radius = 0.0;
        for (int p = first; p < end; ++p) radius = std::max(radius, (frame[p] - centre).norm());
        if (finite && bound->ball_lower_bound(centre, radius * (1.0 + 1e-12) + 1e-12) > 0.0)
          continue;
      }
      bound->point_bounds(frame + first, end - first, &lower[first], &upper[first]);
      double read_below = 0.0;
      if (closest) {
        double least_upper = kInf;
        for (int p = first; p < end; ++p) least_upper = std::min(least_upper, upper[p]);
        read_below = std::max(kSkateContactHeight, least_upper);
      }
      for (int p = first; p < end; ++p) {
        if (lower[p] > read_below) continue;
        queried[n] = p;
        positions[n] = frame[p];
        query_hints[n] = hints[p];
        ++n;
      }
    }
    if (n > 0)
      terrain.query_with_hints(positions.data(), n, values.data(), nullptr, query_hints.data());
    for (int k = 0; k < n; ++k) {
      s.phi[static_cast<size_t>(t) * s.P + queried[k]] = values[k];
      hints[queried[k]] = query_hints[k];
    }
  }
  return s;
}

// The step of body b's contact points from frame t to t+1: the points within 5 cm of the
// surface at both frames, else (mean only) the body's closest point at t.
struct PairStep {
  double mean = 0.0;      // mean horizontal step of the contact points
  double max_near = 0.0;  // largest horizontal step among the near points (0: none near)
  bool near = false;      // some point within 5 cm at both frames
};

PairStep pair_step(const SampledMotion& s, int t, int b) {
  PairStep r;
  const int first = s.layout.body_offset[b], last = s.layout.body_offset[b + 1];
  double sum = 0.0;
  int n = 0, closest = first;
  for (int p = first; p < last; ++p) {
    if (s.d(t, p) < s.d(t, closest)) closest = p;
    if (s.d(t, p) > kSkateContactHeight || s.d(t + 1, p) > kSkateContactHeight) continue;
    const double step = (s.x(t + 1, p) - s.x(t, p)).head<2>().norm();
    sum += step;
    ++n;
    r.max_near = std::max(r.max_near, step);
  }
  r.near = n > 0;
  r.mean = n > 0 ? sum / n : (s.x(t + 1, closest) - s.x(t, closest)).head<2>().norm();
  return r;
}

void add_pair(const PairStep& step, SkateMetrics& m, int& skating) {
  m.distance_m += step.mean;
  m.max_speed_m_per_s = std::max(m.max_speed_m_per_s, step.mean);  // times fps at the end
  skating += step.near && step.max_near > kSkateStepThreshold;
  ++m.pairs;
}

void finish(SkateMetrics& m, int skating, double fps) {
  m.max_speed_m_per_s *= fps;
  m.ratio = m.pairs > 0 ? static_cast<double>(skating) / m.pairs : 0.0;
}

std::vector<int> bodies_named(const Model& model, std::initializer_list<const char*> words) {
  std::vector<int> out;
  for (int b = 0; b < model.num_bodies(); ++b)
    for (const char* w : words)
      if (model.body(b).name.find(w) != std::string::npos) {
        out.push_back(b);
        break;
      }
  return out;
}

std::vector<int> height_contact_bodies(const Model& model) {
  if (!model.spec().contact_bodies.empty()) return model.contact_body_indices();
  std::vector<int> named = bodies_named(model, {"foot", "hand"});
  if (named.empty())
    for (int b = 0; b < model.num_bodies(); ++b) named.push_back(b);
  return named;
}

std::vector<int> foot_bodies(const Model& model) {
  std::vector<int> feet = bodies_named(model, {"foot"});
  if (feet.empty())
    for (int b = 0; b < model.num_bodies(); ++b) feet.push_back(b);
  return feet;
}

}  // namespace

ContactMetrics contact_metrics(const Model& model, const MotionFrames& motion,
                               const BodyPoints& body_points, const SignedDistance& terrain) {
  ContactMetrics m;
  const int T = motion.num_frames(), B = model.num_bodies();
  if (T == 0) return m;
  const bool labelled = !motion.contacts.empty();
  auto contact = [&](int t, int b) { return labelled ? motion.contacts[t][b] : 0.0; };
  const std::vector<int> contact_bodies = height_contact_bodies(model);
  std::vector<char> reads_closest(B, 0);
  for (int b : contact_bodies) reads_closest[b] = 1;
  for (int t = 0; t < T; ++t)
    for (int b = 0; b < B; ++b)
      if (contact(t, b) > 0.5) reads_closest[b] = 1;
  const SampledMotion s = sample_motion(model, motion, body_points, terrain, reads_closest);
  const BodyPointLayout& layout = s.layout;
  const int P = s.P;
  const std::vector<double>& phi = s.phi;

  const std::vector<int> feet = foot_bodies(model);

  double depth_sum = 0.0, gap_sum = 0.0;
  for (int t = 0; t < T; ++t) {
    double frame_depth = 0.0;
    for (int b = 0; b < B; ++b) {
      double closest = std::numeric_limits<double>::infinity();
      for (int p = layout.body_offset[b]; p < layout.body_offset[b + 1]; ++p) {
        const double v = phi[static_cast<size_t>(t) * P + p];
        frame_depth = std::max(frame_depth, -v);
        closest = std::min(closest, v);
      }
      if (contact(t, b) > 0.5 && layout.count(b) > 0) {
        gap_sum += std::max(0.0, closest);
        ++m.contact_frames;
      }
    }
    m.max_penetration_m = std::max(m.max_penetration_m, frame_depth);
    depth_sum += frame_depth;
  }
  for (int t = 0; t + 1 < T; ++t)
    for (int b : feet)
      if (contact(t, b) > 0.5 && contact(t + 1, b) > 0.5)
        m.foot_sliding_m +=
            (s.states.position(t + 1, b) - s.states.position(t, b)).head<2>().norm();
  m.mean_penetration_m = depth_sum / T;
  m.contact_distance_m = m.contact_frames > 0 ? gap_sum / m.contact_frames : 0.0;

  int skating = 0, height_skating = 0;
  for (int t = 0; t + 1 < T; ++t) {
    for (int b = 0; b < B; ++b)
      if (layout.count(b) > 0 && contact(t, b) > 0.5 && contact(t + 1, b) > 0.5)
        add_pair(pair_step(s, t, b), m.skate, skating);
    for (int b : contact_bodies) {
      if (layout.count(b) == 0) continue;
      const PairStep step = pair_step(s, t, b);
      if (step.near) add_pair(step, m.height_skate, height_skating);
    }
  }
  finish(m.skate, skating, motion.fps);
  finish(m.height_skate, height_skating, motion.fps);
  return m;
}

std::vector<std::vector<double>> foot_steps(const Model& model, const MotionFrames& motion,
                                            const BodyPoints& body_points,
                                            const SignedDistance& terrain,
                                            std::vector<std::string>* names) {
  const int T = motion.num_frames();
  const std::vector<int> feet = foot_bodies(model);
  if (names) {
    names->clear();
    for (int b : feet) names->push_back(model.body(b).name);
  }
  std::vector<std::vector<double>> out(std::max(0, T - 1), std::vector<double>(feet.size(), 0.0));
  if (T < 2) return out;
  std::vector<char> reads_closest(model.num_bodies(), 0);
  for (int b : feet) reads_closest[b] = 1;
  const SampledMotion s = sample_motion(model, motion, body_points, terrain, reads_closest);
  for (int t = 0; t + 1 < T; ++t)
    for (size_t k = 0; k < feet.size(); ++k)
      if (s.layout.count(feet[k]) > 0) out[t][k] = pair_step(s, t, feet[k]).mean;
  return out;
}

double max_foot_jump_m(const Model& model, const MotionFrames& motion, const MotionFrames& source) {
  const int T = std::min(motion.num_frames(), source.num_frames());
  BodyStates a, b;
  forward_kinematics(model, motion, a);
  forward_kinematics(model, source, b);
  double jump = 0.0;
  for (int t = 0; t + 1 < T; ++t)
    for (int f : foot_bodies(model)) {
      const Vec3 step = a.position(t + 1, f) - a.position(t, f);
      const Vec3 source_step = b.position(t + 1, f) - b.position(t, f);
      jump = std::max(jump, (step - source_step).norm());
    }
  return jump;
}

nlohmann::json to_json(const SkateMetrics& m) {
  return {{"distance_m", m.distance_m},
          {"max_speed_m_per_s", m.max_speed_m_per_s},
          {"ratio", m.ratio},
          {"pairs", m.pairs}};
}

nlohmann::json to_json(const ContactMetrics& m) {
  return {{"max_penetration_m", m.max_penetration_m},  {"mean_penetration_m", m.mean_penetration_m},
          {"foot_sliding_m", m.foot_sliding_m},        {"contact_distance_m", m.contact_distance_m},
          {"contact_frames", m.contact_frames},        {"skate", to_json(m.skate)},
          {"skate_by_height", to_json(m.height_skate)}};
}

}  // namespace motionopt
