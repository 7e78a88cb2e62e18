#include <pcl_hierarchical_seg/core/normal_estimation.h>
#include <pcl_hierarchical_seg/neighbour_search.h>

#include <pcl/features/normal_3d.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace {

/// A random cloud with every 17th point NaN and every 11th a duplicate of the previous one.
template <typename PointT>
pcl::PointCloud<PointT>
randomCloud(std::size_t n, unsigned seed, pcl::Indices& finite)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1, 1);
  pcl::PointCloud<PointT> cloud;
  PointT last;
  for (std::size_t i = 0; i < n; ++i) {
    PointT p;
    p.x = u(rng);
    p.y = u(rng);
    p.z = u(rng);
    if (i % 11 == 10)
      p = last;
    last = p;
    if (i % 17 == 16)
      p.x = std::numeric_limits<float>::quiet_NaN();
    else
      finite.push_back(static_cast<int>(i));
    cloud.push_back(p);
  }
  return cloud;
}

/// The positions of the indexed points, in double: the oracle's input.
template <typename PointT>
std::vector<Eigen::Vector3d>
positionsOf(const pcl::PointCloud<PointT>& cloud, const pcl::Indices& indices)
{
  std::vector<Eigen::Vector3d> p;
  for (const auto i : indices)
    p.emplace_back(cloud[i].x, cloud[i].y, cloud[i].z);
  return p;
}

} // namespace

TEST(NeighbourSearch, MatchesBruteForceOracleOnRandomClouds)
{
  for (unsigned seed = 1; seed <= 3; ++seed) {
    pcl::Indices finite;
    const auto cloud = randomCloud<pcl::PointXYZ>(300 * seed, seed, finite);
    const hps::KnnTable oracle = hps::bruteForceKnnTable(positionsOf(cloud, finite), 25);
    for (int threads : { 1, 2 })
      EXPECT_TRUE(hps::computeKnnTable(cloud, finite, 25, nullptr, threads) == oracle);
  }
}

TEST(NeighbourSearch, GridTiesMatchTheOracle)
{
  // A float grid: many exactly equal distances, so the tie-break decides the table, and rows
  // whose k-th place ties are searched again alone. 1,152 points: the queries run in blocks
  // of 512 (impl/neighbour_search.hpp), the last one partial.
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (int x = 0; x < 12; ++x)
    for (int y = 0; y < 12; ++y)
      for (int z = 0; z < 8; ++z)
        cloud.push_back(pcl::PointXYZ(0.1f * x, 0.1f * y, 0.1f * z));
  pcl::Indices all(cloud.size());
  for (std::size_t i = 0; i < all.size(); ++i)
    all[i] = static_cast<int>(i);
  for (std::size_t k : { 4, 10, 20 })
    EXPECT_TRUE(hps::computeKnnTable(cloud, all, k) ==
                hps::bruteForceKnnTable(positionsOf(cloud, all), k));
}

TEST(NeighbourSearch, UserSearchAndOtherPointTypes)
{
  pcl::Indices finite;
  // 1,300 points: several blocks of queries, the last one partial.
  auto cloud = randomCloud<pcl::PointXYZRGBNormal>(1300, 9, finite).makeShared();
  const hps::KnnTable oracle = hps::bruteForceKnnTable(positionsOf(*cloud, finite), 12);
  // A KdTree over the whole cloud (NaNs skipped by FLANN's adaptor): same table.
  pcl::search::KdTree<pcl::PointXYZRGBNormal>::Ptr tree(
      new pcl::search::KdTree<pcl::PointXYZRGBNormal>);
  tree->setInputCloud(cloud);
  EXPECT_TRUE(hps::computeKnnTable<pcl::PointXYZRGBNormal>(*cloud, finite, 12, tree) == oracle);
  // A subset of the rows: the search holds more points than the table; they are skipped.
  const pcl::Indices half(finite.begin(), finite.begin() + 200);
  EXPECT_TRUE(hps::computeKnnTable<pcl::PointXYZRGBNormal>(*cloud, half, 12, tree) ==
              hps::bruteForceKnnTable(positionsOf(*cloud, half), 12));
  // A search bound to a copy of the cloud is refused.
  const auto copy = cloud->makeShared();
  pcl::search::KdTree<pcl::PointXYZRGBNormal>::Ptr other(
      new pcl::search::KdTree<pcl::PointXYZRGBNormal>);
  other->setInputCloud(copy);
  EXPECT_THROW(hps::computeKnnTable<pcl::PointXYZRGBNormal>(*cloud, finite, 12, other),
               std::invalid_argument);
  // A search that holds only some of the indexed points cannot fill the table.
  pcl::search::KdTree<pcl::PointXYZRGBNormal>::Ptr partial(
      new pcl::search::KdTree<pcl::PointXYZRGBNormal>);
  partial->setInputCloud(cloud, pcl::IndicesConstPtr(new pcl::Indices(half)));
  EXPECT_THROW(hps::computeKnnTable<pcl::PointXYZRGBNormal>(*cloud, finite, 300, partial),
               std::invalid_argument);

  pcl::Indices f2, f3, f4;
  const auto xyzi = randomCloud<pcl::PointXYZI>(200, 2, f2);
  const auto rgb = randomCloud<pcl::PointXYZRGB>(200, 2, f3);
  const auto pn = randomCloud<pcl::PointNormal>(200, 2, f4);
  const hps::KnnTable t = hps::computeKnnTable(xyzi, f2, 8);
  EXPECT_TRUE(hps::computeKnnTable(rgb, f3, 8) == t);
  EXPECT_TRUE(hps::computeKnnTable(pn, f4, 8) == t);
}

TEST(NeighbourSearch, TinyCloudsAndBadInput)
{
  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.push_back(pcl::PointXYZ(0, 0, 0));
  cloud.push_back(pcl::PointXYZ(1, 0, 0));
  cloud.push_back(pcl::PointXYZ(std::numeric_limits<float>::quiet_NaN(), 0, 0));
  const hps::KnnTable t = hps::computeKnnTable(cloud, { 0, 1 }, 10);
  EXPECT_EQ(t.k, 1u);
  EXPECT_EQ(t.row(0)[0], 1u);
  EXPECT_EQ(t.row(1)[0], 0u);
  EXPECT_EQ(hps::computeKnnTable(cloud, { 1 }, 10).k, 0u);
  EXPECT_THROW(hps::computeKnnTable(cloud, {}, 10), std::invalid_argument);
  EXPECT_THROW(hps::computeKnnTable(cloud, { 0, 1 }, 0), std::invalid_argument);
  EXPECT_THROW(hps::computeKnnTable(cloud, { 0, 2 }, 1), std::invalid_argument); // NaN
  EXPECT_THROW(hps::computeKnnTable(cloud, { 0, 3 }, 1), std::invalid_argument); // range
  EXPECT_THROW(hps::computeKnnTable(cloud, { 0, 0 }, 1), std::invalid_argument); // repeated
}

TEST(NeighbourSearch, UniformNormalsEqualPclComputePointNormal)
{
  // docs/GEOMETRY.md: on the same neighbourhood (the point and its k table neighbours), the
  // core's Uniform PCA is PCL's computePointNormal.
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::mt19937 rng(4);
  std::normal_distribution<float> g(0, 1);
  for (int i = 0; i < 1500; ++i) {
    Eigen::Vector3f d(g(rng), g(rng), g(rng));
    d.normalize();
    cloud.push_back(pcl::PointXYZ(d.x(), 0.5f * d.y(), 0.8f * d.z()));
  }
  pcl::Indices all(cloud.size());
  for (std::size_t i = 0; i < all.size(); ++i)
    all[i] = static_cast<int>(i);
  const std::size_t k = 20;
  const hps::KnnTable table = hps::computeKnnTable(cloud, all, k);
  hps::NormalEstimationParams params;
  params.k = k;
  params.weighting = hps::NormalWeighting::Uniform;
  const auto positions = positionsOf(cloud, all);
  const hps::NormalEstimate ours = hps::estimateNormals(positions, table, params);
  double worst = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    pcl::Indices nb = { static_cast<int>(i) };
    for (std::size_t c = 0; c < k; ++c)
      nb.push_back(static_cast<int>(table.row(i)[c]));
    Eigen::Vector4f plane;
    float curvature = 0;
    ASSERT_TRUE(pcl::computePointNormal(cloud, nb, plane, curvature));
    worst = std::max(worst, 1 - std::abs(plane.head<3>().cast<double>().dot(ours.normals[i])));
  }
  EXPECT_LT(worst, 1e-4); // PCL accumulates in float
}
