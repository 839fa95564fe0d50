#include "optim/plant_term.h"

#include <algorithm>
#include <limits>

#include "optim/pseudo_huber.h"

namespace motionopt {
namespace {

// Runs s..e of frames whose label is above the threshold, for body b of contacts (T * B).
std::vector<std::pair<int, int>> runs_of_body(const std::vector<double>& contacts, int T, int B,
                                              int b, double threshold) {
  std::vector<std::pair<int, int>> runs;
  for (int t = 0; t < T; ++t) {
    if (!(contacts[static_cast<size_t>(t) * B + b] > threshold)) continue;
    if (!runs.empty() && runs.back().second == t - 1)
      runs.back().second = t;
    else
      runs.emplace_back(t, t);
  }
  return runs;
}

// The rigid shift that puts the closest of `points` on the surface: a few steps of
// x <- x - phi(x) grad phi(x) on the closest point (exact for planes and straight faces).
Vec3 surface_shift(const std::vector<Vec3>& points, const SignedDistance& terrain) {
  std::vector<double> phi(points.size());
  terrain.query(points.data(), points.size(), phi.data(), nullptr);
  const size_t closest = std::min_element(phi.begin(), phi.end()) - phi.begin();
  Vec3 x = points[closest];
  for (int k = 0; k < 4; ++k) {
    double v = 0;
    Vec3 g;
    terrain.query(&x, 1, &v, &g);
    if (!std::isfinite(v) || !g.allFinite() || std::abs(v) < 1e-9) break;
    x -= v * g;
  }
  return x - points[closest];
}

}  // namespace

std::vector<double> plant_pair_weights(const std::vector<double>& contacts, int num_frames,
                                       int num_bodies, const ContactModelOptions& options) {
  const int T = num_frames, B = num_bodies;
  std::vector<double> m(static_cast<size_t>(std::max(0, T - 1)) * B, 0.0);
  if (contacts.empty()) return m;
  const double ramp_length = options.blend_frames + 1.0;
  auto c = [&](int t, int b) { return contacts[static_cast<size_t>(t) * B + b]; };
  for (int b = 0; b < B; ++b) {
    for (const auto& [s, e] : runs_of_body(contacts, T, B, b, options.contact_threshold)) {
      for (int t = s; t < e; ++t) {
        const double ramp = std::min(1.0, (std::min(t - s, e - 1 - t) + 1) / ramp_length);
        m[static_cast<size_t>(t) * B + b] = ramp * std::min(c(t, b), c(t + 1, b));
      }
    }
  }
  return m;
}

PlantData make_plant_data(const std::vector<double>& contacts, const BodyStates& source,
                          const BodyPointLayout& layout, const SignedDistance* terrain,
                          const ContactModelOptions& options) {
  PlantData d;
  d.huber_scale = options.huber_scale;
  const int T = source.num_frames, B = source.num_bodies, P = layout.num_points();
  if (options.target == PlantTarget::kStep) {
    d.pair_weight = plant_pair_weights(contacts, T, B, options);
    return d;
  }
  d.frame_weight.assign(static_cast<size_t>(T) * B, 0.0);
  d.anchor.assign(static_cast<size_t>(T) * P, Vec3::Zero());
  if (contacts.empty()) return d;
  const double ramp_length = options.blend_frames + 1.0;
  for (int b = 0; b < B; ++b) {
    const int first = layout.body_offset[b], n = layout.count(b);
    if (n == 0) continue;
    for (const auto& [s, e] : runs_of_body(contacts, T, B, b, options.contact_threshold)) {
      std::vector<Vec3> anchor(n, Vec3::Zero());
      for (int t = s; t <= e; ++t) {
        const Mat3 R = source.rotation(t, b).toRotationMatrix();
        for (int i = 0; i < n; ++i)
          anchor[i] += R * layout.local[first + i] + source.position(t, b);
      }
      for (Vec3& a : anchor) a /= (e - s + 1);
      if (terrain) {
        const Vec3 shift = surface_shift(anchor, *terrain);
        for (Vec3& a : anchor) a += shift;
      }
      for (int t = s; t <= e; ++t) {
        const double ramp = std::min(1.0, (std::min(t - s, e - t) + 1) / ramp_length);
        d.frame_weight[static_cast<size_t>(t) * B + b] =
            ramp * contacts[static_cast<size_t>(t) * B + b];
        for (int i = 0; i < n; ++i) d.anchor[static_cast<size_t>(t) * P + first + i] = anchor[i];
      }
    }
  }
  return d;
}

namespace {

// The step target (pairs t, t+1: frame indices t < T-1, coefficients gathered) or the anchor
// target (frames t < T), as in.source.plant holds one or the other.
bool anchor_target(const TermInputs& in) { return !in.source.plant.anchor.empty(); }

int prepare(const TermInputs& in, TermScratch& scratch, bool gradient) {
  const int T = in.states.num_frames;
  const int B = in.states.num_bodies;
  const int P = in.layout.num_points();
  if (anchor_target(in)) {
    if (P == 0 || in.source.plant.frame_weight.size() != static_cast<size_t>(T) * B) return 0;
    scratch.frame_sum.resize(T);
    return T;
  }
  const int V = T - 1;
  if (V <= 0 || P == 0 || in.source.plant.pair_weight.size() != static_cast<size_t>(V) * B)
    return 0;
  scratch.frame_sum.resize(V);
  if (gradient) scratch.vec_coef.assign(static_cast<size_t>(V) * P, Vec3::Zero());
  return V;
}

double step_frame(const TermInputs& in, double weight, TermScratch& scratch, TermAdjoints* adjoints,
                  int t) {
  const int B = in.states.num_bodies;
  const int P = in.layout.num_points();
  const std::vector<double>& m = in.source.plant.pair_weight;
  const double k = in.source.plant.huber_scale;
  double sum = 0.0;
  for (int b = 0; b < B; ++b) {
    const double mb = m[static_cast<size_t>(t) * B + b];
    const int n = in.layout.count(b);
    if (mb == 0.0 || n == 0) continue;
    double body_sum = 0.0;
    for (int i = in.layout.body_offset[b]; i < in.layout.body_offset[b + 1]; ++i) {
      const Vec3 e = in.points.pos[static_cast<size_t>(t + 1) * P + i] -
                     in.points.pos[static_cast<size_t>(t) * P + i];
      const PseudoHuber h = pseudo_huber(e.squaredNorm(), k);
      body_sum += h.value;
      if (adjoints)
        scratch.vec_coef[static_cast<size_t>(t) * P + i] =
            (2.0 * weight * mb * h.d_squared / n) * e;
    }
    sum += mb * body_sum / n;
  }
  return sum;
}

double anchor_frame(const TermInputs& in, double weight, TermAdjoints* adjoints, int t) {
  const int B = in.states.num_bodies;
  const int P = in.layout.num_points();
  const std::vector<double>& w = in.source.plant.frame_weight;
  const double k = in.source.plant.huber_scale;
  double sum = 0.0;
  for (int b = 0; b < B; ++b) {
    const double wb = w[static_cast<size_t>(t) * B + b];
    const int n = in.layout.count(b);
    if (wb == 0.0 || n == 0) continue;
    double body_sum = 0.0;
    for (int i = in.layout.body_offset[b]; i < in.layout.body_offset[b + 1]; ++i) {
      const size_t ti = static_cast<size_t>(t) * P + i;
      const Vec3 e = in.points.pos[ti] - in.source.plant.anchor[ti];
      const PseudoHuber h = pseudo_huber(e.squaredNorm(), k);
      body_sum += h.value;
      if (adjoints) adjoints->point[ti] += (2.0 * weight * wb * h.d_squared / n) * e;
    }
    sum += wb * body_sum / n;
  }
  return sum;
}

double frame(const TermInputs& in, double weight, TermScratch& scratch, TermAdjoints* adjoints,
             int t) {
  return anchor_target(in) ? anchor_frame(in, weight, adjoints, t)
                           : step_frame(in, weight, scratch, adjoints, t);
}

// Pair t moves x_{t+1} by +g and x_t by -g; each frame gathers its two pairs.
void gather(const TermInputs& in, const TermScratch& scratch, TermAdjoints& adjoints, int t) {
  if (anchor_target(in)) return;
  const int P = in.layout.num_points();
  const int V = in.states.num_frames - 1;
  for (int i = 0; i < P; ++i) {
    Vec3 g = Vec3::Zero();
    if (t > 0) g += scratch.vec_coef[static_cast<size_t>(t - 1) * P + i];
    if (t < V) g -= scratch.vec_coef[static_cast<size_t>(t) * P + i];
    adjoints.point[static_cast<size_t>(t) * P + i] += g;
  }
}

double work(const TermInputs& in) { return 20.0 * in.layout.num_points(); }

}  // namespace

const FramedTerm kPlantTerm{prepare, frame, gather, work};

}  // namespace motionopt
