#include <pcl_hierarchical_seg/core/neighbour_graph.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>

namespace {

std::vector<Eigen::Vector3d>
randomCloud(std::size_t n, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Eigen::Vector3d> p(n);
  for (auto& q : p)
    q = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return p;
}

/// A regular grid with a binary spacing (distances exactly equal in double: many real ties),
/// every 7th point duplicated.
std::vector<Eigen::Vector3d>
gridWithDuplicates(int side)
{
  std::vector<Eigen::Vector3d> p;
  for (int x = 0; x < side; ++x)
    for (int y = 0; y < side; ++y)
      for (int z = 0; z < 2; ++z) {
        p.emplace_back(0.125 * x, 0.125 * y, 0.125 * z);
        if (p.size() % 7 == 0)
          p.push_back(p.back());
      }
  return p;
}

} // namespace

TEST(NeighbourGraph, RTreeTableMatchesBruteForceOnRandomClouds)
{
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const std::size_t n = 50 + 173 * seed;
    const auto cloud = randomCloud(n, seed);
    const std::size_t k = 3 + 7 * seed;
    const hps::KnnTable oracle = hps::bruteForceKnnTable(cloud, k);
    hps::validateKnnTable(oracle);
    EXPECT_TRUE(hps::computeKnnTable(cloud, k, 1) == oracle);
    EXPECT_TRUE(hps::computeKnnTable(cloud, k, 2) == oracle);
  }
}

TEST(NeighbourGraph, TiesAndDuplicatesAreBrokenByIndex)
{
  const auto cloud = gridWithDuplicates(9);
  for (std::size_t k : { 1, 4, 10, 20 }) {
    const hps::KnnTable oracle = hps::bruteForceKnnTable(cloud, k);
    hps::validateKnnTable(oracle);
    EXPECT_TRUE(hps::computeKnnTable(cloud, k, 2) == oracle);
    // Independently of finishKnnRow: a point left out at the k-th distance has a larger index
    // than every kept point at that distance, and nothing left out is nearer.
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const hps::PointIndex* row = oracle.row(i);
      const double kth = (cloud[row[k - 1]] - cloud[i]).squaredNorm();
      const std::set<std::size_t> kept(row, row + k);
      std::size_t largest_kept_at_kth = 0;
      for (std::size_t c = 0; c < k; ++c)
        if ((cloud[row[c]] - cloud[i]).squaredNorm() == kth)
          largest_kept_at_kth = std::max<std::size_t>(largest_kept_at_kth, row[c]);
      for (std::size_t j = 0; j < cloud.size(); ++j) {
        if (j == i || kept.count(j))
          continue;
        const double d = (cloud[j] - cloud[i]).squaredNorm();
        EXPECT_GE(d, kth);
        if (d == kth) {
          EXPECT_GT(j, largest_kept_at_kth);
        }
      }
    }
  }
  // A duplicated point and its copy are each other's first neighbour, at distance 0.
  const hps::KnnTable t = hps::computeKnnTable(cloud, 4);
  EXPECT_EQ(t.row(6)[0], 7u);
  EXPECT_EQ(t.row(7)[0], 6u);
  EXPECT_EQ(t.sqDistanceRow(7)[0], 0.0f);
}

TEST(NeighbourGraph, ManyCoincidentPointsStillGiveKOtherPoints)
{
  std::vector<Eigen::Vector3d> cloud(30, Eigen::Vector3d(1, 2, 3));
  cloud.emplace_back(5, 5, 5);
  const hps::KnnTable t = hps::computeKnnTable(cloud, 10);
  hps::validateKnnTable(t);
  EXPECT_TRUE(t == hps::bruteForceKnnTable(cloud, 10));
  // Row 0: the next ten copies by index.
  for (std::size_t c = 0; c < 10; ++c)
    EXPECT_EQ(t.row(0)[c], c + 1);
}

TEST(NeighbourGraph, TinyCloudsClampKAndReportIt)
{
  const auto cloud = randomCloud(5, 3);
  const hps::KnnTable t = hps::computeKnnTable(cloud, 10);
  EXPECT_EQ(t.k, 4u);
  EXPECT_TRUE(t.isComplete());
  EXPECT_EQ(t.columnsFor(20), 4u);
  EXPECT_EQ(t.columnsFor(2), 2u);

  const hps::KnnTable one = hps::computeKnnTable({ Eigen::Vector3d::Zero() }, 10);
  EXPECT_EQ(one.k, 0u);
  EXPECT_EQ(one.size(), 1u);
  const hps::NeighbourGraph g = hps::symmetricKnnGraph(one, 10);
  EXPECT_EQ(g.size(), 1u);
  EXPECT_EQ(g.arcCount(), 0u);
  std::vector<hps::PointIndex> comp;
  EXPECT_EQ(hps::connectedComponents(g, comp), 1u);

  const hps::KnnTable big = hps::computeKnnTable(randomCloud(100, 1), 10);
  EXPECT_FALSE(big.isComplete());
  EXPECT_THROW(big.columnsFor(11), std::invalid_argument);
  EXPECT_THROW(big.columnsFor(0), std::invalid_argument);
}

TEST(NeighbourGraph, BadInputThrows)
{
  EXPECT_THROW(hps::computeKnnTable({}, 10), std::invalid_argument);
  EXPECT_THROW(hps::bruteForceKnnTable({}, 10), std::invalid_argument);
  EXPECT_THROW(hps::computeKnnTable(randomCloud(10, 1), 0), std::invalid_argument);
  auto cloud = randomCloud(10, 1);
  cloud[3].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(hps::computeKnnTable(cloud, 3), std::invalid_argument);
  EXPECT_THROW(hps::bruteForceKnnTable(cloud, 3), std::invalid_argument);

  hps::KnnTable broken = hps::bruteForceKnnTable(randomCloud(10, 1), 3);
  broken.neighbours[4] = 1; // row 1 lists itself
  EXPECT_THROW(hps::validateKnnTable(broken), std::invalid_argument);
}

TEST(NeighbourGraph, SymmetricGraphIsTheUnionOfBothDirections)
{
  const auto cloud = randomCloud(400, 11);
  const hps::KnnTable t = hps::computeKnnTable(cloud, 20);
  const std::size_t kg = 10;
  const hps::NeighbourGraph g = hps::symmetricKnnGraph(t, kg);
  ASSERT_EQ(g.size(), cloud.size());
  std::set<std::pair<std::size_t, std::size_t>> expected;
  for (std::size_t i = 0; i < t.size(); ++i)
    for (std::size_t c = 0; c < kg; ++c) {
      expected.emplace(i, t.row(i)[c]);
      expected.emplace(t.row(i)[c], i);
    }
  std::set<std::pair<std::size_t, std::size_t>> got;
  for (std::size_t i = 0; i < g.size(); ++i) {
    EXPECT_TRUE(std::is_sorted(g.begin(i), g.end(i)));
    EXPECT_EQ(std::adjacent_find(g.begin(i), g.end(i)), g.end(i));
    for (const hps::PointIndex* j = g.begin(i); j != g.end(i); ++j) {
      EXPECT_NE(*j, i);
      got.emplace(i, *j);
      EXPECT_EQ(g.targets[g.findArc(i, *j)], *j);
    }
  }
  EXPECT_EQ(got, expected);
  EXPECT_EQ(g.findArc(0, 0), g.arcCount());
}

TEST(NeighbourGraph, ComponentsOfSeparatedClusters)
{
  // Three clusters far apart; labels are numbered by the smallest index in each.
  std::vector<Eigen::Vector3d> cloud;
  const Eigen::Vector3d centres[3] = { { 100, 0, 0 }, { 0, 0, 0 }, { 0, 100, 0 } };
  const auto base = randomCloud(60, 5);
  for (std::size_t i = 0; i < base.size(); ++i)
    cloud.push_back(base[i] + centres[i % 3]);
  const hps::NeighbourGraph g = hps::symmetricKnnGraph(hps::computeKnnTable(cloud, 10), 10);
  std::vector<hps::PointIndex> comp;
  ASSERT_EQ(hps::connectedComponents(g, comp), 3u);
  for (std::size_t i = 0; i < cloud.size(); ++i)
    EXPECT_EQ(comp[i], i % 3);
}

TEST(NeighbourGraph, SpanningForestHasMinimumWeight)
{
  // Two components; compare the total weight with an O(N^2) Prim over each component.
  auto cloud = randomCloud(150, 8);
  for (std::size_t i = 0; i < 50; ++i)
    cloud[i] += Eigen::Vector3d(50, 0, 0);
  const hps::NeighbourGraph g = hps::symmetricKnnGraph(hps::computeKnnTable(cloud, 6), 6);
  std::vector<double> w(g.arcCount());
  for (std::size_t i = 0; i < g.size(); ++i)
    for (std::size_t a = g.offsets[i]; a < g.offsets[i + 1]; ++a)
      w[a] = (cloud[i] - cloud[g.targets[a]]).norm();
  const auto forest = hps::minimumSpanningForest(g, w);
  std::vector<hps::PointIndex> comp;
  const std::size_t count = hps::connectedComponents(g, comp);
  EXPECT_EQ(forest.size(), g.size() - count);
  double total = 0;
  for (const auto& e : forest) {
    EXPECT_LT(e.first, e.second);
    const std::size_t a = g.findArc(e.first, e.second);
    ASSERT_LT(a, g.arcCount());
    total += w[a];
  }
  // Prim oracle on the same graph.
  const double inf = std::numeric_limits<double>::infinity();
  double oracle = 0;
  std::vector<bool> in_tree(g.size(), false);
  std::vector<double> best(g.size(), inf);
  for (std::size_t root = 0; root < g.size(); ++root) {
    if (in_tree[root])
      continue;
    best[root] = 0;
    for (;;) {
      std::size_t u = g.size();
      for (std::size_t v = 0; v < g.size(); ++v)
        if (!in_tree[v] && best[v] < inf && (u == g.size() || best[v] < best[u]))
          u = v;
      if (u == g.size())
        break;
      in_tree[u] = true;
      oracle += best[u];
      for (std::size_t a = g.offsets[u]; a < g.offsets[u + 1]; ++a)
        best[g.targets[a]] = std::min(best[g.targets[a]], w[a]);
    }
  }
  EXPECT_NEAR(total, oracle, 1e-9);

  std::vector<double> short_w(w.begin(), w.end() - 1);
  EXPECT_THROW(hps::minimumSpanningForest(g, short_w), std::invalid_argument);
  w[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(hps::minimumSpanningForest(g, w), std::invalid_argument);
}
