// Spread normals (spreadNormals, normal_estimation.h) and when the pipeline takes them
// (SegmentationParameters::normal_spread_ratio, spreadRounds): the plane of a neighbourhood
// grown over the k-NN table, for dense noisy clouds whose twenty neighbours are too few
// against the noise.
#include <pcl_hierarchical_seg/core/neighbour_graph.h>
#include <pcl_hierarchical_seg/core/normal_estimation.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "pipeline_fixtures.h"

using hps_test::framedGeometry;
using hps_test::generatedPart;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Unoriented angle (degrees) between two directions.
double
angleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b)
{
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180 / kPi;
}

/// Mean angle (degrees) of the normals to one true direction.
double
meanErrorTo(const std::vector<Eigen::Vector3d>& normals, const Eigen::Vector3d& truth)
{
  double sum = 0;
  for (const Eigen::Vector3d& n : normals)
    sum += angleDeg(n, truth);
  return sum / static_cast<double>(normals.size());
}

/// n points uniform on the unit square in z = 0, each displaced by isotropic Gaussian noise.
std::vector<Eigen::Vector3d>
noisySquare(std::size_t n, double sigma, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, 1);
  std::vector<Eigen::Vector3d> p(n);
  for (Eigen::Vector3d& q : p) {
    const double x = u(rng), y = u(rng);
    const double dx = g(rng), dy = g(rng), dz = g(rng);
    q = Eigen::Vector3d(x, y, 0) + sigma * Eigen::Vector3d(dx, dy, dz);
  }
  return p;
}

/// The PCA normals of `positions` (k 20, uniform weights) and then spread over `rounds`.
hps::NormalEstimate
spreadEstimate(const std::vector<Eigen::Vector3d>& positions, const hps::KnnTable& table,
               int rounds)
{
  hps::NormalEstimationParams params;
  params.k = 20;
  params.weighting = hps::NormalWeighting::Uniform;
  hps::NormalEstimate e = hps::estimateNormals(positions, table, params);
  hps::spreadNormals(positions, table, params, rounds, e);
  return e;
}

} // namespace

TEST(SpreadNormals, ANoiseFreePlaneKeepsItsExactNormal)
{
  const std::vector<Eigen::Vector3d> p = noisySquare(4000, 0, 3);
  const hps::KnnTable table = hps::computeKnnTable(p, 20);
  const hps::NormalEstimate e = spreadEstimate(p, table, 4);
  for (const Eigen::Vector3d& n : e.normals)
    ASSERT_LT(angleDeg(n, Eigen::Vector3d::UnitZ()), 1e-6);
}

// The point of it: under noise of about the spacing, twenty neighbours' planes tilt by tens of
// degrees, and each round of the spread brings them nearer the truth.
TEST(SpreadNormals, OnADenseNoisyPlaneTheErrorFallsWithTheRounds)
{
  const std::size_t n = 40000;
  const double spacing = 1.0 / std::sqrt(static_cast<double>(n));
  const std::vector<Eigen::Vector3d> p = noisySquare(n, spacing, 5);
  const hps::KnnTable table = hps::computeKnnTable(p, 20);
  double previous = 90;
  for (int rounds : { 1, 2, 4 }) { // one round: the plain PCA of the twenty neighbours
    const double error =
        meanErrorTo(spreadEstimate(p, table, rounds).normals, Eigen::Vector3d::UnitZ());
    std::printf("[noisy plane, noise = spacing] %d rounds: mean normal error %.2f deg\n",
                rounds, error);
    if (rounds == 1) {
      EXPECT_GT(error, 10.0); // why it is needed
    } else {
      EXPECT_LT(error, 0.6 * previous);
    }
    previous = error;
  }
  EXPECT_LT(previous, 3.5);
}

// The bump is centred on the point: on a sphere many neighbourhoods wide the spread normals
// stay radial (the bias of a centred plane fit on a sphere is zero).
TEST(SpreadNormals, OnASphereTheyStayRadial)
{
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0, 1);
  std::vector<Eigen::Vector3d> p(20000);
  for (Eigen::Vector3d& q : p) {
    const double x = g(rng), y = g(rng), z = g(rng);
    q = Eigen::Vector3d(x, y, z).normalized();
  }
  const hps::KnnTable table = hps::computeKnnTable(p, 20);
  const hps::NormalEstimate e = spreadEstimate(p, table, 3);
  double worst = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    worst = std::max(worst, angleDeg(e.normals[i], p[i]));
  EXPECT_LT(worst, 2.0);
}

TEST(SpreadNormals, BadInputIsRefused)
{
  const std::vector<Eigen::Vector3d> p = noisySquare(100, 0.01, 1);
  const hps::KnnTable table = hps::computeKnnTable(p, 20);
  hps::NormalEstimationParams params;
  hps::NormalEstimate e = hps::estimateNormals(p, table, params);
  e.normals.pop_back();
  EXPECT_THROW(hps::spreadNormals(p, table, params, 2, e), std::invalid_argument);
  params.k = 30; // more columns than the table has
  hps::NormalEstimate f = hps::estimateNormals(p, table, hps::NormalEstimationParams());
  EXPECT_THROW(hps::spreadNormals(p, table, params, 2, f), std::invalid_argument);
}

TEST(SpreadRounds, FollowTheNoiseToSpacingRatio)
{
  EXPECT_EQ(hps::spreadRounds(0.3, 1.0, 0.2), 0); // under two rounds: none
  EXPECT_EQ(hps::spreadRounds(0.39, 1.0, 0.2), 0);
  EXPECT_EQ(hps::spreadRounds(0.4, 1.0, 0.2), 2);
  EXPECT_EQ(hps::spreadRounds(0.62, 1.0, 0.2), 3);
  EXPECT_EQ(hps::spreadRounds(2.0, 2.5, 0.2), 4); // only the ratio counts
  EXPECT_EQ(hps::spreadRounds(100.0, 1.0, 0.2), hps::kMaxSpreadRounds);
  EXPECT_EQ(hps::spreadRounds(1.0, 1.0, 0.0), 0); // off
  EXPECT_EQ(hps::spreadRounds(1.0, 0.0, 0.2), 0); // no spacing (one point)
}

// In the pipeline: a clean or sparse noisy cloud keeps its normals, a dense noisy one takes the
// spread normals, nearer the truth, and keeps the PCA normals' noise level.
TEST(SpreadNormals, ThePipelineSpreadsOnlyDenseNoisyClouds)
{
  hps::SegmentationParameters off;
  off.normal_spread_ratio = 0;
  const hps::SegmentationParameters on;
  {
    const auto clean = generatedPart("stepped_shaft", 20000, 0.0);
    const hps::PointGeometry a = framedGeometry(clean.points.positions, off);
    const hps::PointGeometry b = framedGeometry(clean.points.positions, on);
    EXPECT_EQ(a.data.normals, b.data.normals);
    EXPECT_EQ(a.noise_level, b.noise_level);
  }
  const auto dense = generatedPart("stepped_shaft", 60000, 0.004);
  const hps::PointGeometry a = framedGeometry(dense.points.positions, off);
  const hps::PointGeometry b = framedGeometry(dense.points.positions, on);
  const int rounds = hps::spreadRounds(b.noise_level, b.spacing, on.normal_spread_ratio);
  double error_a = 0, error_b = 0;
  for (std::size_t i = 0; i < dense.points.normals.size(); ++i) {
    error_a += angleDeg(a.data.normals[i], dense.points.normals[i]);
    error_b += angleDeg(b.data.normals[i], dense.points.normals[i]);
  }
  error_a /= static_cast<double>(dense.points.normals.size());
  error_b /= static_cast<double>(dense.points.normals.size());
  std::printf("[stepped_shaft, 60k, 0.4 %% noise] noise %.2f of the spacing, %d rounds; mean "
              "normal error %.2f deg (wide normals) -> %.2f (spread)\n",
              b.noise_level / b.spacing, rounds, error_a, error_b);
  EXPECT_GE(rounds, 2);
  EXPECT_LT(error_b, 0.7 * error_a);
  // The true noise is 0.004 of the part's diagonal, the frame's unit.
  EXPECT_NEAR(b.noise_level, 0.004, 0.0008);
}

// What they are for: at 300,000 points with 0.2 % noise (noise 0.6 of the spacing) the wide
// normals are far from the truth and the elbow's faces come apart (0.815, measured with
// normal_spread_ratio 0); with two rounds of spread normals 0.884 in its 8 segments.
TEST(SpreadNormals, ADenseNoisyPartComesOutNearerItsFaces)
{
  const auto m = generatedPart("pipe_elbow", 300000, 0.002);
  const hps::PipelineResult r = hps::runSegmentationPipeline(m.points.positions, {});
  const double miou = hps::labellingAgreement(m.labels, r.segmentation.labels);
  const int rounds = hps::spreadRounds(r.geometry.noise_level, r.geometry.spacing,
                                       hps::SegmentationParameters().normal_spread_ratio);
  std::printf("[pipe_elbow, 300k, 0.2 %% noise] noise %.2f of the spacing, %d rounds: %zu "
              "segments for %zu, mIoU %.3f\n",
              r.geometry.noise_level / r.geometry.spacing, rounds,
              r.segmentation.segments.size(), m.patches.size(), miou);
  EXPECT_GE(rounds, 2);
  EXPECT_GE(miou, 0.85);
}
