#include "kinematics/serial_scope.h"

#include <gtest/gtest.h>
#include <tbb/blocked_range.h>

#include <atomic>
#include <thread>

namespace motionopt {
namespace {

struct LoopRecord {
  std::atomic<int> calls{0};
  std::atomic<long> items{0};
  std::atomic<int> other_threads{0};
};

void run_loop(long n, LoopRecord& record) {
  const std::thread::id caller = std::this_thread::get_id();
  parallel_for_unless_serial(tbb::blocked_range<long>(0, n, 1),
                             [&](const tbb::blocked_range<long>& range) {
                               ++record.calls;
                               record.items += static_cast<long>(range.size());
                               if (std::this_thread::get_id() != caller) ++record.other_threads;
                             });
}

TEST(SerialScope, RunsTheWholeRangeInOneCallOnTheCallingThread) {
  LoopRecord record;
  {
    SerialScope serial;
    run_loop(100000, record);
  }
  EXPECT_EQ(record.calls, 1);
  EXPECT_EQ(record.items, 100000);
  EXPECT_EQ(record.other_threads, 0);
}

TEST(SerialScope, OutsideAScopeTbbSplitsTheRange) {
  LoopRecord record;
  run_loop(100000, record);
  EXPECT_GT(record.calls, 1);  // TBB cuts a range of grain 1 into pieces even on one thread
  EXPECT_EQ(record.items, 100000);
}

TEST(SerialScope, NestedScopesRestoreTheOuterStateAndStayOnTheirThread) {
  EXPECT_FALSE(SerialScope::active());
  {
    SerialScope outer;
    {
      SerialScope inner;
      EXPECT_TRUE(SerialScope::active());
    }
    EXPECT_TRUE(SerialScope::active());
    bool seen_elsewhere = true;
    std::thread([&] { seen_elsewhere = SerialScope::active(); }).join();
    EXPECT_FALSE(seen_elsewhere);
  }
  EXPECT_FALSE(SerialScope::active());
}

}  // namespace
}  // namespace motionopt
