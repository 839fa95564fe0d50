#include "experiments/app/huge_page_heap.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace motionopt {
namespace {

bool huge_pages_configurable() {
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes;
  return std::getline(in, modes) && modes.find("[never]") == std::string::npos;
}

// The rest of the line starting with `key` in the /proc/self/smaps entry of the mapping that
// holds `address`; empty when no mapping holds it.
std::string mapping_field(const void* address, const std::string& key) {
  const auto at = reinterpret_cast<std::uintptr_t>(address);
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    std::uintptr_t begin = 0, end = 0;
    char dash = 0;
    std::istringstream range(line);
    if (range >> std::hex >> begin >> dash >> end && dash == '-') {
      inside = begin <= at && at < end;
      continue;
    }
    if (inside && line.rfind(key, 0) == 0) return line.substr(key.size());
  }
  return {};
}

// The mapping's VmFlags ("hg": advised for huge pages), space-separated with one at the end.
std::string mapping_flags(const void* address) {
  const std::string flags = mapping_field(address, "VmFlags:");
  return flags.empty() ? flags : flags + " ";
}

// The kB of huge pages in the mapping; -1 when unknown.
long mapping_huge_kb(const void* address) {
  long kb = -1;
  return std::sscanf(mapping_field(address, "AnonHugePages:").c_str(), "%ld", &kb) == 1 ? kb : -1;
}

// Times the kernel could not give a huge page where one was due (/proc/vmstat).
long huge_page_fallbacks() {
  std::ifstream vmstat("/proc/vmstat");
  std::string key;
  long value = 0;
  while (vmstat >> key >> value)
    if (key == "thp_fault_fallback") return value;
  return 0;
}

TEST(HugePageHeap, LargeBlocksComeFromHugePageMemoryAfterTheReserve) {
  if (!huge_pages_configurable()) GTEST_SKIP() << "transparent huge pages are off here";
  // Before: glibc maps a large block on its own, without the advice.
  std::vector<double> before(1 << 20, 1.0);
  const std::string before_flags = mapping_flags(before.data());
  ASSERT_FALSE(before_flags.empty());
  EXPECT_EQ(before_flags.find(" hg "), std::string::npos) << before_flags;

  ASSERT_EQ(reserve_huge_page_heap(std::size_t{64} << 20), "");
  // The next block, even a middling one, comes from the advised range rather than from the
  // small pages below it, and its first touch brings a whole huge page.
  const long fallbacks = huge_page_fallbacks();
  std::vector<char> first(std::size_t{512} << 10, 'x');
  EXPECT_NE(mapping_flags(first.data()).find(" hg "), std::string::npos)
      << mapping_flags(first.data());
  if (huge_page_fallbacks() == fallbacks) {
    EXPECT_GE(mapping_huge_kb(first.data()), 2048);
  }
  std::vector<double> after(1 << 20, 2.0);  // 8 MiB
  const std::string after_flags = mapping_flags(after.data() + after.size() / 2);
  EXPECT_NE(after_flags.find(" hg "), std::string::npos) << after_flags;
  // Freed and allocated again: still from the reserve, and memory still works.
  after = std::vector<double>();
  std::vector<double> again(1 << 19, 3.0);
  EXPECT_NE(mapping_flags(again.data() + again.size() / 2).find(" hg "), std::string::npos);
  EXPECT_EQ(again.front() + again.back(), 6.0);
}

TEST(HugePageHeap, RefusesAReserveSmallerThanTwoHugePagesOrBeyondAnInt) {
  const std::string small = reserve_huge_page_heap(1 << 20);
  EXPECT_NE(small.find("too small"), std::string::npos) << small;
  const std::string large = reserve_huge_page_heap(std::size_t{3} << 30);
  EXPECT_NE(large.find("too large"), std::string::npos) << large;
}

}  // namespace
}  // namespace motionopt
