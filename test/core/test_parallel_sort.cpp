// sortInParallel (core/parallel_sort.h): with a strict total order the sorted sequence is
// unique, so every thread count must give std::sort's; and the spanning forest of the normal
// orientation, whose edges it sorts, must not depend on the threads.
#include <pcl_hierarchical_seg/core/neighbour_graph.h>
#include <pcl_hierarchical_seg/core/parallel_sort.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <tuple>
#include <utility>
#include <vector>

TEST(ParallelSort, EveryThreadCountGivesTheSortedSequence)
{
  // Many equal keys (the order's ties fall to the index), longer than the parallel threshold.
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> key(0, 999);
  std::vector<std::pair<int, std::uint32_t>> values(3 * hps::kParallelSortMinSize);
  for (std::size_t i = 0; i < values.size(); ++i)
    values[i] = { key(rng), static_cast<std::uint32_t>(i) };
  std::shuffle(values.begin(), values.end(), rng);
  std::vector<std::pair<int, std::uint32_t>> expected = values;
  std::sort(expected.begin(), expected.end());
  for (int threads : { 1, 2, 3 }) {
    std::vector<std::pair<int, std::uint32_t>> sorted = values;
    hps::sortInParallel(
        sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a < b; },
        threads);
    EXPECT_EQ(sorted, expected) << threads << " threads";
  }
}

TEST(ParallelSort, TheSpanningForestDoesNotDependOnTheThreads)
{
  // A 300 x 300 grid's 4-neighbour graph (179,400 edges), weights with many exact ties.
  constexpr std::size_t side = 300;
  hps::NeighbourGraph graph;
  graph.offsets.push_back(0);
  for (std::size_t i = 0; i < side; ++i)
    for (std::size_t j = 0; j < side; ++j) {
      for (auto [di, dj] : { std::pair<int, int>{ -1, 0 }, { 0, -1 }, { 0, 1 }, { 1, 0 } }) {
        const long a = long(i) + di, b = long(j) + dj;
        if (a >= 0 && b >= 0 && a < long(side) && b < long(side))
          graph.targets.push_back(static_cast<hps::PointIndex>(a * side + b));
      }
      graph.offsets.push_back(graph.targets.size());
    }
  std::vector<double> weights(graph.arcCount());
  for (std::size_t p = 0; p < graph.size(); ++p)
    for (std::size_t a = graph.offsets[p]; a < graph.offsets[p + 1]; ++a) {
      const std::size_t q = graph.targets[a];
      weights[a] = double((std::min(p, q) * 7 + std::max(p, q) * 13) % 5); // symmetric
    }
  const auto one = hps::minimumSpanningForest(graph, weights, 1);
  const auto two = hps::minimumSpanningForest(graph, weights, 2);
  EXPECT_EQ(one.size(), side * side - 1);
  EXPECT_EQ(one, two);
}
