// Tests of the sphere fit (core/sphere.h).
#include <pcl_hierarchical_seg/core/sphere.h>

#include "fit_checks.h"
#include "primitive_sampling.h"

using namespace hps_test;

TEST(SphereFit, RecoversPosedSpheresExactly)
{
  std::mt19937_64 rng(21);
  for (double radius : { 1e-3, 0.7, 300.0 }) {
    for (double cap : { kPi, 0.6, 0.2 }) { // whole sphere, cap, small cap
      const Pose pose = randomPose(rng, 5 * radius);
      const Sample s = sampleSphere(pose, radius, 0, cap, 300, rng);
      hps::Sphere sphere;
      ASSERT_EQ(hps::fitSphere(s.all(), sphere), hps::FitStatus::Ok);
      EXPECT_LT((sphere.center - pose.translation).norm(), 1e-7 * radius)
          << radius << " " << cap;
      EXPECT_NEAR(sphere.radius / radius, 1.0, 1e-7);
      EXPECT_LT(rmsResidual(sphere, s.all()), 1e-8 * radius);
    }
  }
}

TEST(SphereFit, NoisyResidualMatchesSigma)
{
  std::mt19937_64 rng(22);
  const double radius = 20.0, sigma = 0.005 * 2 * radius;
  const Pose pose = randomPose(rng, 100);
  Sample s = sampleSphere(pose, radius, 0, 1.2, 4000, rng);
  s.addNoise(sigma, rng);
  hps::Sphere sphere;
  ASSERT_EQ(hps::fitSphere(s.all(), sphere), hps::FitStatus::Ok);
  EXPECT_NEAR(rmsResidual(sphere, s.all()) / sigma, 1.0, 0.05);
  // Bound: centre and radius within 1% of the radius on a cap of +-69 degrees.
  EXPECT_LT((sphere.center - pose.translation).norm(), 0.01 * radius);
  EXPECT_NEAR(sphere.radius / radius, 1.0, 0.01);
}

TEST(SphereFit, ReportsDegenerateInput)
{
  hps::PointData d;
  hps::Sphere sphere;
  d.positions = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 } };
  EXPECT_EQ(hps::fitSphere(hps::PointSubset::all(d), sphere), hps::FitStatus::TooFewPoints);
  d.positions.clear();
  std::mt19937_64 rng(23);
  for (int i = 0; i < 50; ++i) // coplanar points on a circle: every sphere through it fits
    d.positions.emplace_back(std::cos(i * 0.3), std::sin(i * 0.3), 2.0);
  EXPECT_EQ(hps::fitSphere(hps::PointSubset::all(d), sphere), hps::FitStatus::Degenerate);
  d.positions.assign(10, Eigen::Vector3d(1, 1, 1));
  EXPECT_EQ(hps::fitSphere(hps::PointSubset::all(d), sphere), hps::FitStatus::Degenerate);
}
