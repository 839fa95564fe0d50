// An evaluation allocates nothing once its workspace is sized: the global operator new of
// this test binary counts calls while a counter is armed.
#include <tbb/global_control.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "geometry/heightfield_sdf.h"
#include "optim/motion_problem.h"
#include "optim_test_support.h"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
// Once these are inlined, GCC takes their free() for a mismatch with the operator new it
// sees at the call site; here new and delete are malloc and free by design.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace motionopt {
namespace {

long allocations_during(const std::function<void()>& work) {
  g_allocations = 0;
  g_counting = true;
  work();
  g_counting = false;
  return g_allocations.load();
}

TEST(MotionProblemAllocations, NoneAfterTheFirstEvaluation) {
  for (int threads : {1, 2}) {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    const testing::ParcCase c = testing::load_parc_case("teaser");
    const HeightfieldSignedDistance sdf(c.heightfield);
    MotionProblem problem(c.model, c.input, c.body_points, &sdf, c.constraints, c.weights);
    MotionParams gradient;
    for (int warm = 0; warm < 3; ++warm) {
      problem.evaluate(testing::perturbed(problem.source().params, 0.01, warm), &gradient);
    }
    const MotionParams p = testing::perturbed(problem.source().params, 0.01, 7);
    const long n = allocations_during([&] {
      for (int k = 0; k < 5; ++k) ASSERT_TRUE(problem.evaluate(p, &gradient).ok());
    });
    EXPECT_EQ(n, 0) << threads << " threads: " << n << " allocations in 5 evaluations";
  }
}

}  // namespace
}  // namespace motionopt
