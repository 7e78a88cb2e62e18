// The wide normals of noisy clouds (SegmentationParameters::k_normals_wide) in the pipeline:
// switched on by the measured noise, off on clean clouds, and what they are for, a dense
// noisy part that the k_normals normals shatter.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "pipeline_fixtures.h"

using hps_test::framedGeometry;
using hps_test::generatedPart;

namespace {

/// Mean unoriented angle (degrees) between estimated and true normals.
double
meanAngleDeg(const std::vector<Eigen::Vector3d>& estimated,
             const std::vector<Eigen::Vector3d>& truth)
{
  double sum = 0;
  for (std::size_t i = 0; i < truth.size(); ++i)
    sum += std::acos(std::min(1.0, std::abs(estimated[i].normalized().dot(truth[i])))) * 180 /
           3.14159265358979323846;
  return sum / static_cast<double>(truth.size());
}

/// The geometry with the wide normals off and on (k_normals_wide 0 and 40).
struct OffAndOn
{
  hps::PointGeometry off, on;
};

OffAndOn
geometriesOf(const std::vector<Eigen::Vector3d>& positions)
{
  hps::SegmentationParameters off, on;
  off.k_normals_wide = 0;
  on.k_normals_wide = 40;
  off.normal_spread_ratio = on.normal_spread_ratio = 0; // the wide normals alone
  return { framedGeometry(positions, off), framedGeometry(positions, on) };
}

} // namespace

TEST(WideNormals, OnANoisyCloudTheyAreCloserToTheTruth)
{
  const auto m = generatedPart("plate_holes", 30000, 0.002);
  const OffAndOn g = geometriesOf(m.points.positions);
  const hps::PointGeometry &a = g.off, &b = g.on;
  const double error_a = meanAngleDeg(a.data.normals, m.points.normals);
  const double error_b = meanAngleDeg(b.data.normals, m.points.normals);
  std::printf("[plate_holes, 30k, 0.2 %% noise] noise %.3f of the spacing; mean normal error "
              "%.2f deg (k 20) -> %.2f (wide 40)\n",
              a.noise_level / a.spacing, error_a, error_b);
  EXPECT_GT(a.noise_level, hps::kWideNormalsMinNoise * a.spacing);
  EXPECT_LT(error_b, 0.9 * error_a);
  // The noise level and the plane residuals are still those of the k_normals fits.
  EXPECT_EQ(a.plane_residuals, b.plane_residuals);
}

TEST(WideNormals, OnACleanCloudNothingChanges)
{
  const auto m = generatedPart("cup_socket", 20000, 0.0);
  const OffAndOn g = geometriesOf(m.points.positions);
  const hps::PointGeometry &a = g.off, &b = g.on;
  EXPECT_LT(a.noise_level, hps::kWideNormalsMinNoise * a.spacing);
  EXPECT_EQ(a.data.normals, b.data.normals);
  EXPECT_EQ(a.data.curvatures, b.data.curvatures);
}

// What they are for: at 100,000 points and 0.2 % noise the k_normals normals are noisy enough
// (the neighbourhoods shrink with the spacing; the noise does not) to shatter the hole walls
// of plate_holes (20 segments for 10, measured); the wide normals keep them whole.
TEST(WideNormals, ADenseNoisyPartKeepsItsHoleWalls)
{
  const auto m = generatedPart("plate_holes", 100000, 0.002);
  hps::SegmentationParameters off, on;
  off.k_normals_wide = 0;
  on.k_normals_wide = 40;
  // The normals alone, without the boundary cuts after Algorithm 2 (with them: 0.734 in 20
  // segments against 0.869 in 10).
  off.boundary_smoothing = on.boundary_smoothing = 0;
  // The wide normals alone: at 100,000 points plate_holes' noise is 0.35 of its spacing, where
  // the spread normals (normal_spread_ratio) take over from them.
  off.normal_spread_ratio = on.normal_spread_ratio = 0;
  const hps_test::TwoRuns r = hps_test::runBoth(m, off, on);
  const std::size_t truth = m.patches.size();
  std::printf("[plate_holes, 100k, 0.2 %% noise] %zu true segments; k 20 normals: %zu "
              "segments, mIoU %.3f; wide normals: %zu, %.3f\n",
              truth, r.a.segmentation.segments.size(), r.miou_a,
              r.b.segmentation.segments.size(), r.miou_b);
  EXPECT_GT(r.miou_b, r.miou_a + 0.05);
  EXPECT_GE(r.miou_b, 0.84);
  EXPECT_LE(r.b.segmentation.segments.size(), truth + 2);
}
