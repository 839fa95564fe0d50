// TBB's first parallel loop in a process costs 1.1 to 1.5 ms on this project's VMs: it loads
// its allocator and IRML and creates its worker threads. A job that still has inputs to read
// can have a helper thread pay that meanwhile, on the other core. Measured on TEASER, the
// optimize phase at 1 iteration (medians of 15): 4.93 ms without, 2.99 with the helper started
// once the motion is read. A helper that exits at once saved 1.1 ms against 1.7 for one that
// waits: TBB then lets its workers go and has to make them again.
#pragma once

#include <condition_variable>
#include <mutex>
#include <thread>

namespace motionopt {

// Starts TBB on a helper thread, which then waits, keeping TBB's workers, until destroyed.
// Create it after any tbb::global_control of the job. Results do not depend on it.
class ThreadPoolWarmup {
 public:
  ThreadPoolWarmup();
  ~ThreadPoolWarmup();
  ThreadPoolWarmup(const ThreadPoolWarmup&) = delete;
  ThreadPoolWarmup& operator=(const ThreadPoolWarmup&) = delete;

 private:
  std::mutex mutex_;
  std::condition_variable release_;
  bool released_ = false;
  std::thread helper_;
};

}  // namespace motionopt
