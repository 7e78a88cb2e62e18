/// \file huge_page_allocation.cpp
/// \brief The apps' large allocations on transparent huge pages.
///
/// Linked into the executables only (the library leaves the choice of allocator to its
/// users). Why: every page a process touches for the first time costs a page fault, and on
/// the machines this was measured on a fault of a 4 KiB page costs ~11 us (0.7 s to first
/// write 256 MB; 0.02-0.04 s with 2 MiB pages), and a 1M-point run touches ~1 GB: with this
/// file it takes 0.88 of the time (docs/SPEED.md). Every block still comes from malloc, with
/// its size and place; the whole 2 MiB pages inside a block of 4 MiB or more are advised
/// (MADV_HUGEPAGE), which Linux honours where its setting is `madvise` or `always` (with
/// `never` nothing changes). So the peak memory stays what it was.
///
/// Only the throwing single-object `operator new` is replaced: libstdc++'s array and
/// nothrow forms call it, and its `operator delete` forms call std::free.

#include <cstdint>
#include <cstdlib>
#include <new>
#include <sys/mman.h>

namespace {

constexpr std::size_t kHugePage = std::size_t(2) << 20;

void*
allocate(std::size_t size)
{
  void* p = std::malloc(size > 0 ? size : 1);
  if (p && size >= 2 * kHugePage) {
    // The whole huge pages inside the block (malloc's own start and size, so that nothing
    // is allocated that would not be otherwise).
    const std::uintptr_t begin = reinterpret_cast<std::uintptr_t>(p);
    const std::uintptr_t first = (begin + kHugePage - 1) / kHugePage * kHugePage;
    const std::uintptr_t last = (begin + size) / kHugePage * kHugePage;
    if (last > first) // advice: if refused, the range keeps small pages
      madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
  }
  return p;
}

} // namespace

void*
operator new(std::size_t size)
{
  for (;;) {
    if (void* p = allocate(size))
      return p;
    std::new_handler handler = std::get_new_handler();
    if (!handler)
      throw std::bad_alloc();
    handler();
  }
}
