#include "optim/frame_coupling.h"

#include <algorithm>

namespace motionopt {

// Whole rows of B bodies at a time, so that the frame checks stay out of the body loop; each
// entry still gets +c_{t-1} then -c_t, in that order.
void gather_velocity_adjoints(const TermScratch& scratch, int T, int B, int t, BodyAdjoints& adj) {
  Vec3* pos = &adj.pos[static_cast<size_t>(t) * B];
  Vec3* rot = &adj.rot[static_cast<size_t>(t) * B];
  if (t > 0) {
    const Vec3* vec = &scratch.vec_coef[static_cast<size_t>(t - 1) * B];
    const Vec3* ang = &scratch.rot_coef[static_cast<size_t>(t - 1) * B];
    for (int b = 0; b < B; ++b) {
      pos[b] += vec[b];
      rot[b] += ang[b];
    }
  }
  if (t < T - 1) {
    const Vec3* vec = &scratch.vec_coef[static_cast<size_t>(t) * B];
    const Vec3* ang = &scratch.rot_coef[static_cast<size_t>(t) * B];
    for (int b = 0; b < B; ++b) {
      pos[b] -= vec[b];
      rot[b] -= ang[b];
    }
  }
}

void gather_jerk_adjoints(const TermScratch& scratch, int T, int B, int t, BodyAdjoints& adj) {
  const int K = T - 3;
  constexpr double kWeight[4] = {-1.0, 3.0, -3.0, 1.0};  // weight of p_{k+s}
  // The jerks k = t - s that frame t enters (0 <= k < K), found once per frame.
  const int s_first = std::max(0, t - K + 1), s_last = std::min(3, t);
  Vec3* pos = &adj.pos[static_cast<size_t>(t) * B];
  for (int b = 0; b < B; ++b) {
    Vec3 sum = Vec3::Zero();
    for (int s = s_first; s <= s_last; ++s)
      sum += kWeight[s] * scratch.vec_coef[static_cast<size_t>(t - s) * B + b];
    pos[b] += sum;
  }
}

void gather_velocity_pass(const TermInputs& in, const TermScratch& scratch, TermAdjoints& adjoints,
                          int t) {
  gather_velocity_adjoints(scratch, in.states.num_frames, in.states.num_bodies, t, adjoints.body);
}

int prepare_jerk_pass(const TermInputs& in, TermScratch& scratch, bool gradient) {
  const int K = in.states.num_frames - 3;
  if (K <= 0) return 0;
  scratch.frame_sum.resize(K);
  if (gradient) scratch.vec_coef.resize(static_cast<size_t>(K) * in.states.num_bodies);
  return K;
}

void gather_jerk_pass(const TermInputs& in, const TermScratch& scratch, TermAdjoints& adjoints,
                      int t) {
  gather_jerk_adjoints(scratch, in.states.num_frames, in.states.num_bodies, t, adjoints.body);
}

}  // namespace motionopt
