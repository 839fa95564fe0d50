#include "optim/sliding_term.h"

#include <algorithm>

#include "kinematics/rotation.h"
#include "optim/frame_coupling.h"
#include "optim/pseudo_huber.h"

namespace motionopt {
namespace {

int prepare(const TermInputs& in, TermScratch& scratch, bool gradient) {
  const int V = in.states.num_frames - 1;
  if (V <= 0) return 0;
  const size_t n = static_cast<size_t>(V) * in.states.num_bodies;
  scratch.frame_sum.resize(V);
  if (gradient) {
    scratch.vec_coef.resize(n);  // every entry written by the frame pass
    scratch.rot_coef.resize(n);
  }
  return V;
}

double frame(const TermInputs& in, double weight, TermScratch& scratch, TermAdjoints* adjoints,
             int t) {
  const int B = in.states.num_bodies;
  constexpr double k = kSlidingHuberScale;
  const std::vector<double>& c = in.source.contacts;
  const std::vector<unsigned char>& mask = in.constraints.sliding_mask;
  // SMOOTHNESS's velocity errors at this index, bit for bit the ones computed below.
  const VelocityErrors* shared = scratch.velocity;
  double sum = 0.0;
  for (int b = 0; b < B; ++b) {
    const int i = t * B + b;
    const double m = std::max(0.0, std::min(c[i], c[i + B]));
    // Adds m * (...) = 0 to the sum and nothing to the adjoints (finite states; a NaN state
    // is reported by SMOOTHNESS, which reads every body).
    if (m == 0.0) {
      if (adjoints) {
        scratch.vec_coef[i] = Vec3::Zero();
        scratch.rot_coef[i] = Vec3::Zero();
      }
      continue;
    }
    Vec3 e = Vec3::Zero();
    double g = 0.0;
    Vec3 u = Vec3::Zero();
    if (!mask[i] && shared) {
      e = shared->position[i];
      g = shared->angle[i];
      u = shared->angle_axis[i];
    } else if (!mask[i]) {
      e = (in.states.position(t + 1, b) - in.states.position(t, b)) - in.source.body_vel[i];
      const Quat& r0 = in.states.rotation(t, b);
      const Quat& r1 = in.states.rotation(t + 1, b);
      g = angle_between_and_grad_b(r0, r1, &u) - in.source.body_rot_vel[i];
    }
    const PseudoHuber he = pseudo_huber(e.squaredNorm(), k);
    const PseudoHuber hg = pseudo_huber(g * g, k);
    sum += m * (he.value + hg.value);
    if (adjoints) {
      scratch.vec_coef[i] = (2.0 * weight * m * he.d_squared) * e;
      scratch.rot_coef[i] = (2.0 * weight * m * hg.d_squared * g) * u;
    }
  }
  return sum;
}

double work(const TermInputs& in) { return 150.0 * in.states.num_bodies; }

}  // namespace

const FramedTerm kSlidingTerm{prepare, frame, gather_velocity_pass, work};

}  // namespace motionopt
