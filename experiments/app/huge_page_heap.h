// Fresh memory costs one page fault per 4 KiB page on first touch. On this project's
// virtual machines a fault costs about 10 us (measured), so faults were 8 of TEASER's 56 ms
// of optimization and about 40 of 254 frames' 200 ms. Backing the heap with transparent
// huge pages (2 MiB per fault) removes nearly all of them. For the command line only: a
// library must not change its host's allocator.
#pragma once

#include <cstddef>
#include <string>

namespace motionopt {

// Makes blocks up to 32 MiB come from the main heap (glibc otherwise maps each large block
// apart, faults it page by page and unmaps it on free), grows the heap by `bytes` of address
// space (committed only where touched) and asks the kernel to back that range with huge
// pages; the blocks that follow come from that range, not from the small pages below it;
// freed memory stays in the heap for reuse. Call once, at the start of main, before
// other threads exist. Returns an empty string, or why the heap was left as it was (memory
// then behaves as before: nothing else depends on it).
std::string reserve_huge_page_heap(std::size_t bytes);

}  // namespace motionopt
