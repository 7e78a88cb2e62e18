// Tests of the cylinder fit (core/cylinder.h).
#include <pcl_hierarchical_seg/core/cylinder.h>

#include "fit_checks.h"
#include "primitive_sampling.h"

using namespace hps_test;

TEST(CylinderFit, RecoversPosedCylindersExactly)
{
  std::mt19937_64 rng(31);
  for (double radius : { 2e-3, 1.0, 150.0 }) {
    for (double arc : { 2 * kPi, 1.5, 0.5 }) {
      const Pose pose = randomPose(rng, 5 * radius);
      const Sample s = sampleCylinder(pose, radius, 3 * radius, arc, 300, rng);
      hps::Cylinder c;
      ASSERT_EQ(hps::fitCylinder(s.all(), c), hps::FitStatus::Ok);
      const Eigen::Vector3d axis = pose.rotate(Eigen::Vector3d::UnitZ());
      EXPECT_LT(lineAngle(c.axis_dir, axis), 1e-8);
      EXPECT_LT(distanceToLine(c.axis_point, pose.translation, axis), 1e-7 * radius);
      EXPECT_NEAR(c.radius / radius, 1.0, 1e-7);
      EXPECT_LT(rmsResidual(c, s.all()), 1e-8 * radius);
    }
  }
}

TEST(CylinderFit, NoisyResidualMatchesSigma)
{
  std::mt19937_64 rng(32);
  const double radius = 5.0, sigma = 0.005 * 4 * radius;
  const Pose pose = randomPose(rng, 30);
  Sample s = sampleCylinder(pose, radius, 2 * radius, 2 * kPi, 4000, rng);
  s.addNoise(sigma, rng);
  hps::Cylinder c;
  ASSERT_EQ(hps::fitCylinder(s.all(), c), hps::FitStatus::Ok);
  EXPECT_NEAR(rmsResidual(c, s.all()) / sigma, 1.0, 0.05);
  EXPECT_NEAR(c.radius / radius, 1.0, 0.01);
  EXPECT_LT(
      distanceToLine(c.axis_point, pose.translation, pose.rotate(Eigen::Vector3d::UnitZ())),
      0.01 * radius);
}

TEST(CylinderFit, ReportsDegenerateInput)
{
  std::mt19937_64 rng(33);
  hps::Cylinder c;
  Sample plane = samplePlane(Pose(), 1.0, 100, rng);
  EXPECT_EQ(hps::fitCylinder(plane.all(), c), hps::FitStatus::Degenerate);
  hps::PointData no_normals;
  no_normals.positions = plane.data.positions;
  EXPECT_EQ(hps::fitCylinder(hps::PointSubset::all(no_normals), c),
            hps::FitStatus::MissingNormals);
  Sample few = sampleCylinder(Pose(), 1.0, 1.0, 1.0, 4, rng);
  EXPECT_EQ(hps::fitCylinder(few.all(), c), hps::FitStatus::TooFewPoints);
}
