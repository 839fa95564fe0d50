// Keeps every loop of a piece of work on the calling thread without touching TBB at all.
// A short clip's whole optimization takes a few milliseconds, and TBB's first parallel loop
// in a process costs 1 to 1.5 ms (it loads its allocator and starts its workers); a task
// arena of one thread would still pay it. Inside a SerialScope the loops below run in place.
// Every loop they replace splits independent items, so results are the same bits either way.
#pragma once

#include <tbb/parallel_for.h>

namespace motionopt {

class SerialScope {
 public:
  SerialScope() : was_active_(flag()) { flag() = true; }
  ~SerialScope() { flag() = was_active_; }
  SerialScope(const SerialScope&) = delete;
  SerialScope& operator=(const SerialScope&) = delete;

  // True on this thread while a SerialScope lives on it.
  static bool active() { return flag(); }

 private:
  static bool& flag() {
    thread_local bool active = false;
    return active;
  }
  bool was_active_;
};

// tbb::parallel_for(range, body[, partitioner]), or body(range) on this thread inside a
// SerialScope.
template <class Range, class Body, class... Partitioner>
void parallel_for_unless_serial(const Range& range, const Body& body,
                                Partitioner&&... partitioner) {
  if (SerialScope::active()) {
    body(range);
  } else {
    tbb::parallel_for(range, body, partitioner...);
  }
}

}  // namespace motionopt
