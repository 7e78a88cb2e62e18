// The noise level (core/noise_estimation.h): on a dense noisy cloud the k = 20 quadrics follow
// the noise and measure too little of it; denseNoiseLevel measures it again on a subsample.
#include <pcl_hierarchical_seg/core/noise_estimation.h>
#include <pcl_hierarchical_seg/core/normal_estimation.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "pipeline_fixtures.h"

namespace {

struct NoisyPlane
{
  std::vector<Eigen::Vector3d> positions, normals;
};

/// n points uniform on the unit square z = 0, with Gaussian noise of sigma along z.
NoisyPlane
noisyPlane(std::size_t n, double sigma, std::uint64_t seed)
{
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, sigma);
  NoisyPlane p;
  for (std::size_t i = 0; i < n; ++i) {
    p.positions.emplace_back(u(rng), u(rng), g(rng));
    p.normals.emplace_back(0, 0, 1);
  }
  return p;
}

struct Measured
{
  double noise, spacing, dense;
};

Measured
measure(const NoisyPlane& p)
{
  const hps::KnnTable table = hps::computeKnnTable(p.positions, 20);
  // PCA normals, as the pipeline has them: they tilt towards the noise as well.
  hps::NormalEstimationParams np;
  np.k = 20;
  const std::vector<Eigen::Vector3d> normals =
      hps::estimateNormals(p.positions, table, np).normals;
  Measured m;
  m.noise = hps::noiseLevel(hps::quadricResiduals(p.positions, normals, table, 20));
  m.spacing = hps::medianNeighbourDistance(table, 10); // as computePointGeometry measures it
  m.dense = hps::denseNoiseLevel(p.positions, normals, m.noise, m.spacing, 20, 10);
  return m;
}

} // namespace

TEST(NoiseEstimation, ADenseNoisyCloudIsMeasuredOnASparserSubsample)
{
  const double sigma = 0.004;
  const Measured dense = measure(noisyPlane(100000, sigma, 5)); // spacing ~ sigma
  std::printf("[100k points, sigma %.4f] spacing %.4f; k 20 quadrics %.4f; subsampled %.4f\n",
              sigma, dense.spacing, dense.noise, dense.dense);
  EXPECT_LT(dense.noise, 0.8 * sigma); // the bias this is for
  EXPECT_GT(dense.noise, hps::kDenseNoiseRatio * dense.spacing);
  EXPECT_NEAR(dense.dense, sigma, 0.12 * sigma);

  // A cloud sparse enough for its noise keeps its level exactly.
  const Measured sparse = measure(noisyPlane(10000, 0.002, 6));
  std::printf("[10k points, sigma 0.0020] spacing %.4f; k 20 quadrics %.4f; subsampled %.4f\n",
              sparse.spacing, sparse.noise, sparse.dense);
  EXPECT_LT(sparse.noise, hps::kDenseNoiseRatio * sparse.spacing);
  EXPECT_EQ(sparse.dense, sparse.noise);
  EXPECT_NEAR(sparse.noise, 0.002, 0.2 * 0.002);
}

// In the pipeline: a plane sampled so densely that its noise approaches the spacing (100,000
// points, 0.35 % of the diagonal) fell into 360 segments when the noise was measured on
// every point (the inlier test, at 4 measured noise levels, refused the plane itself).
TEST(NoiseEstimation, ADenseNoisyPlaneIsOneSegment)
{
  const auto m = hps_test::generatedPart("single_plane", 100000, 0.0035);
  const hps::PipelineResult r = hps::runSegmentationPipeline(m.points.positions, {});
  std::printf("[single_plane, 100k, 0.35 %% noise] noise level %.5f (true 0.0035), spacing "
              "%.5f, %zu segments\n",
              r.geometry.noise_level, r.geometry.spacing, r.segmentation.segments.size());
  EXPECT_NEAR(r.geometry.noise_level, 0.0035, 0.15 * 0.0035);
  EXPECT_EQ(r.segmentation.segments.size(), 1u);
}

// A dense noisy cloud gets one provisional segmentation more (provisionalPassCount): measured
// on four noisy parts at 300,000 points, 0.611 -> 0.678 mIoU.
TEST(NoiseEstimation, ADenseNoisyCloudTakesOneProvisionalPassMore)
{
  hps::PointGeometry g;
  g.normals_estimated = true;
  g.spacing = 0.01;
  hps::SegmentationParameters p;
  g.noise_level = 0.9 * hps::kDenseNoiseRatio * g.spacing;
  EXPECT_EQ(hps::provisionalPassCount(g, p), 1);
  g.noise_level = 1.1 * hps::kDenseNoiseRatio * g.spacing;
  EXPECT_EQ(hps::provisionalPassCount(g, p), 2);
  p.primitive_normal_passes = hps::kMaxPrimitiveNormalPasses;
  EXPECT_EQ(hps::provisionalPassCount(g, p), hps::kMaxPrimitiveNormalPasses);
  p.primitive_normal_passes = 0; // off stays off
  EXPECT_EQ(hps::provisionalPassCount(g, p), 0);
  p.primitive_normal_passes = 1;
  g.normals_estimated = false; // given normals are kept
  EXPECT_EQ(hps::provisionalPassCount(g, p), 0);
}

// A clean cloud's provisional segmentation runs on the smaller subsample, a noisy one's on
// the larger; a cloud no larger than the subsample on every point.
TEST(NoiseEstimation, ACleanCloudMakesItsProvisionalSegmentationOnFewerPoints)
{
  hps::PointGeometry g;
  g.spacing = 0.01;
  g.data.positions.resize(200000);
  hps::SegmentationParameters p; // 100,000 and 30,000
  g.noise_level = 0.5 * hps::kCleanNoiseRatio * g.spacing;
  EXPECT_EQ(hps::provisionalSubsampleSize(g, p), 30000u);
  g.noise_level = 2 * hps::kCleanNoiseRatio * g.spacing; // a real scan's level
  EXPECT_EQ(hps::provisionalSubsampleSize(g, p), 100000u);
  g.data.positions.resize(100000);
  EXPECT_EQ(hps::provisionalSubsampleSize(g, p), 0u) << "no larger than the subsample";
  g.noise_level = 0;
  EXPECT_EQ(hps::provisionalSubsampleSize(g, p), 30000u);
  p.provisional_points_clean = 0; // as provisional_points
  EXPECT_EQ(hps::provisionalSubsampleSize(g, p), 0u);
  p.provisional_points = 0; // every point, but for the clean limit
  p.provisional_points_clean = 50000;
  EXPECT_EQ(hps::provisionalSubsampleSize(g, p), 50000u);
  p.provisional_points = 20000; // the smaller wins
  EXPECT_EQ(hps::provisionalSubsampleSize(g, p), 20000u);
}

// updateQuadricResiduals: normals flipped keep their residuals to the last bit, changed ones
// are recomputed; the result is quadricResiduals of the new normals exactly.
TEST(NoiseEstimation, UpdatedResidualsAreThoseOfTheNewNormals)
{
  const NoisyPlane p = noisyPlane(3000, 0.01, 5);
  const hps::KnnTable table = hps::computeKnnTable(p.positions, 20);
  hps::NormalEstimationParams np;
  np.k = 20;
  std::vector<Eigen::Vector3d> normals = hps::estimateNormals(p.positions, table, np).normals;
  const std::vector<double> before = hps::quadricResiduals(p.positions, normals, table, 20);
  std::vector<char> changed(normals.size(), 0);
  std::size_t flipped = 0, tilted = 0;
  for (std::size_t i = 0; i < normals.size(); ++i) {
    if (i % 3 == 0) {
      normals[i] = -normals[i];
      ++flipped;
    } else if (i % 7 == 0) {
      normals[i] = (normals[i] + Eigen::Vector3d(0.3, 0, 0)).normalized();
      changed[i] = 1;
      ++tilted;
    }
  }
  const std::vector<double> expected = hps::quadricResiduals(p.positions, normals, table, 20);
  const std::vector<double> updated =
      hps::updateQuadricResiduals(p.positions, normals, table, 20, before, changed);
  ASSERT_EQ(updated.size(), expected.size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(std::isnan(updated[i]), std::isnan(expected[i])) << i;
    if (!std::isnan(expected[i])) {
      EXPECT_EQ(updated[i], expected[i]) << i; // bit for bit
    }
    differing += before[i] != expected[i];
  }
  // The tilted normals did change their residuals (the test would pass on a no-op otherwise).
  EXPECT_GT(differing, tilted / 2);
  EXPECT_GT(flipped, 0u);
  EXPECT_THROW(hps::updateQuadricResiduals(p.positions, normals, table, 20, before, {}),
               std::invalid_argument);
}
