#include <pcl_hierarchical_seg/core/splat_weights.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>

namespace {

double
mean(const std::vector<double>& v)
{
  double m = 0;
  for (double x : v)
    m += x / static_cast<double>(v.size());
  return m;
}

double
median(std::vector<double> v)
{
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

/// Appends n random points of the unit square [x0, x0 + 1] x [0, 1] of the plane z = 0.
void
addUnitSquare(std::vector<Eigen::Vector3d>& p, int n, double x0, std::mt19937_64& rng)
{
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < n; ++i)
    p.emplace_back(x0 + u(rng), u(rng), 0);
}

} // namespace

TEST(SplatWeights, DensityVaryingFourTimesBetweenHalves)
{
  // The rectangle [0, 2] x [0, 1] of the plane z = 0, the left half 4x denser.
  std::mt19937_64 rng(3);
  std::vector<Eigen::Vector3d> p;
  addUnitSquare(p, 8000, 0, rng);
  addUnitSquare(p, 2000, 1, rng);
  const std::size_t k = 20;
  const std::vector<double> w = hps::splatWeights(hps::computeKnnTable(p, k), k);
  EXPECT_NEAR(mean(w), 1.0, 1e-12);
  // Interiors of the halves, away from the seam and the border.
  std::vector<double> left, right;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p[i].y() < 0.2 || p[i].y() > 0.8)
      continue;
    if (p[i].x() > 0.2 && p[i].x() < 0.8)
      left.push_back(w[i]);
    if (p[i].x() > 1.2 && p[i].x() < 1.8)
      right.push_back(w[i]);
  }
  const double ratio = median(right) / median(left);
  // Both interiors have area 0.36: the weight sums, like areas, must agree.
  const double sum_left = mean(left) * static_cast<double>(left.size());
  const double sum_right = mean(right) * static_cast<double>(right.size());
  std::printf("[splat weights] median weight ratio sparse / dense %.3f (density ratio 4), "
              "weight sums per unit area %.1f vs %.1f\n",
              ratio, sum_left / 0.36, sum_right / 0.36);
  EXPECT_NEAR(ratio, 4.0, 0.4);
  EXPECT_NEAR(sum_right / sum_left, 1.0, 0.1);
}

TEST(SplatWeights, DuplicatesAreFlooredAndDegenerateCloudsGetOnes)
{
  std::mt19937_64 rng(4);
  std::vector<Eigen::Vector3d> p;
  addUnitSquare(p, 500, 0, rng);
  for (int i = 0; i < 12; ++i)
    p.push_back(p[0]); // 13 copies of point 0: its 10th neighbour is at distance 0
  const std::vector<double> w = hps::splatWeights(hps::computeKnnTable(p, 10), 10, 0.05);
  EXPECT_NEAR(mean(w), 1.0, 1e-12);
  EXPECT_GT(w[0], 0.0);
  EXPECT_NEAR(w[0], w[500], 1e-12);
  EXPECT_LT(w[0], 0.1);

  const std::vector<Eigen::Vector3d> same(10, Eigen::Vector3d(1, 2, 3));
  for (double x : hps::splatWeights(hps::computeKnnTable(same, 5), 5))
    EXPECT_EQ(x, 1.0);
  EXPECT_EQ(hps::splatWeights(hps::computeKnnTable({ Eigen::Vector3d::Zero() }, 5), 5),
            std::vector<double>(1, 1.0));
}

TEST(SplatWeights, BadInputThrows)
{
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 50; ++i)
    p.emplace_back(i, 0.5 * i * i, 0);
  const hps::KnnTable t = hps::computeKnnTable(p, 10);
  EXPECT_THROW(hps::splatWeights(t, 0), std::invalid_argument);
  EXPECT_THROW(hps::splatWeights(t, 11), std::invalid_argument);
  EXPECT_THROW(hps::splatWeights(t, 10, -0.1), std::invalid_argument);
  EXPECT_THROW(hps::splatWeights(t, 10, 2.0), std::invalid_argument);
}
