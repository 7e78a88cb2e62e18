// Primitive fits on the SHREC 2022 training clouds (real data with exact parameters; no
// normals): normals, orientation and curvatures estimated as the pipeline does, the true type
// fitted (fitPrimitive) and polished (refineGeometrically), and compared with the truth; and
// the type fitSegment selects. Skips without the shared data.
//
// The bounds come from hps_eval_shrec over every training cloud and 40 altered copies of each
// (docs/REAL_DATA.md has the tables); here they are asserted on a deterministic subset that
// runs in seconds: every cloud, whole and as its two interleaved halves (every second point),
// clean and with Gaussian noise.
#include <pcl_hierarchical_seg/core/dataset_readers.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "test_support.h"

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct ShrecCase
{
  std::string what;
  hps::ShrecGroundTruth truth;
  std::vector<Eigen::Vector3d> cloud;
};

/// Every SHREC cloud of `dir`: whole, and its points of even and of odd index.
std::vector<ShrecCase>
loadCases(const std::filesystem::path& dir)
{
  std::vector<ShrecCase> cases;
  for (int id : hps::listShrecClouds(dir.string())) {
    const std::string n = std::to_string(id);
    ShrecCase whole;
    whole.cloud = hps::readShrecCloud((dir / ("pointCloud" + n + ".txt")).string());
    whole.truth =
        hps::readShrecGroundTruth((dir / ("GTpointCloud" + n + ".txt")).string(), &whole.cloud);
    for (int half = 0; half < 2; ++half) {
      ShrecCase c;
      c.what = "pointCloud" + n + (half ? " odd points" : " even points");
      c.truth = whole.truth;
      for (std::size_t i = half; i < whole.cloud.size(); i += 2)
        c.cloud.push_back(whole.cloud[i]);
      cases.push_back(std::move(c));
    }
    whole.what = "pointCloud" + n;
    cases.push_back(std::move(whole));
  }
  return cases;
}

/// Upper bounds on the errors of one type (ParameterErrors units: relative radii, position
/// relative to the diagonal, angles in radians).
struct Bounds
{
  double radius, minor_radius, axis_angle, position, half_angle;
};

void
expectWithin(const hps::ParameterErrors& e, const Bounds& b, const char* stage)
{
  SCOPED_TRACE(stage);
  EXPECT_LE(e.radius, b.radius);
  EXPECT_LE(e.minor_radius, b.minor_radius);
  EXPECT_LE(e.axis_angle, b.axis_angle) << e.axis_angle / kDeg << " degrees";
  EXPECT_LE(e.position, b.position);
  EXPECT_LE(e.half_angle, b.half_angle) << e.half_angle / kDeg << " degrees";
}

void
print(const ShrecCase& c, const hps::SinglePrimitiveFit& r)
{
  const hps::ParameterErrors &e = r.errors, &f = r.closed_form_errors;
  std::printf("  %-28s %-8s closed form: r %.1e r2 %.1e axis %.2e deg pos %.1e angle %.2e deg"
              " | polished: r %.1e axis %.1e deg pos %.1e | selected %s\n",
              c.what.c_str(), hps::toString(c.truth.type), f.radius, f.minor_radius,
              f.axis_angle / kDeg, f.position, f.half_angle / kDeg, e.radius,
              e.axis_angle / kDeg, e.position,
              r.selected.ok() ? hps::toString(r.selected.type()) : "none");
}

} // namespace

// Noise-free clouds, the pipeline's defaults (k = 20). Measured here (commit 40434e4): the
// polish recovers every parameter to round-off (<= 1e-13); the closed forms' largest errors
// are about half of the bounds below (torus axis 0.19 degrees and major radius 5.4e-3, cone
// axis 0.013 degrees and apex 9.5e-4 of the diagonal); the selection is right on all 15, and
// on all 205 copies with partial ones (hps_eval_shrec --variants 40).
TEST(ShrecFits, CleanTrainingClouds)
{
  HPS_REQUIRE_DATA(dir, "shrec2022_train");
  const std::vector<ShrecCase> cases = loadCases(dir);
  ASSERT_FALSE(cases.empty());
  // Closed-form bounds per type (sphere, cylinder, cone, torus; planes: none in the data).
  const Bounds closed_form[hps::kPrimitiveTypeCount] = {
    { 0, 0, 0.01 * kDeg, 1e-6, 0 },           // plane
    { 1e-10, 0, 0, 1e-10, 0 },                // sphere: algebraic fit, exact
    { 1e-4, 0, 0.02 * kDeg, 1e-4, 0 },        // cylinder
    { 0, 0, 0.05 * kDeg, 2e-3, 0.05 * kDeg }, // cone
    { 1e-2, 6e-3, 0.4 * kDeg, 5e-3, 0 },      // torus
  };
  const Bounds exact = { 1e-9, 1e-9, 1e-9, 1e-9, 1e-9 };
  int selected_right = 0;
  for (const ShrecCase& c : cases) {
    SCOPED_TRACE(c.what);
    const hps::SinglePrimitiveFit r = hps::fitSinglePrimitive(c.cloud, c.truth.primitive);
    print(c, r);
    ASSERT_EQ(r.status, hps::FitStatus::Ok);
    expectWithin(r.closed_form_errors, closed_form[static_cast<int>(c.truth.type)],
                 "closed form");
    expectWithin(r.errors, exact, "polished");
    selected_right += r.selected.ok() && r.selected.type() == c.truth.type;
  }
  EXPECT_EQ(selected_right, static_cast<int>(cases.size())) << "type selection";
}

// The same clouds with Gaussian noise of 0.2 % of the diagonal on every coordinate (a fixed
// seed), the pipeline's defaults (k = 20). The bounds are about twice the largest polished
// errors measured here and near the 90th percentiles over 205 noisy copies, partial ones
// included (hps_eval_shrec --variants 40 --noise 0.002; docs/REAL_DATA.md). Before the torus
// closed form from normals alone (5bffd96), pointCloud4124's torus came out ~53 degrees off
// at k = 20, beyond the polish's reach, and was selected as a cylinder.
TEST(ShrecFits, NoisyTrainingClouds)
{
  HPS_REQUIRE_DATA(dir, "shrec2022_train");
  std::vector<ShrecCase> cases = loadCases(dir);
  ASSERT_FALSE(cases.empty());
  const hps::SegmentationParameters params;
  std::mt19937_64 rng(2022);
  std::normal_distribution<double> gauss(0, 1);
  for (ShrecCase& c : cases) {
    const double sigma = 0.002 * hps::NormalisedFrame::of(c.cloud).scale;
    for (Eigen::Vector3d& p : c.cloud)
      p += sigma * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
  }
  const Bounds polished[hps::kPrimitiveTypeCount] = {
    { 0, 0, 1 * kDeg, 1e-3, 0 },            // plane
    { 3e-3, 0, 0, 3e-3, 0 },                // sphere
    { 2e-3, 0, 0.3 * kDeg, 1e-3, 0 },       // cylinder
    { 0, 0, 0.5 * kDeg, 1e-2, 0.5 * kDeg }, // cone
    { 3e-3, 3e-3, 0.3 * kDeg, 3e-3, 0 },    // torus
  };
  int selected_right = 0;
  for (const ShrecCase& c : cases) {
    SCOPED_TRACE(c.what);
    const hps::SinglePrimitiveFit r =
        hps::fitSinglePrimitive(c.cloud, c.truth.primitive, params);
    print(c, r);
    ASSERT_EQ(r.status, hps::FitStatus::Ok);
    expectWithin(r.errors, polished[static_cast<int>(c.truth.type)], "polished");
    selected_right += r.selected.ok() && r.selected.type() == c.truth.type;
  }
  // Measured: right on all 15 here, on 95.6 % of the 205 noisy copies (all nine misses are
  // half-space crops: cones taken for cylinders, tori for cylinders or cones).
  EXPECT_GE(selected_right, 0.9 * static_cast<double>(cases.size())) << "type selection";
}
