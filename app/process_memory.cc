// How stewart-run's memory is set up before any static initialiser runs.
//
// The first touch of a page that is not mapped yet is a page fault, and
// under the shadow paging of a virtual machine one costs several
// microseconds. A short run (a 1 ms spec, a sweep point) takes a few
// hundred of them: the program's code and read-only data, a page (or, for
// the program's code, 16 pages) at a time, and every fresh 4 KiB page of
// heap (HDF5's metadata cache alone zero-fills 516 KiB). Those faults cost
// more than the run's own instructions (doc/benchmarks.md, "The fixed cost
// of a run"), so:
//
// - Every read-only segment of the program and of its shared libraries (the
//   code, the constants) is mapped in one call each (MADV_POPULATE_READ,
//   Linux 5.14): its pages are in the page cache already, and mapping them
//   all costs less than the faults of the parts a run touches.
// - The heap is made to start on a 2 MiB boundary, grown by kReserve,
//   marked MADV_HUGEPAGE and handed back to malloc, which keeps it (no
//   trimming below kReserve); blocks up to kLargestFromHeap come from this
//   heap instead of a fresh mapping each, so that a freed and reallocated
//   large buffer does not fault again; and the worker threads allocate from
//   it too (one malloc arena), instead of each from an arena of its own in
//   small pages, which glibc hands back to the system and faults in again
//   point after point of a sweep. A run's samples allocate nothing (its
//   allocations are its set-up's and HDF5's, which runs under one lock
//   anyway), so the threads do not wait on the arena's lock. Where the
//   kernel gives huge pages to memory that asks for them
//   (/sys/kernel/mm/transparent_hugepage/enabled is "always" or
//   "madvise"), the first touch of each 2 MiB is then one fault instead of
//   512. Beyond kReserve the heap grows as usual.
//
// Where a step does not hold (an older kernel, no huge pages, another
// allocator, a break that cannot move), the process runs as it would have
// without it; the numbers never depend on it. Under the sanitizers, whose
// allocators replace malloc, none of it is done.
#include <link.h>
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "sanitizers.h"

#ifndef STEWART_SANITIZED
namespace {

constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;
constexpr std::uintptr_t kPage = 4096;
// Covers the whole heap of a short run and the first points of a sweep; a
// huge page costs memory only once something in it is touched.
constexpr std::size_t kReserve = std::size_t{16} << 20;
// glibc's ceiling for M_MMAP_THRESHOLD on 64-bit (half its heap size).
constexpr int kLargestFromHeap = 32 << 20;
// <sys/mman.h> of glibc 2.36 does not name it yet.
constexpr int kPopulateRead = 22;  // MADV_POPULATE_READ

// Maps the read-only loaded segments of one object (dl_iterate_phdr).
int MapReadOnlySegments(dl_phdr_info* object, std::size_t, void*) {
  for (int i = 0; i < object->dlpi_phnum; ++i) {
    const ElfW(Phdr)& segment = object->dlpi_phdr[i];
    if (segment.p_type != PT_LOAD || (segment.p_flags & PF_W) != 0) continue;
    const std::uintptr_t start = object->dlpi_addr + segment.p_vaddr;
    const std::uintptr_t first = start & ~(kPage - 1);
    madvise(reinterpret_cast<void*>(first), start + segment.p_memsz - first, kPopulateRead);
  }
  return 0;
}

void BackHeapWithHugePages() {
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
      mallopt(M_TRIM_THRESHOLD, static_cast<int>(2 * kReserve)) == 0 ||
      mallopt(M_ARENA_MAX, 1) == 0) {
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
}

[[gnu::constructor(101)]] void SetUpProcessMemory() {
  dl_iterate_phdr(MapReadOnlySegments, nullptr);
  BackHeapWithHugePages();
}

}  // namespace
#endif
