#pragma once
/// \file parallel_sort.h
/// \brief The sorts of a whole cloud's elements (a graph's edges, its points) on several
/// cores. Only for orders with no ties, so that the result does not depend on the threads.

#include <boost/sort/sort.hpp>

#include <algorithm>
#include <cstddef>
#include <iterator>
#include <omp.h>

namespace hps {

/// Ranges shorter than this are sorted on one thread: below it starting threads costs more
/// than it saves.
constexpr std::size_t kParallelSortMinSize = 1 << 16;

/// Sorts [first, last) by `less` with Boost.Sort's block_indirect_sort on `threads` threads
/// (<= 0: omp_get_max_threads()), or with std::sort when the range is short or one thread is
/// asked for. `less` must be a strict total order (no two elements equivalent): the sorted
/// sequence is then unique, and the same whichever sort made it.
template <class RandomIt, class Less>
void
sortInParallel(RandomIt first, RandomIt last, Less less, int threads = 0)
{
  const int n_threads = threads > 0 ? threads : omp_get_max_threads();
  if (n_threads > 1 &&
      static_cast<std::size_t>(std::distance(first, last)) >= kParallelSortMinSize)
    boost::sort::block_indirect_sort(first, last, less, static_cast<std::uint32_t>(n_threads));
  else
    std::sort(first, last, less);
}

} // namespace hps
