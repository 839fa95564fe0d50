#include "experiments/app/huge_page_heap.h"

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>

namespace motionopt {

std::string reserve_huge_page_heap(std::size_t bytes) {
  // glibc's largest mmap threshold on 64-bit systems.
  constexpr int kLargestHeapBlock = 32 << 20;
  constexpr std::uintptr_t kHugePage = 2u << 20;
  constexpr std::size_t kChunkHeader = 16;  // glibc's per-block header on 64-bit systems
  if (bytes < 2 * kHugePage) return "reserve of " + std::to_string(bytes) + " bytes is too small";
  if (bytes > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    return "reserve of " + std::to_string(bytes) + " bytes is too large (mallopt takes an int)";
  if (mallopt(M_MMAP_THRESHOLD, kLargestHeapBlock) == 0) return "mallopt(M_MMAP_THRESHOLD) refused";
  // Never give the top of the heap back: the reserve is the point.
  if (mallopt(M_TRIM_THRESHOLD, static_cast<int>(1u << 30)) == 0)
    return "mallopt(M_TRIM_THRESHOLD) refused";
  // The next growth of the heap takes the whole reserve at once; later growths are normal.
  if (mallopt(M_TOP_PAD, static_cast<int>(bytes)) == 0) return "mallopt(M_TOP_PAD) refused";
  // A block larger than the free top of the heap makes it grow (by the block and the pad).
  const std::size_t probe_size = mallinfo2().keepcost + (1u << 20);
  void* probe = std::malloc(probe_size);
  mallopt(M_TOP_PAD, 128 << 10);  // glibc's default
  if (probe == nullptr) return "malloc of " + std::to_string(probe_size) + " bytes failed";
  // glibc wrote the free top's header just past the probe. A 2 MiB range with one small page
  // already in it never gets a huge page, so the advised range starts above that header.
  const auto probe_at = reinterpret_cast<std::uintptr_t>(probe);
  const auto from = (probe_at + probe_size + kChunkHeader + kHugePage - 1) & ~(kHugePage - 1);
  const auto to = reinterpret_cast<std::uintptr_t>(sbrk(0)) & ~(kHugePage - 1);
  std::free(probe);
  if (to < from + bytes / 2) return "the heap did not grow by the reserve";
  if (madvise(reinterpret_cast<void*>(from), to - from, MADV_HUGEPAGE) != 0)
    return std::string("madvise(MADV_HUGEPAGE): ") + std::strerror(errno);
  // The heap hands out its lowest free address first, so without this the next megabytes
  // would come from the small pages below `from`: one fault per 4 KiB (about 200 in a
  // 15-frame run). The filler takes that gap and is never touched past its header, so it
  // costs address space, not memory. Kept reachable (no leak report) and never freed.
  static void* below_huge_pages = nullptr;
  const std::size_t gap = from - probe_at;
  if (below_huge_pages == nullptr && gap > 2 * kChunkHeader) {
    // A chunk of gap bytes from the free top, which starts at the probe's chunk: the block
    // after it begins at `from` and the top's new header lies just below it.
    void* filler = std::malloc(gap - kChunkHeader);
    if (filler == probe)
      below_huge_pages = filler;
    else
      std::free(filler);  // served from elsewhere: the reserve works, only less well
  }
  return {};
}

}  // namespace motionopt
