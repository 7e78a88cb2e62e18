#include <pcl_hierarchical_seg/signed_principal_curvatures.h>

#include <pcl/features/principal_curvatures.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

namespace {

using Estimation = pcl::SignedPrincipalCurvaturesEstimation<pcl::PointXYZ, pcl::Normal>;

/// The sphere of radius r around c, uniform in area, with outward (or inward) unit normals.
void
sphere(double r, const Eigen::Vector3d& c, int n, bool inward, unsigned seed,
       pcl::PointCloud<pcl::PointXYZ>& points, pcl::PointCloud<pcl::Normal>& normals)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, 1);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d d = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    const Eigen::Vector3d p = c + r * d;
    const Eigen::Vector3d nrm = inward ? Eigen::Vector3d(-d) : d;
    points.push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                   static_cast<float>(p.z())));
    normals.push_back(pcl::Normal(static_cast<float>(nrm.x()), static_cast<float>(nrm.y()),
                                  static_cast<float>(nrm.z())));
  }
}

struct Range
{
  double mean = 0, worst = 0; ///< mean value, and the largest |value - expected|
};

Range
measure(const pcl::PointCloud<pcl::PrincipalCurvatures>& out, double expected, bool pc1)
{
  Range r;
  for (const auto& c : out) {
    const double v = pc1 ? c.pc1 : c.pc2;
    r.mean += v / static_cast<double>(out.size());
    r.worst = std::max(r.worst, std::abs(v - expected));
  }
  return r;
}

} // namespace

TEST(SignedPrincipalCurvatures, SphereIsOneOverRWherePclIsScaleFree)
{
  std::vector<double> pcl_means;
  for (double r : { 0.05, 1.0, 20.0 }) {
    auto points = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    auto normals = pcl::make_shared<pcl::PointCloud<pcl::Normal>>();
    sphere(r, Eigen::Vector3d(0.3, -0.2, 0.1) * r, 3000, false, 1, *points, *normals);

    Estimation ours(2);
    ours.setInputCloud(points);
    ours.setInputNormals(normals);
    ours.setKSearch(21);
    pcl::PointCloud<pcl::PrincipalCurvatures> out;
    ours.compute(out);
    ASSERT_EQ(out.size(), points->size());
    EXPECT_TRUE(out.is_dense);
    const Range k2 = measure(out, 1 / r, true), k1 = measure(out, 1 / r, false);

    pcl::PrincipalCurvaturesEstimation<pcl::PointXYZ, pcl::Normal> theirs;
    theirs.setInputCloud(points);
    theirs.setInputNormals(normals);
    theirs.setKSearch(21);
    pcl::PointCloud<pcl::PrincipalCurvatures> pcl_out;
    theirs.compute(pcl_out);
    const Range p1 = measure(pcl_out, 0, true);

    std::printf("[sphere R %g] ours pc1 mean %.5g pc2 mean %.5g (1/R = %.5g, worst |error| * R "
                "%.2g); PCL's pc1 mean %.5g\n",
                r, k2.mean, k1.mean, 1 / r, std::max(k1.worst, k2.worst) * r, p1.mean);
    EXPECT_LT(std::max(k1.worst, k2.worst) * r, 1e-3);
    EXPECT_GT(p1.mean, 0.0);
    pcl_means.push_back(p1.mean);
  }
  // Same sampling relative to R, so PCL's value does not change with R (scale-free): over a
  // 400x range of R it stays within a few percent, where a curvature would change 400x.
  const auto [lo, hi] = std::minmax_element(pcl_means.begin(), pcl_means.end());
  EXPECT_LT(*hi / *lo, 1.1);
}

TEST(SignedPrincipalCurvatures, InwardNormalsGiveNegativeCurvatureAndRadiusSearchWorks)
{
  auto points = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  auto normals = pcl::make_shared<pcl::PointCloud<pcl::Normal>>();
  const double r = 2.0;
  sphere(r, Eigen::Vector3d::Zero(), 4000, true, 2, *points, *normals);
  Estimation est;
  est.setInputCloud(points);
  est.setInputNormals(normals);
  est.setRadiusSearch(0.3 * r);
  est.setSearchMethod(pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  pcl::PointCloud<pcl::PrincipalCurvatures> out;
  est.compute(out);
  EXPECT_LT(measure(out, -1 / r, true).worst * r, 1e-3);
  EXPECT_LT(measure(out, -1 / r, false).worst * r, 1e-3);
}

TEST(SignedPrincipalCurvatures, IndicesSurfaceThreadsAndNaN)
{
  auto points = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  auto normals = pcl::make_shared<pcl::PointCloud<pcl::Normal>>();
  sphere(1.0, Eigen::Vector3d::Zero(), 3000, false, 3, *points, *normals);
  (*points)[7].x = std::numeric_limits<float>::quiet_NaN();
  const auto indices = pcl::make_shared<pcl::Indices>(pcl::Indices{ 7, 8, 100, 2000 });

  pcl::PointCloud<pcl::PrincipalCurvatures> one, two;
  for (unsigned threads : { 1u, 2u }) {
    Estimation est(threads);
    est.setInputCloud(points);
    est.setInputNormals(normals);
    est.setIndices(indices);
    est.setKSearch(20);
    est.compute(threads == 1 ? one : two);
  }
  ASSERT_EQ(one.size(), 4u);
  EXPECT_FALSE(one.is_dense);
  EXPECT_TRUE(std::isnan(one[0].pc1));
  for (std::size_t i = 1; i < 4; ++i) {
    EXPECT_NEAR(one[i].pc1, 1.0, 1e-3);
    EXPECT_EQ(one[i].pc1, two[i].pc1);
    EXPECT_EQ(one[i].pc2, two[i].pc2);
  }

  // A separate search surface: the queries are new points on the sphere; their normals come
  // from their nearest surface neighbours.
  auto queries = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  pcl::PointCloud<pcl::Normal> unused;
  sphere(1.0, Eigen::Vector3d::Zero(), 50, false, 4, *queries, unused);
  (*points)[7].x = 1; // make the surface finite again (its normal stays the old one)
  (*points)[7].y = (*points)[7].z = 0;
  (*normals)[7] = pcl::Normal(1, 0, 0);
  Estimation est;
  est.setInputCloud(queries);
  est.setSearchSurface(points);
  est.setInputNormals(normals);
  est.setKSearch(20);
  pcl::PointCloud<pcl::PrincipalCurvatures> out;
  est.compute(out);
  ASSERT_EQ(out.size(), 50u);
  // The nearest neighbour's normal is a few degrees off; the tilt correction absorbs it.
  EXPECT_LT(measure(out, 1.0, true).worst, 0.02);
  EXPECT_LT(measure(out, 1.0, false).worst, 0.02);
}

TEST(SignedPrincipalCurvatures, PointNormalCloudsAndMisuse)
{
  // A cylinder of radius 0.5 around z: pc1 = 2 along the circle, pc2 = 0 along the axis.
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointNormal>>();
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0, 1);
  for (int i = 0; i < 4000; ++i) {
    const float phi = 6.2831853f * u(rng), z = 2 * u(rng);
    pcl::PointNormal p;
    p.x = 0.5f * std::cos(phi);
    p.y = 0.5f * std::sin(phi);
    p.z = z;
    p.normal_x = std::cos(phi);
    p.normal_y = std::sin(phi);
    p.normal_z = 0;
    cloud->push_back(p);
  }
  pcl::Indices middle;
  for (std::size_t i = 0; i < cloud->size(); ++i)
    if ((*cloud)[i].z > 0.3f && (*cloud)[i].z < 1.7f)
      middle.push_back(static_cast<int>(i));
  pcl::SignedPrincipalCurvaturesEstimation<pcl::PointNormal, pcl::PointNormal> est(0);
  est.setInputCloud(cloud);
  est.setInputNormals(cloud);
  est.setIndices(pcl::make_shared<pcl::Indices>(middle));
  est.setKSearch(20);
  pcl::PointCloud<pcl::PrincipalCurvatures> out;
  est.compute(out);
  ASSERT_EQ(out.size(), middle.size());
  EXPECT_LT(measure(out, 2.0, true).worst, 0.02);
  EXPECT_LT(measure(out, 0.0, false).worst, 0.02);
  double axis = 0;
  for (const auto& c : out)
    axis = std::max(axis, static_cast<double>(std::abs(c.principal_curvature_z)));
  EXPECT_LT(axis, 0.05); // the direction of pc1 is around the axis, not along it

  // Misuse: neither k nor a radius; both. PCL's compute() reports it and returns nothing.
  pcl::SignedPrincipalCurvaturesEstimation<pcl::PointNormal, pcl::PointNormal> bad;
  bad.setInputCloud(cloud);
  bad.setInputNormals(cloud);
  bad.compute(out);
  EXPECT_TRUE(out.empty());
  bad.setKSearch(10);
  bad.setRadiusSearch(0.1);
  bad.compute(out);
  EXPECT_TRUE(out.empty());
}
