// Tests of the cone fit (core/cone.h), including the exact half-angle of PAPER_NOTES.
#include <pcl_hierarchical_seg/core/cone.h>

#include "fit_checks.h"
#include "primitive_sampling.h"

using namespace hps_test;

TEST(ConeFit, RecoversPosedConesExactly)
{
  std::mt19937_64 rng(41);
  for (double scale : { 1e-3, 1.0, 100.0 }) {
    for (double angle : { 0.15, 0.6, 1.2 }) {
      for (double arc : { 2 * kPi, 1.2 }) {
        const Pose pose = randomPose(rng, 5 * scale);
        const Sample s = sampleCone(pose, angle, 0.5 * scale, 2 * scale, arc, 300, rng);
        hps::Cone cone;
        ASSERT_EQ(hps::fitCone(s.all(), cone), hps::FitStatus::Ok) << scale << " " << angle;
        const Eigen::Vector3d axis = pose.rotate(Eigen::Vector3d::UnitZ());
        EXPECT_GT(cone.axis_dir.dot(axis), 1 - 1e-12) << "axis must point into the cone";
        EXPECT_LT((cone.apex - pose.translation).norm(), 1e-7 * scale);
        EXPECT_NEAR(cone.half_angle, angle, 1e-7);
        EXPECT_LT(rmsResidual(cone, s.all()), 1e-8 * scale);
      }
    }
  }
}

TEST(ConeFit, NoisyResidualMatchesSigma)
{
  std::mt19937_64 rng(42);
  const double scale = 10.0, sigma = 0.005 * 2 * scale;
  const Pose pose = randomPose(rng, 50);
  Sample s = sampleCone(pose, 0.5, 0.5 * scale, 2 * scale, 2 * kPi, 4000, rng);
  s.addNoise(sigma, rng);
  hps::Cone cone;
  ASSERT_EQ(hps::fitCone(s.all(), cone), hps::FitStatus::Ok);
  EXPECT_NEAR(rmsResidual(cone, s.all()) / sigma, 1.0, 0.05);
  EXPECT_NEAR(cone.half_angle, 0.5, 0.01);
  EXPECT_LT((cone.apex - pose.translation).norm(), 0.02 * scale);
}

TEST(ConeFit, ExactHalfAngleBeatsThePrintedApproximation)
{
  // The paper's tan(t) = sum rho / sum |h| is exact only without noise; the eigenvector
  // solution minimises the residual, so it can never be worse.
  std::mt19937_64 rng(43);
  Sample s = sampleCone(Pose(), 0.8, 1.0, 3.0, 2 * kPi, 2000, rng);
  s.addNoise(0.05, rng);
  hps::Cone cone;
  ASSERT_EQ(hps::fitCone(s.all(), cone), hps::FitStatus::Ok);
  double srho = 0, sh = 0;
  for (const auto& p : s.data.positions) {
    const Eigen::Vector3d v = p - cone.apex;
    srho += (v - v.dot(cone.axis_dir) * cone.axis_dir).norm();
    sh += std::abs(v.dot(cone.axis_dir));
  }
  hps::Cone printed = cone;
  printed.half_angle = std::atan(srho / sh);
  EXPECT_LE(hps::weightedSquaredResidual(cone, s.all()),
            hps::weightedSquaredResidual(printed, s.all()));
}

TEST(ConeFit, ReportsDegenerateInput)
{
  std::mt19937_64 rng(44);
  hps::Cone cone;
  // Parallel rulings: a cylinder has no apex.
  const Sample cyl = sampleCylinder(Pose(), 1.0, 2.0, 2 * kPi, 200, rng);
  EXPECT_EQ(hps::fitCone(cyl.all(), cone), hps::FitStatus::Degenerate);
  // Parallel normals: a plane.
  const Sample plane = samplePlane(Pose(), 1.0, 200, rng);
  EXPECT_EQ(hps::fitCone(plane.all(), cone), hps::FitStatus::Degenerate);
  hps::PointData bare;
  bare.positions = plane.data.positions;
  EXPECT_EQ(hps::fitCone(hps::PointSubset::all(bare), cone), hps::FitStatus::MissingNormals);
}
