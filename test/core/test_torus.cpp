// Tests of the torus fit (core/torus.h), with the sign convention of PAPER_NOTES verified on
// the convex outer half, the saddle inner half and a concave fillet.
#include <pcl_hierarchical_seg/core/primitive_selection.h>
#include <pcl_hierarchical_seg/core/torus.h>

#include "fit_checks.h"
#include "primitive_sampling.h"

using namespace hps_test;

namespace {
void
expectTorus(const hps::Torus& t, const Pose& pose, double R, double r, double scale)
{
  EXPECT_LT(lineAngle(t.axis_dir, pose.rotate(Eigen::Vector3d::UnitZ())), 1e-8);
  EXPECT_LT((t.center - pose.translation).norm(), 1e-7 * scale);
  EXPECT_NEAR(t.major_radius / R, 1.0, 1e-7);
  EXPECT_NEAR(t.minor_radius / r, 1.0, 1e-7);
}
} // namespace

TEST(TorusFit, RecoversOuterInnerAndWholeTori)
{
  std::mt19937_64 rng(51);
  struct Band
  {
    double v0, v1;
    const char* what;
  };
  for (const Band band :
       { Band{ -1.5, 1.5, "outer half" }, Band{ 1.7, 4.6, "inner saddle half" },
         Band{ 0, 2 * kPi, "whole" } }) {
    for (double scale : { 1e-2, 1.0, 80.0 }) {
      const double R = 3 * scale, r = scale;
      const Pose pose = randomPose(rng, 5 * scale);
      const Sample s = sampleTorus(pose, R, r, 2 * kPi, band.v0, band.v1, 400, rng);
      hps::Torus t;
      ASSERT_EQ(hps::fitTorus(s.all(), t), hps::FitStatus::Ok) << band.what;
      SCOPED_TRACE(band.what);
      expectTorus(t, pose, R, r, scale);
      EXPECT_LT(rmsResidual(t, s.all()), 1e-8 * scale);
    }
  }
}

TEST(TorusFit, RecoversAConcaveQuarterFillet)
{
  // A fillet between a shaft (cylinder) and a shoulder (plane): a quarter of the tube's outer
  // half, seen from the solid outside the tube, so the normals point to the tube's centre.
  std::mt19937_64 rng(52);
  const double R = 12, r = 2;
  const Pose pose = randomPose(rng, 40);
  const Sample s = sampleTorus(pose, R, r, 2 * kPi, kPi, 1.5 * kPi, 400, rng, true);
  hps::Torus t;
  ASSERT_EQ(hps::fitTorus(s.all(), t), hps::FitStatus::Ok);
  expectTorus(t, pose, R, r, R);
}

TEST(TorusFit, RecoversToriFromNormalsAlone)
{
  // The surface-of-revolution estimate: no curvatures needed, outer, saddle and concave.
  std::mt19937_64 rng(55);
  for (const bool inward : { false, true }) {
    const Pose pose = randomPose(rng, 20);
    Sample s = sampleTorus(pose, 9.0, 2.0, 2 * kPi, inward ? kPi : -1.2,
                           inward ? 1.5 * kPi : 2.5, 400, rng, inward);
    s.data.curvatures.clear();
    hps::Torus t;
    ASSERT_EQ(hps::fitTorus(s.all(), t), hps::FitStatus::Ok);
    expectTorus(t, pose, 9.0, 2.0, 9.0);
  }
}

TEST(TorusFit, NoisyResidualMatchesSigma)
{
  std::mt19937_64 rng(53);
  const double R = 10, r = 3, sigma = 0.005 * 2 * (R + r);
  const Pose pose = randomPose(rng, 50);
  Sample s = sampleTorus(pose, R, r, 2 * kPi, -1.5, 1.5, 4000, rng);
  s.addNoise(sigma, rng);
  hps::Torus t;
  ASSERT_EQ(hps::fitTorus(s.all(), t), hps::FitStatus::Ok);
  EXPECT_NEAR(rmsResidual(t, s.all()) / sigma, 1.0, 0.05);
  EXPECT_NEAR(t.major_radius / R, 1.0, 0.01);
  EXPECT_NEAR(t.minor_radius / r, 1.0, 0.01);
}

TEST(TorusFit, ReportsDegenerateInput)
{
  std::mt19937_64 rng(54);
  hps::Torus t;
  // Zero curvature: a plane has no generating circle.
  const Sample plane = samplePlane(Pose(), 1.0, 200, rng);
  EXPECT_EQ(hps::fitTorus(plane.all(), t), hps::FitStatus::Degenerate);
  // A sphere's offset points collapse to its centre; a cylinder's onto its axis line.
  EXPECT_EQ(hps::fitTorus(sampleSphere(Pose(), 1, 0, 1, 200, rng).all(), t),
            hps::FitStatus::Degenerate);
  EXPECT_EQ(hps::fitTorus(sampleCylinder(Pose(), 1, 2, 2 * kPi, 200, rng).all(), t),
            hps::FitStatus::Degenerate);
  hps::PointData no_normals;
  no_normals.positions = plane.data.positions;
  EXPECT_EQ(hps::fitTorus(hps::PointSubset::all(no_normals), t),
            hps::FitStatus::MissingNormals);
  // Without curvatures, a plane is still no torus (the revolution estimate alone).
  hps::PointData no_curvatures = plane.data;
  no_curvatures.curvatures.clear();
  EXPECT_EQ(hps::fitTorus(hps::PointSubset::all(no_curvatures), t), hps::FitStatus::Degenerate);
}

// The construction on a pipe bend (a quarter of a torus, the whole tube around) with its
// curvatures spoilt by 30 %: the cylinder fitted to the bend has nearly the tube's radius,
// and the torus built on it has the true major radius and axis. With exact normals the
// closed form recovers this bend too, so addTorusFromCylinder must leave its residual no
// worse; the noisy case, where the closed form fails, is
// TorusFromCylinder.FitsANoisyPipeBendAtTheNoise (test_primitive_selection.cpp).
TEST(TorusFit, FromTheCylindersRadiusOnAPipeBend)
{
  std::mt19937_64 rng(11);
  const hps_test::Pose pose = hps_test::randomPose(rng, 1.0);
  hps_test::Sample s = hps_test::sampleTorus(pose, 4.0, 1.2, 0.5 * hps_test::kPi, 0,
                                             2 * hps_test::kPi, 4000, rng);
  std::normal_distribution<double> g(0, 0.3);
  for (Eigen::Vector2d& k : s.data.curvatures)
    k = k.cwiseProduct(Eigen::Vector2d(1 + g(rng), 1 + g(rng))); // 30 % curvature noise
  const hps::PointSubset all = hps::PointSubset::all(s.data);
  hps::PrimitiveFits fits;
  hps::fitAllPrimitives(all, hps::kAllPrimitives, fits);
  ASSERT_TRUE(fits[2].ok());
  const double before = fits[4].ok() ? fits[4].residual : 1e300;
  const double r = std::get<hps::Cylinder>(fits[2].primitive).radius;
  EXPECT_NEAR(r, 1.2, 0.3) << "the cylinder's radius is near the tube's";
  hps::Torus t;
  ASSERT_EQ(hps::fitTorusWithMinorRadius(all, r, t), hps::FitStatus::Ok);
  EXPECT_NEAR(t.major_radius, 4.0, 0.4);
  EXPECT_NEAR(t.axis_dir.cross(pose.rotate(Eigen::Vector3d::UnitZ())).norm(), 0.0, 0.05);
  hps::addTorusFromCylinder(all, hps::kAllPrimitives, fits);
  ASSERT_TRUE(fits[4].ok());
  EXPECT_LE(fits[4].residual, before);
  std::printf("[pipe bend] torus residual %.3g closed form, %.3g from the cylinder's radius\n",
              before, fits[4].residual);
  // Without a cylinder, nothing to start from; with the wrong side, Degenerate or worse.
  EXPECT_EQ(hps::fitTorusWithMinorRadius(all, 0.0, t), hps::FitStatus::Degenerate);
}
