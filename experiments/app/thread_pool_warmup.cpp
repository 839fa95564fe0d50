#include "experiments/app/thread_pool_warmup.h"

#include <tbb/parallel_for.h>

namespace motionopt {

ThreadPoolWarmup::ThreadPoolWarmup() {
  try {
    helper_ = std::thread([this] {
      try {
        tbb::parallel_for(0, 2, [](int) {});  // two items: a worker is asked for
      } catch (...) {
        // Only a head start: the job's own first loop starts TBB as it would have.
      }
      std::unique_lock<std::mutex> lock(mutex_);
      release_.wait(lock, [this] { return released_; });
    });
  } catch (...) {
    // No thread to spare: the job runs as it would have.
  }
}

ThreadPoolWarmup::~ThreadPoolWarmup() {
  if (!helper_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    released_ = true;
  }
  release_.notify_one();
  helper_.join();
}

}  // namespace motionopt
