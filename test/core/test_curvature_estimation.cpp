#include <pcl_hierarchical_seg/core/curvature_estimation.h>
#include <pcl_hierarchical_seg/core/normal_estimation.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <core/primitive_sampling.h>
#include <cstdio>
#include <limits>

namespace {

using hps_test::kPi;
using hps_test::Sample;

/// Errors |k_est - k_true| of both curvatures, times `length` (the shape's smallest radius) so
/// that they are scale-free, over the points `keep` accepts.
struct Errors
{
  double mean = 0, p95 = 0, max = 0;
};

template <typename Keep>
Errors
curvatureErrors(const std::vector<Eigen::Vector2d>& est,
                const std::vector<Eigen::Vector2d>& truth, double length, Keep keep)
{
  std::vector<double> e;
  for (std::size_t i = 0; i < truth.size(); ++i)
    if (keep(i))
      for (int c = 0; c < 2; ++c)
        e.push_back(std::abs(est[i](c) - truth[i](c)) * length);
  Errors out;
  if (e.empty())
    return out;
  std::sort(e.begin(), e.end());
  for (double x : e)
    out.mean += x / static_cast<double>(e.size());
  out.p95 = e[e.size() * 95 / 100];
  out.max = e.back();
  return out;
}

Errors
curvatureErrors(const std::vector<Eigen::Vector2d>& est,
                const std::vector<Eigen::Vector2d>& truth, double length)
{
  return curvatureErrors(est, truth, length, [](std::size_t) { return true; });
}

/// Curvatures from the exact normals of the sample, or from PCA normals oriented like them.
std::vector<Eigen::Vector2d>
curvaturesOf(const hps::PointData& data, bool estimated_normals, std::size_t k = 20,
             hps::CurvatureWeighting weighting = hps::CurvatureWeighting::InverseNoiseVariance)
{
  const hps::KnnTable table = hps::computeKnnTable(data.positions, 40);
  std::vector<Eigen::Vector3d> normals = data.normals;
  if (estimated_normals) {
    hps::NormalEstimationParams np;
    np.k = k;
    normals = hps::estimateNormals(data.positions, table, np).normals;
    for (std::size_t i = 0; i < normals.size(); ++i)
      if (normals[i].dot(data.normals[i]) < 0)
        normals[i] = -normals[i];
  }
  hps::CurvatureEstimationParams cp;
  cp.k = k;
  cp.weighting = weighting;
  return hps::estimateCurvatures(data.positions, normals, table, cp).curvatures;
}

void
report(const char* what, const Errors& e)
{
  std::printf("[%s] |dk| * r: mean %.4f p95 %.4f max %.4f\n", what, e.mean, e.p95, e.max);
}

Sample
uniformSphere(double r, int n, std::mt19937_64& rng)
{
  std::normal_distribution<double> g(0, 1);
  Sample s;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d d = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    s.add(r * d, d, Eigen::Vector2d(1 / r, 1 / r));
  }
  return s;
}

} // namespace

TEST(CurvatureEstimation, SphereAtSeveralScales)
{
  for (double r : { 0.01, 1.0, 250.0 }) {
    std::mt19937_64 rng(11);
    const Sample s = uniformSphere(r, 4000, rng);
    const Errors exact = curvatureErrors(curvaturesOf(s.data, false), s.data.curvatures, r);
    const Errors est = curvatureErrors(curvaturesOf(s.data, true), s.data.curvatures, r);
    report(("sphere r " + std::to_string(r) + ", exact normals").c_str(), exact);
    report(("sphere r " + std::to_string(r) + ", estimated normals").c_str(), est);
    if (r == 1.0) {
      // Without the tilt correction the PCA normals' error (~0.6 degrees) shows.
      const hps::KnnTable table = hps::computeKnnTable(s.data.positions, 20);
      std::vector<Eigen::Vector3d> normals =
          hps::estimateNormals(s.data.positions, table).normals;
      hps::CurvatureEstimationParams cp;
      cp.correct_tilt = false;
      const Errors plain = curvatureErrors(
          hps::estimateCurvatures(s.data.positions, normals, table, cp).curvatures,
          s.data.curvatures, r,
          [&](std::size_t i) { return normals[i].dot(s.data.normals[i]) > 0; });
      report("sphere r 1, estimated normals, no tilt correction", plain);
      EXPECT_GT(plain.mean, 10 * est.mean);
    }
    // The chord formula is exact on a sphere.
    EXPECT_LT(exact.max, 1e-9);
    EXPECT_LT(est.mean, 0.002);
    EXPECT_LT(est.p95, 0.005);
  }
}

TEST(CurvatureEstimation, CurvaturesScaleAsOneOverLength)
{
  std::mt19937_64 rng(2);
  Sample s = hps_test::sampleTorus(hps_test::randomPose(rng, 1.0), 3.0, 1.0, 2 * kPi, 0,
                                   2 * kPi, 3000, rng);
  const std::vector<Eigen::Vector2d> base = curvaturesOf(s.data, true);
  for (double scale : { 1e-3, 7.0 }) {
    Sample scaled = s;
    for (Eigen::Vector3d& p : scaled.data.positions)
      p *= scale;
    const std::vector<Eigen::Vector2d> k = curvaturesOf(scaled.data, true);
    for (std::size_t i = 0; i < k.size(); ++i)
      EXPECT_LT((k[i] * scale - base[i]).norm(), 1e-6 * (1 + base[i].norm()));
  }
}

TEST(CurvatureEstimation, CylinderPlaneAndConcaveTube)
{
  std::mt19937_64 rng(4);
  const double r = 0.5, height = 2.0;
  const hps_test::Pose pose = hps_test::randomPose(rng, 1.0);
  // The closed cylinder (all the way round); interior points are away from both rims.
  const Sample cyl = hps_test::sampleCylinder(pose, r, height, 2 * kPi, 5000, rng);
  const auto away_from_rims = [&](std::size_t i) {
    const double z =
        (pose.rotation.transpose() * (cyl.data.positions[i] - pose.translation)).z();
    return z > 0.25 && z < height - 0.25;
  };
  const Errors exact =
      curvatureErrors(curvaturesOf(cyl.data, false), cyl.data.curvatures, r, away_from_rims);
  const Errors est =
      curvatureErrors(curvaturesOf(cyl.data, true), cyl.data.curvatures, r, away_from_rims);
  const Errors rims = curvatureErrors(curvaturesOf(cyl.data, true), cyl.data.curvatures, r,
                                      [&](std::size_t i) { return !away_from_rims(i); });
  report("cylinder (1/r, 0), exact normals", exact);
  report("cylinder (1/r, 0), estimated normals", est);
  report("cylinder rims, estimated normals", rims);
  EXPECT_LT(exact.p95, 0.005);
  EXPECT_LT(est.mean, 0.003);
  EXPECT_LT(est.p95, 0.006);
  EXPECT_LT(rims.p95, 0.01);

  // The inside of the same tube, normals towards the axis: (-1/r, 0).
  Sample inside = cyl;
  for (std::size_t i = 0; i < inside.data.size(); ++i) {
    inside.data.normals[i] = -inside.data.normals[i];
    inside.data.curvatures[i] = Eigen::Vector2d(-1 / r, 0);
  }
  const Errors concave = curvatureErrors(curvaturesOf(inside.data, true),
                                         inside.data.curvatures, r, away_from_rims);
  report("inside of a tube (-1/r, 0), estimated normals", concave);
  EXPECT_LT(concave.p95, 0.006);

  // A plane: (0, 0), compared in units of the patch size.
  const Sample plane = hps_test::samplePlane(pose, 1.0, 3000, rng);
  const Errors flat =
      curvatureErrors(curvaturesOf(plane.data, true), plane.data.curvatures, 1.0);
  report("plane (0, 0), estimated normals", flat);
  EXPECT_LT(flat.max, 1e-6);
}

TEST(CurvatureEstimation, TorusEquatorsAndConcaveFillet)
{
  std::mt19937_64 rng(6);
  const double R = 2.0, r = 0.5;
  const hps_test::Pose pose = hps_test::randomPose(rng, 1.0);
  const Sample torus = hps_test::sampleTorus(pose, R, r, 2 * kPi, 0, 2 * kPi, 12000, rng);
  // Tube angle v of each point (0 on the outer equator, pi on the inner one).
  const auto tube_angle = [&](const Sample& s, std::size_t i) {
    const Eigen::Vector3d q =
        pose.rotation.transpose() * (s.data.positions[i] - pose.translation);
    return std::atan2(q.z(), std::hypot(q.x(), q.y()) - R);
  };
  const auto outer = [&](std::size_t i) { return std::abs(tube_angle(torus, i)) < 0.3; };
  const auto inner = [&](std::size_t i) { return std::abs(tube_angle(torus, i)) > kPi - 0.3; };
  for (bool estimated : { false, true }) {
    const std::vector<Eigen::Vector2d> k = curvaturesOf(torus.data, estimated);
    const Errors all = curvatureErrors(k, torus.data.curvatures, r);
    const Errors out = curvatureErrors(k, torus.data.curvatures, r, outer);
    const Errors in = curvatureErrors(k, torus.data.curvatures, r, inner);
    const char* how = estimated ? "estimated" : "exact";
    report((std::string("torus, all, ") + how + " normals").c_str(), all);
    report((std::string("torus outer equator (1/r, 1/(R+r)), ") + how).c_str(), out);
    report((std::string("torus inner equator (-1/(R-r), 1/r), ") + how).c_str(), in);
    EXPECT_LT(all.mean, 0.015);
    EXPECT_LT(out.p95, 0.02);
    EXPECT_LT(in.p95, 0.02);
  }
  // The sign on the saddle: the inner equator's k1 is negative.
  const std::vector<Eigen::Vector2d> k = curvaturesOf(torus.data, true);
  double mean_inner_k1 = 0;
  int count = 0;
  for (std::size_t i = 0; i < k.size(); ++i)
    if (inner(i)) {
      mean_inner_k1 += k[i](0);
      ++count;
    }
  EXPECT_NEAR(mean_inner_k1 / count, -1 / (R - r), 0.05 / r);

  // A concave quarter-torus fillet, normals towards the tube's centre circle (minor curvature
  // -1/r), as between a cylinder and a plane.
  const Sample fillet =
      hps_test::sampleTorus(pose, R, r, kPi / 2, -kPi / 2, 0, 4000, rng, /*inward=*/true);
  const auto fillet_interior = [&](std::size_t i) {
    const Eigen::Vector3d q =
        pose.rotation.transpose() * (fillet.data.positions[i] - pose.translation);
    const double u = std::atan2(q.y(), q.x());
    const double v = std::atan2(q.z(), std::hypot(q.x(), q.y()) - R);
    return u > 0.2 && u < kPi / 2 - 0.2 && v > -kPi / 2 + 0.3 && v < -0.3;
  };
  for (bool estimated : { false, true }) {
    const Errors e = curvatureErrors(curvaturesOf(fillet.data, estimated),
                                     fillet.data.curvatures, r, fillet_interior);
    report(estimated ? "concave fillet, estimated normals" : "concave fillet, exact normals",
           e);
    EXPECT_LT(e.p95, 0.015);
  }
}

TEST(CurvatureEstimation, GaussianWeightsAndNoise)
{
  std::mt19937_64 rng(8);
  const double R = 2.0, r = 0.5;
  Sample torus = hps_test::sampleTorus(hps_test::randomPose(rng, 1.0), R, r, 2 * kPi, 0,
                                       2 * kPi, 12000, rng);
  for (hps::CurvatureWeighting w :
       { hps::CurvatureWeighting::Uniform, hps::CurvatureWeighting::Gaussian,
         hps::CurvatureWeighting::InverseNoiseVariance }) {
    const Errors e =
        curvatureErrors(curvaturesOf(torus.data, true, 20, w), torus.data.curvatures, r);
    report(("torus, clean, k 20, weighting " + std::to_string(static_cast<int>(w))).c_str(), e);
    EXPECT_LT(e.mean, 0.01);
  }
  // Noise of 0.4 % of r: curvature from chords is noise-sensitive, larger k helps.
  Sample noisy = torus;
  noisy.addNoise(0.002, rng);
  for (std::size_t k : { 20, 40 })
    for (hps::CurvatureWeighting w :
         { hps::CurvatureWeighting::Uniform, hps::CurvatureWeighting::InverseNoiseVariance }) {
      const Errors e =
          curvatureErrors(curvaturesOf(noisy.data, true, k, w), noisy.data.curvatures, r);
      report(("torus, noise 0.4% r, k " + std::to_string(k) + ", weighting " +
              std::to_string(static_cast<int>(w)))
                 .c_str(),
             e);
      EXPECT_LT(e.mean, w == hps::CurvatureWeighting::Uniform ? 0.8 : 0.25);
    }
}

TEST(CurvatureEstimation, ShapeOperatorFitNeedsEnoughDirections)
{
  // S = diag(1, 0) at the origin with n = +z: the surface bends away from n along x.
  const Eigen::Vector3d p(0, 0, 0), n(0, 0, 1);
  // A point at arc angle a on the normal section of curvature kappa in tangent direction t.
  const auto on_section = [&](const Eigen::Vector3d& t, double kappa, double a) {
    if (kappa == 0)
      return Eigen::Vector3d(a * t);
    return Eigen::Vector3d(std::sin(a) / kappa * t + (std::cos(a) - 1) / kappa * n);
  };
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d diag = (x + y).normalized(), anti = (x - y).normalized();
  for (bool tilt : { false, true }) {
    hps::ShapeOperatorFit fit(p, n, tilt);
    fit.add(p);                        // a duplicate: ignored
    fit.add(Eigen::Vector3d(0, 0, 1)); // straight above: ignored
    fit.add(on_section(x, 1.0, 0.3));
    fit.add(on_section(-x, 1.0, 0.3));
    EXPECT_EQ(fit.count(), 2u);
    hps::PrincipalCurvatureEstimate est;
    EXPECT_FALSE(fit.solve(est));
    fit.add(on_section(y, 0.0, 0.3));
    EXPECT_FALSE(fit.solve(est)); // two directions modulo sign
    fit.add(on_section(diag, 0.5, 0.3));
    EXPECT_EQ(fit.solve(est), !tilt); // three: enough without the tilt unknowns
    fit.add(on_section(-anti, 0.5, 0.2));
    ASSERT_TRUE(fit.solve(est));
    // Euler's formula is not exact on these sections' chords beyond leading order, but the
    // sections are chosen so that the chord formula returns kappa exactly.
    EXPECT_NEAR(est.k1, 0.0, 1e-12);
    EXPECT_NEAR(est.k2, 1.0, 1e-12);
    EXPECT_NEAR(std::abs(est.dir2.x()), 1.0, 1e-9);
    EXPECT_NEAR(std::abs(est.dir1.y()), 1.0, 1e-9);
  }
}

TEST(CurvatureEstimation, DegenerateAndBadInput)
{
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 30; ++i)
    line.emplace_back(0.1 * i, 0, 0);
  const hps::KnnTable t = hps::computeKnnTable(line, 10);
  const std::vector<Eigen::Vector3d> up(line.size(), Eigen::Vector3d::UnitZ());
  hps::CurvatureEstimationParams params;
  params.k = 10;
  params.directions = true;
  const hps::CurvatureEstimate e = hps::estimateCurvatures(line, up, t, params);
  EXPECT_EQ(e.degenerate, line.size());
  for (std::size_t i = 0; i < line.size(); ++i) {
    EXPECT_EQ(e.curvatures[i], Eigen::Vector2d::Zero());
    EXPECT_NEAR(e.min_directions[i].dot(up[i]), 0.0, 1e-12);
  }

  std::vector<Eigen::Vector3d> bad = up;
  bad[3] = Eigen::Vector3d::Zero();
  EXPECT_THROW(hps::estimateCurvatures(line, bad, t, params), std::invalid_argument);
  bad[3] = Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0, 1);
  EXPECT_THROW(hps::estimateCurvatures(line, bad, t, params), std::invalid_argument);
  bad.pop_back();
  EXPECT_THROW(hps::estimateCurvatures(line, bad, t, params), std::invalid_argument);
  params.k = 20;
  EXPECT_THROW(hps::estimateCurvatures(line, up, t, params), std::invalid_argument);
}
