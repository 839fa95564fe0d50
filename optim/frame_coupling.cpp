#include "optim/frame_coupling.h"

#include "optim/parallel_frames.h"

namespace motionopt {

void gather_velocity_adjoints(const TermScratch& scratch, int T, int B, BodyAdjoints& adj) {
  for_each_index(T, 12.0 * B, [&](int t) {
    for (int b = 0; b < B; ++b) {
      const int i = t * B + b;
      if (t > 0) {
        adj.pos[i] += scratch.vec_coef[i - B];
        adj.rot[i] += scratch.rot_coef[i - B];
      }
      if (t < T - 1) {
        adj.pos[i] -= scratch.vec_coef[i];
        adj.rot[i] -= scratch.rot_coef[i];
      }
    }
  });
}

void gather_jerk_adjoints(const TermScratch& scratch, int T, int B, BodyAdjoints& adj) {
  const int K = T - 3;
  constexpr double kWeight[4] = {-1.0, 3.0, -3.0, 1.0};  // weight of p_{k+s}
  for_each_index(T, 24.0 * B, [&](int t) {
    for (int b = 0; b < B; ++b) {
      Vec3 sum = Vec3::Zero();
      for (int s = 0; s < 4; ++s) {
        const int k = t - s;
        if (k >= 0 && k < K) sum += kWeight[s] * scratch.vec_coef[k * B + b];
      }
      adj.pos[t * B + b] += sum;
    }
  });
}

}  // namespace motionopt
