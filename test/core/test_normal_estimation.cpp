#include <pcl_hierarchical_seg/core/normal_estimation.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <core/primitive_sampling.h>
#include <cstdio>
#include <limits>

namespace {

using hps::NormalWeighting;

/// Angle in degrees between two unoriented directions.
double
unorientedAngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b)
{
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180 /
         hps_test::kPi;
}

struct AngleStats
{
  double mean = 0, max = 0;
};

AngleStats
angleErrors(const std::vector<Eigen::Vector3d>& estimated,
            const std::vector<Eigen::Vector3d>& truth)
{
  AngleStats s;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const double a = unorientedAngleDeg(estimated[i], truth[i]);
    s.mean += a / static_cast<double>(truth.size());
    s.max = std::max(s.max, a);
  }
  return s;
}

double
median(std::vector<double> v)
{
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

/// The sphere of radius r at the origin, uniform in area (the shared sampler is uniform in
/// the polar angle, which crowds the poles).
hps_test::Sample
uniformSphere(double r, int n, std::mt19937_64& rng)
{
  std::normal_distribution<double> g(0, 1);
  hps_test::Sample s;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d d = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    s.add(r * d, d, Eigen::Vector2d(1 / r, 1 / r));
  }
  return s;
}

hps::NormalEstimate
normalsOf(const hps::PointData& data, std::size_t k, NormalWeighting weighting, int threads = 0)
{
  const hps::KnnTable table = hps::computeKnnTable(data.positions, k);
  hps::NormalEstimationParams params;
  params.k = k;
  params.weighting = weighting;
  params.threads = threads;
  return hps::estimateNormals(data.positions, table, params);
}

} // namespace

TEST(NormalEstimation, PlaneNormalsAreExactAndResidualMeasuresNoise)
{
  std::mt19937_64 rng(7);
  const hps_test::Pose pose = hps_test::randomPose(rng, 0.5);
  hps_test::Sample clean = hps_test::samplePlane(pose, 1.0, 3000, rng);
  for (NormalWeighting w : { NormalWeighting::Uniform, NormalWeighting::GaussianPerPoint,
                             NormalWeighting::GaussianGlobal }) {
    const hps::NormalEstimate e = normalsOf(clean.data, 20, w);
    EXPECT_EQ(e.degenerate, 0u);
    EXPECT_LT(angleErrors(e.normals, clean.data.normals).max, 1e-6);
    EXPECT_LT(*std::max_element(e.plane_residuals.begin(), e.plane_residuals.end()), 1e-9);
  }
  // Noise sigma = 0.2 % of the patch: the residual's median is about sigma (the fitted plane
  // absorbs 3 of the 21 degrees of freedom, and the Gaussian weights a few more).
  const double sigma = 0.002;
  hps_test::Sample noisy = clean;
  noisy.addNoise(sigma, rng);
  for (NormalWeighting w : { NormalWeighting::Uniform, NormalWeighting::GaussianPerPoint }) {
    const hps::NormalEstimate e = normalsOf(noisy.data, 20, w);
    const double m = median(e.plane_residuals);
    std::printf("[plane, sigma %.3g, weighting %d] median residual / sigma = %.3f, mean angle "
                "error %.2f deg\n",
                sigma, static_cast<int>(w), m / sigma,
                angleErrors(e.normals, noisy.data.normals).mean);
    EXPECT_GT(m, 0.7 * sigma);
    EXPECT_LT(m, 1.1 * sigma);
  }
}

TEST(NormalEstimation, SphereNormalsForEachWeighting)
{
  std::mt19937_64 rng(3);
  const double r = 1.0;
  hps_test::Sample s = uniformSphere(r, 6000, rng);
  for (NormalWeighting w : { NormalWeighting::Uniform, NormalWeighting::GaussianPerPoint,
                             NormalWeighting::GaussianGlobal }) {
    const AngleStats clean = angleErrors(normalsOf(s.data, 20, w).normals, s.data.normals);
    std::printf("[sphere, clean, weighting %d] angle error mean %.3f max %.3f deg\n",
                static_cast<int>(w), clean.mean, clean.max);
    EXPECT_LT(clean.mean, 1.0); // random sampling: the neighbourhoods are lopsided
    EXPECT_LT(clean.max, 5.0);
  }
  hps_test::Sample noisy = s;
  noisy.addNoise(0.005 * r, rng);
  for (std::size_t k : { 20, 40 })
    for (NormalWeighting w : { NormalWeighting::Uniform, NormalWeighting::GaussianPerPoint,
                               NormalWeighting::GaussianGlobal }) {
      const AngleStats e = angleErrors(normalsOf(noisy.data, k, w).normals, noisy.data.normals);
      std::printf("[sphere, noise 0.5%% R, k %zu, weighting %d] angle error mean %.3f max %.3f "
                  "deg\n",
                  k, static_cast<int>(w), e.mean, e.max);
      EXPECT_LT(e.mean, 6.0);
    }
}

TEST(NormalEstimation, ResultDoesNotDependOnThreads)
{
  std::mt19937_64 rng(5);
  hps_test::Sample s =
      hps_test::sampleTorus(hps_test::randomPose(rng, 1.0), 2.0, 0.5, 2 * hps_test::kPi, 0,
                            2 * hps_test::kPi, 3000, rng);
  s.addNoise(0.01, rng);
  const hps::NormalEstimate a = normalsOf(s.data, 20, NormalWeighting::GaussianPerPoint, 1);
  const hps::NormalEstimate b = normalsOf(s.data, 20, NormalWeighting::GaussianPerPoint, 2);
  EXPECT_EQ(a.normals, b.normals);
  EXPECT_EQ(a.plane_residuals, b.plane_residuals);
}

TEST(NormalEstimation, DegenerateNeighbourhoodsGiveFiniteNormals)
{
  // Collinear points: the normal is perpendicular to the line.
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 30; ++i)
    line.emplace_back(0.1 * i, 0.2 * i, -0.1 * i);
  const hps::KnnTable t = hps::computeKnnTable(line, 10);
  hps::NormalEstimationParams params;
  params.k = 10;
  const hps::NormalEstimate e = hps::estimateNormals(line, t, params);
  EXPECT_EQ(e.degenerate, line.size());
  const Eigen::Vector3d dir = Eigen::Vector3d(1, 2, -1).normalized();
  for (const Eigen::Vector3d& nrm : e.normals) {
    EXPECT_NEAR(nrm.norm(), 1.0, 1e-12);
    EXPECT_NEAR(nrm.dot(dir), 0.0, 1e-9);
  }
  // Coincident points.
  const std::vector<Eigen::Vector3d> same(5, Eigen::Vector3d(1, 1, 1));
  const hps::NormalEstimate c = hps::estimateNormals(same, hps::computeKnnTable(same, 4));
  EXPECT_EQ(c.degenerate, 5u);
  for (const Eigen::Vector3d& nrm : c.normals)
    EXPECT_NEAR(nrm.norm(), 1.0, 1e-12);
}

TEST(NormalEstimation, TinyCloudsUseEveryPoint)
{
  // Four points of the plane z = 1 and k = 20 asked for: the table is complete, k clamps to 3.
  const std::vector<Eigen::Vector3d> p = { { 0, 0, 1 }, { 1, 0, 1 }, { 0, 1, 1 }, { 1, 1, 1 } };
  const hps::NormalEstimate e = hps::estimateNormals(p, hps::computeKnnTable(p, 20));
  for (const Eigen::Vector3d& nrm : e.normals)
    EXPECT_NEAR(std::abs(nrm.z()), 1.0, 1e-12);
  const std::vector<Eigen::Vector3d> one = { { 0, 0, 0 } };
  EXPECT_EQ(hps::estimateNormals(one, hps::computeKnnTable(one, 20)).degenerate, 1u);
}

TEST(NormalEstimation, BadInputThrows)
{
  std::mt19937_64 rng(1);
  hps_test::Sample s = hps_test::samplePlane(hps_test::Pose(), 1.0, 100, rng);
  const hps::KnnTable t = hps::computeKnnTable(s.data.positions, 10);
  hps::NormalEstimationParams params;
  params.k = 20; // more than the table holds
  EXPECT_THROW(hps::estimateNormals(s.data.positions, t, params), std::invalid_argument);
  params.k = 10;
  std::vector<Eigen::Vector3d> fewer(s.data.positions.begin(), s.data.positions.end() - 1);
  EXPECT_THROW(hps::estimateNormals(fewer, t, params), std::invalid_argument);
  std::vector<Eigen::Vector3d> nan = s.data.positions;
  nan[10].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(hps::estimateNormals(nan, t, params), std::invalid_argument);
}

namespace {

hps::NormalEstimate
wideNormalsOf(const hps::PointData& data, std::size_t k, std::size_t k_wide)
{
  const hps::KnnTable table = hps::computeKnnTable(data.positions, std::max(k, k_wide));
  hps::NormalEstimationParams params;
  params.k = k;
  params.k_wide = k_wide;
  hps::NormalEstimate e = hps::estimateNormals(data.positions, table, params);
  hps::widenNormals(data.positions, table, params, e);
  return e;
}

/// Mean angle error (degrees) of the points whose distance to the edge x = 0 (of the
/// dihedral below) is in [lo, hi).
double
meanErrorAtEdgeDistance(const hps_test::Sample& s, const std::vector<Eigen::Vector3d>& normals,
                        double lo, double hi)
{
  double sum = 0;
  int count = 0;
  for (std::size_t i = 0; i < normals.size(); ++i) {
    const Eigen::Vector3d& p = s.data.positions[i];
    const double d = std::max(std::abs(p.x()), std::abs(p.z()));
    if (d >= lo && d < hi) {
      sum += unorientedAngleDeg(normals[i], s.data.normals[i]);
      ++count;
    }
  }
  EXPECT_GT(count, 100) << "band [" << lo << ", " << hi << ")";
  return sum / count;
}

} // namespace

// A noisy right-angled dihedral (the floor z = 0, x in [0, 1], and the wall x = 0, z in
// [0, 1]), noise 0.3 of the spacing, as the generator's parts at 0.2 % noise measure: the wide
// normals average the noise away from the edge and leave the edge's own normals alone.
TEST(NormalEstimation, WideNormalsAverageNoiseButNotAcrossAnEdge)
{
  std::mt19937_64 rng(11);
  hps_test::Sample s;
  const int per_face = 20000;
  for (int i = 0; i < per_face; ++i)
    s.add({ hps_test::uniform(rng, 0, 1), hps_test::uniform(rng, 0, 1), 0 }, { 0, 0, 1 });
  for (int i = 0; i < per_face; ++i)
    s.add({ 0, hps_test::uniform(rng, 0, 1), hps_test::uniform(rng, 0, 1) }, { 1, 0, 0 });
  const double spacing = 1.0 / std::sqrt(static_cast<double>(per_face));
  s.addNoise(0.3 * spacing, rng);
  const hps::NormalEstimate narrow = wideNormalsOf(s.data, 20, 0);
  const hps::NormalEstimate wide = wideNormalsOf(s.data, 20, 40);
  const double far_narrow = meanErrorAtEdgeDistance(s, narrow.normals, 6 * spacing, 1);
  const double far_wide = meanErrorAtEdgeDistance(s, wide.normals, 6 * spacing, 1);
  const double near_narrow = meanErrorAtEdgeDistance(s, narrow.normals, 0, 2 * spacing);
  const double near_wide = meanErrorAtEdgeDistance(s, wide.normals, 0, 2 * spacing);
  std::printf("[dihedral, noise 0.3 spacing] mean normal error: far from the edge %.2f deg "
              "(k 20) -> %.2f (wide 40); within 2 spacings %.2f -> %.2f\n",
              far_narrow, far_wide, near_narrow, near_wide);
  EXPECT_LT(far_wide, 0.85 * far_narrow);
  EXPECT_LT(near_wide, 1.05 * near_narrow);
  // The plane residuals, the noise measure, stay the k-neighbourhood's.
  EXPECT_EQ(wide.plane_residuals, narrow.plane_residuals);
}

// On a clean curved surface the wider neighbourhood is less planar (its residual grows with
// its radius squared), so few points take its normal, and those that do lose nothing: on a
// cylinder a wider, still symmetric, neighbourhood's normal is as good.
TEST(NormalEstimation, WideNormalsLeaveCleanCurvedSurfacesAsGood)
{
  std::mt19937_64 rng(12);
  const hps_test::Sample s = hps_test::sampleCylinder(hps_test::randomPose(rng, 1.0), 0.2, 1.0,
                                                      2 * hps_test::kPi, 20000, rng);
  const hps::NormalEstimate narrow = wideNormalsOf(s.data, 20, 0);
  const hps::NormalEstimate wide = wideNormalsOf(s.data, 20, 40);
  std::size_t changed = 0;
  for (std::size_t i = 0; i < s.data.positions.size(); ++i)
    changed += unorientedAngleDeg(narrow.normals[i], wide.normals[i]) > 1e-6;
  const AngleStats a = angleErrors(narrow.normals, s.data.normals);
  const AngleStats b = angleErrors(wide.normals, s.data.normals);
  std::printf("[clean cylinder] %zu of %zu normals wide; error mean %.4f -> %.4f, max %.3f -> "
              "%.3f deg\n",
              changed, s.data.positions.size(), a.mean, b.mean, a.max, b.max);
  EXPECT_LT(changed, s.data.positions.size() / 5);
  EXPECT_LE(b.mean, 1.02 * a.mean);
  EXPECT_LE(b.max, 1.02 * a.max);
}
