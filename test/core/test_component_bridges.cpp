// Tests of the bridges between components (core/component_bridges.h) against brute force.
#include <pcl_hierarchical_seg/core/component_bridges.h>

#include <gtest/gtest.h>

#include <random>

namespace {

/// Blobs of points around random centres, one component each, of the given sizes.
struct Blobs
{
  std::vector<Eigen::Vector3d> points;
  std::vector<hps::PointIndex> component;
};

Blobs
makeBlobs(const std::vector<int>& sizes, std::mt19937_64& rng)
{
  std::uniform_real_distribution<double> u(0, 1);
  Blobs b;
  for (std::size_t c = 0; c < sizes.size(); ++c) {
    const Eigen::Vector3d centre(10 * u(rng), 10 * u(rng), 10 * u(rng));
    for (int i = 0; i < sizes[c]; ++i) {
      b.points.push_back(centre + Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.3);
      b.component.push_back(static_cast<hps::PointIndex>(c));
    }
  }
  return b;
}

/// The bridges span the components with the least total length: Prim's algorithm on the
/// closest-pair distances between blobs, by brute force, gives the same total.
void
expectMinimumSpanningTree(const Blobs& b, std::size_t blobs)
{
  const auto bridges = hps::componentBridges(b.points, b.component, blobs);
  ASSERT_EQ(bridges.size(), blobs - 1);
  const auto& pts = b.points;
  const auto& comp = b.component;
  std::vector<std::vector<double>> d(blobs, std::vector<double>(blobs, 1e300));
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (std::size_t j = 0; j < pts.size(); ++j)
      if (comp[i] != comp[j])
        d[comp[i]][comp[j]] = std::min(d[comp[i]][comp[j]], (pts[i] - pts[j]).norm());
  std::vector<bool> in(blobs, false);
  std::vector<double> key(blobs, 1e300);
  key[0] = 0;
  double prim = 0;
  for (std::size_t step = 0; step < blobs; ++step) {
    std::size_t best = blobs;
    for (std::size_t c = 0; c < blobs; ++c)
      if (!in[c] && (best == blobs || key[c] < key[best]))
        best = c;
    in[best] = true;
    prim += key[best];
    for (std::size_t c = 0; c < blobs; ++c)
      key[c] = std::min(key[c], d[best][c]);
  }
  double total = 0;
  for (const auto& [i, j] : bridges) {
    EXPECT_NE(comp[i], comp[j]);
    EXPECT_LT(i, j);
    total += (pts[i] - pts[j]).norm();
  }
  EXPECT_NEAR(total, prim, 1e-9);
}

} // namespace

TEST(ComponentBridges, IsTheMinimumSpanningTreeOfTheComponents)
{
  std::mt19937_64 rng(95);
  for (int trial = 0; trial < 5; ++trial) {
    const std::size_t blobs = 2 + trial * 2;
    expectMinimumSpanningTree(makeBlobs(std::vector<int>(blobs, 30), rng), blobs);
  }
}

// Sets of more than 512 points are bridged from the outside (their own tree queried from
// every other point): large and small blobs together, in several rounds of merging.
TEST(ComponentBridges, LargeAndSmallComponentsTogether)
{
  std::mt19937_64 rng(96);
  for (int trial = 0; trial < 3; ++trial) {
    const std::vector<int> sizes = { 2000, 900, 30, 700, 40, 513, 512, 5, 1200 };
    expectMinimumSpanningTree(makeBlobs(sizes, rng), sizes.size());
  }
}

TEST(ComponentBridges, NothingToBridgeInOneComponent)
{
  const std::vector<Eigen::Vector3d> pts = { Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones() };
  EXPECT_TRUE(hps::componentBridges(pts, { 0, 0 }, 1).empty());
  EXPECT_THROW(hps::componentBridges(pts, { 0 }, 1), std::invalid_argument);
}
