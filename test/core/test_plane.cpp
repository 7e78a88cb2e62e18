// Tests of the plane fit (core/plane.h): exact recovery, noise, degenerate input, geometry.
#include <pcl_hierarchical_seg/core/plane.h>

#include "fit_checks.h"
#include "primitive_sampling.h"

using namespace hps_test;

TEST(PlaneFit, RecoversPosedPlanesExactly)
{
  std::mt19937_64 rng(11);
  for (double size : { 1e-3, 1.0, 250.0 }) {
    for (int trial = 0; trial < 5; ++trial) {
      const Pose pose = randomPose(rng, 10 * size);
      const Sample s = samplePlane(pose, size, 200, rng);
      hps::Plane plane;
      ASSERT_EQ(hps::fitPlane(s.all(), plane), hps::FitStatus::Ok);
      const Eigen::Vector3d n = pose.rotate(Eigen::Vector3d::UnitZ());
      EXPECT_LT(lineAngle(plane.normal, n), 1e-9) << "size " << size;
      EXPECT_GT(plane.normal.dot(n), 0) << "normal must agree with the point normals";
      EXPECT_LT(std::abs(plane.signedDistance(pose.translation)), 1e-9 * size);
      EXPECT_LT(rmsResidual(plane, s.all()), 1e-9 * size);
    }
  }
}

TEST(PlaneFit, NoisyResidualMatchesSigma)
{
  std::mt19937_64 rng(12);
  const double size = 10.0, sigma = 0.005 * size;
  const Pose pose = randomPose(rng, 50);
  Sample s = samplePlane(pose, size, 4000, rng);
  s.addNoise(sigma, rng);
  hps::Plane plane;
  ASSERT_EQ(hps::fitPlane(s.all(), plane), hps::FitStatus::Ok);
  EXPECT_NEAR(rmsResidual(plane, s.all()) / sigma, 1.0, 0.05);
  // Bound: the normal's error is ~ sigma / (spread * sqrt(N)) = 3e-4 rad; allow 10x.
  EXPECT_LT(lineAngle(plane.normal, pose.rotate(Eigen::Vector3d::UnitZ())), 3e-3);
}

TEST(PlaneFit, WeightsActLinearly)
{
  // Duplicating a point must equal weighting it by 2.
  std::mt19937_64 rng(13);
  Sample s = samplePlane(randomPose(rng, 1), 1.0, 50, rng);
  s.addNoise(0.01, rng);
  hps::PointData weighted = s.data, duplicated = s.data;
  weighted.weights.assign(weighted.size(), 1.0);
  for (int i = 0; i < 10; ++i) {
    weighted.weights[i] = 2.0;
    duplicated.positions.push_back(duplicated.positions[i]);
    duplicated.normals.push_back(duplicated.normals[i]);
  }
  hps::Plane a, b;
  ASSERT_EQ(hps::fitPlane(hps::PointSubset::all(weighted), a), hps::FitStatus::Ok);
  ASSERT_EQ(hps::fitPlane(hps::PointSubset::all(duplicated), b), hps::FitStatus::Ok);
  EXPECT_LT(lineAngle(a.normal, b.normal), 1e-12);
  EXPECT_NEAR(a.d, b.d, 1e-12);
}

TEST(PlaneFit, FitsOnlyTheIndexedSubset)
{
  std::mt19937_64 rng(14);
  Sample s = samplePlane(Pose(), 1.0, 100, rng);
  // Points 100.. lie on another plane; the subset [0, 100) must not see them.
  const Sample other = samplePlane(randomPose(rng, 1), 1.0, 100, rng);
  for (std::size_t i = 0; i < other.data.size(); ++i)
    s.add(other.data.positions[i], other.data.normals[i]);
  std::vector<hps::PointIndex> idx(100);
  for (hps::PointIndex i = 0; i < 100; ++i)
    idx[i] = i;
  hps::Plane plane;
  ASSERT_EQ(hps::fitPlane(s.all().withIndices(idx.data(), idx.size()), plane),
            hps::FitStatus::Ok);
  EXPECT_LT(lineAngle(plane.normal, Eigen::Vector3d::UnitZ()), 1e-12);
}

TEST(PlaneFit, ReportsDegenerateInput)
{
  hps::PointData d;
  hps::Plane plane;
  EXPECT_EQ(hps::fitPlane(hps::PointSubset::all(d), plane), hps::FitStatus::TooFewPoints);
  d.positions = { { 0, 0, 0 }, { 1, 0, 0 } };
  EXPECT_EQ(hps::fitPlane(hps::PointSubset::all(d), plane), hps::FitStatus::TooFewPoints);
  d.positions = { { 1, 2, 3 }, { 1, 2, 3 }, { 1, 2, 3 }, { 1, 2, 3 } };
  EXPECT_EQ(hps::fitPlane(hps::PointSubset::all(d), plane), hps::FitStatus::Degenerate);
  d.positions.clear();
  for (int i = 0; i < 10; ++i)
    d.positions.emplace_back(i, 2.0 * i, -1.0 * i); // collinear
  EXPECT_EQ(hps::fitPlane(hps::PointSubset::all(d), plane), hps::FitStatus::Degenerate);
  d.weights.assign(d.size(), 0.0);
  EXPECT_EQ(hps::fitPlane(hps::PointSubset::all(d), plane), hps::FitStatus::Degenerate);
}
