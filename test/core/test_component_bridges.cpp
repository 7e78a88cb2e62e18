// Tests of the bridges between components (core/component_bridges.h) against brute force.
#include <pcl_hierarchical_seg/core/component_bridges.h>

#include <gtest/gtest.h>

#include <random>

TEST(ComponentBridges, IsTheMinimumSpanningTreeOfTheComponents)
{
  std::mt19937_64 rng(95);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 5; ++trial) {
    // Blobs of points around random centres: one component per blob.
    const std::size_t blobs = 2 + trial * 2;
    std::vector<Eigen::Vector3d> pts;
    std::vector<hps::PointIndex> comp;
    for (std::size_t b = 0; b < blobs; ++b) {
      const Eigen::Vector3d c(10 * u(rng), 10 * u(rng), 10 * u(rng));
      for (int i = 0; i < 30; ++i) {
        pts.push_back(c + Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.3);
        comp.push_back(static_cast<hps::PointIndex>(b));
      }
    }
    const auto bridges = hps::componentBridges(pts, comp, blobs);
    ASSERT_EQ(bridges.size(), blobs - 1);
    // Prim's algorithm on the closest-pair distances between blobs: the same total length.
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
      for (std::size_t b = 0; b < blobs; ++b)
        if (!in[b] && (best == blobs || key[b] < key[best]))
          best = b;
      in[best] = true;
      prim += key[best];
      for (std::size_t b = 0; b < blobs; ++b)
        key[b] = std::min(key[b], d[best][b]);
    }
    double total = 0;
    for (const auto& [i, j] : bridges) {
      EXPECT_NE(comp[i], comp[j]);
      EXPECT_LT(i, j);
      total += (pts[i] - pts[j]).norm();
    }
    EXPECT_NEAR(total, prim, 1e-9);
  }
}

TEST(ComponentBridges, NothingToBridgeInOneComponent)
{
  const std::vector<Eigen::Vector3d> pts = { Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones() };
  EXPECT_TRUE(hps::componentBridges(pts, { 0, 0 }, 1).empty());
  EXPECT_THROW(hps::componentBridges(pts, { 0 }, 1), std::invalid_argument);
}
