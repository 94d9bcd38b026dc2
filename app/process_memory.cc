// Backs the start of stewart-run's heap with transparent huge pages.
//
// The first write to each 4 KiB page of fresh memory is a page fault. Under
// the shadow paging of a virtual machine one costs several microseconds:
// a short run (a 1 ms spec, a sweep point) touches a few hundred pages of
// heap, HDF5's metadata cache alone zero-fills 516 KiB, and those faults
// cost more than the run's instructions (doc/benchmarks.md, "The fixed
// cost of a run"). Where the kernel gives huge pages to memory that asks
// for them (/sys/kernel/mm/transparent_hugepage/enabled is "always" or
// "madvise"), the first touch of each 2 MiB is one fault instead of 512.
//
// Before any other static initialiser runs, the heap is made to start on a
// 2 MiB boundary, grown by kReserve and marked MADV_HUGEPAGE, then handed
// back to malloc, which keeps it (no trimming below kReserve); blocks up to
// kLargestFromHeap come from this heap instead of a fresh mapping each, so
// that a freed and reallocated large buffer does not fault again. Beyond
// kReserve the heap grows as usual, in small pages. Where any step does not
// hold (no huge pages, another allocator, the break not movable), the
// process runs as it would have without it; the numbers never depend on
// it. Under the sanitizers, whose allocators replace malloc, it is off.
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "sanitizers.h"

namespace {

constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;
constexpr std::uintptr_t kPage = 4096;
// Covers the whole heap of a short run and the first points of a sweep; a
// huge page costs memory only once something in it is touched.
constexpr std::size_t kReserve = std::size_t{16} << 20;
// glibc's ceiling for M_MMAP_THRESHOLD on 64-bit (half its heap size).
constexpr int kLargestFromHeap = 32 << 20;

[[gnu::constructor(101)]] void BackHeapWithHugePages() {
#ifndef STEWART_SANITIZED
  void* const start = sbrk(0);
  if (start == reinterpret_cast<void*>(-1)) return;
  const auto brk = reinterpret_cast<std::uintptr_t>(start);
  // The boundary at which the huge pages start; malloc's header of the
  // block below is written in the small page just before it, so that no
  // small page is ever mapped inside the huge-page range.
  std::uintptr_t boundary = (brk + kHugePage - 1) & ~(kHugePage - 1);
  if (boundary - brk < kPage) boundary += kHugePage;
  if (sbrk(static_cast<std::intptr_t>(boundary - kPage - brk)) == reinterpret_cast<void*>(-1)) {
    return;
  }
  if (mallopt(M_MMAP_THRESHOLD, kLargestFromHeap) == 0 ||
      mallopt(M_TRIM_THRESHOLD, static_cast<int>(2 * kReserve)) == 0) {
    return;
  }
  void* const block = std::malloc(kReserve);
  if (block == nullptr) return;
  const auto first = reinterpret_cast<std::uintptr_t>(block);
  const auto end = reinterpret_cast<std::uintptr_t>(sbrk(0)) & ~(kHugePage - 1);
  // Only when the block is the heap's new top, just below the boundary.
  if (first > boundary - kPage && first < boundary && end > boundary) {
    madvise(reinterpret_cast<void*>(boundary), end - boundary, MADV_HUGEPAGE);
  }
  std::free(block);
#endif
}

}  // namespace
