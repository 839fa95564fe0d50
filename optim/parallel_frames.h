// Deterministic helpers: a parallel loop over frames and a sequential sum.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <numeric>
#include <vector>

#include "kinematics/serial_scope.h"

namespace motionopt {

// Calls fn(t) for t in [0, n), in parallel when the work is worth it. `work_per_item` is a
// rough count of flops per item; loops below ~20k flops run serially (TBB overhead). Each
// thread gets an equal share, fixed up front: an evaluation's loops last microseconds, and the
// auto partitioner's finer splits and stealing cost more than the balance they bring. At 2
// threads, interleaved medians: TEASER 1000 iterations 0.161 -> 0.150 ms/it (7 runs), 254
// frames 0.721 -> 0.667 (5); the affinity partitioner, in other runs: 0.169 against static's
// 0.151, 0.681 against 0.654.
template <class Fn>
void for_each_index(int n, double work_per_item, const Fn& fn) {
  if (n <= 0) return;
  if (n == 1 || n * work_per_item < 2e4) {
    for (int t = 0; t < n; ++t) fn(t);
    return;
  }
  const int grain = std::max(1, static_cast<int>(1e4 / std::max(1.0, work_per_item)));
  parallel_for_unless_serial(
      tbb::blocked_range<int>(0, n, grain),
      [&](const tbb::blocked_range<int>& r) {
        for (int t = r.begin(); t != r.end(); ++t) fn(t);
      },
      tbb::static_partitioner());
}

// Sum in index order (fixed, so results do not depend on threads).
inline double sum_in_order(const std::vector<double>& v, int n) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += v[i];
  return s;
}

inline void zero_fill(std::vector<double>& v, int n) {
  if (static_cast<int>(v.size()) < n) v.resize(n);
  std::fill(v.begin(), v.begin() + n, 0.0);
}

}  // namespace motionopt
