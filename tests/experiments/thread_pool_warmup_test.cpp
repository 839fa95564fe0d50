#include "experiments/app/thread_pool_warmup.h"

#include <gtest/gtest.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <functional>

namespace motionopt {
namespace {

long parallel_sum(long n) {
  return tbb::parallel_reduce(
      tbb::blocked_range<long>(0, n), 0L,
      [](const tbb::blocked_range<long>& r, long s) {
        for (long i = r.begin(); i != r.end(); ++i) s += i;
        return s;
      },
      std::plus<long>());
}

// The helper must neither change what parallel work computes nor keep its owner waiting: a
// lost wake-up or a deadlock with TBB would hang here (and ctest's timeout would fail it).
TEST(ThreadPoolWarmup, ParallelWorkBesideItIsRightAndItAlwaysLetsGo) {
  for (int round = 0; round < 20; ++round) {
    ThreadPoolWarmup warmup;
    if (round % 2 == 0) {
      EXPECT_EQ(parallel_sum(100000), 100000L * 99999 / 2);
    }
  }
  EXPECT_EQ(parallel_sum(1000), 1000L * 999 / 2);
}

}  // namespace
}  // namespace motionopt
