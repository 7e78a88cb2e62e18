// Tests of type selection (core/primitive_selection.h): each primitive's own samples are
// explained best by their own type, noise-free and with noise up to 0.5 % of the diagonal.
#include <pcl_hierarchical_seg/core/primitive_selection.h>

#include "fit_checks.h"
#include "primitive_sampling.h"

using namespace hps_test;

namespace {
double
diagonalOf(const hps::PointData& d)
{
  Eigen::Vector3d lo = d.positions[0], hi = d.positions[0];
  for (const auto& p : d.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

struct Case
{
  hps::PrimitiveType type;
  const char* what;
  std::function<Sample(const Pose&, std::mt19937_64&)> sample;
};

std::vector<Case>
cases()
{
  const int n = 3000;
  return {
    { hps::PrimitiveType::Plane, "square",
      [=](auto& p, auto& r) { return samplePlane(p, 4.0, n, r); } },
    { hps::PrimitiveType::Sphere, "cap",
      [=](auto& p, auto& r) { return sampleSphere(p, 2.0, 0, 1.2, n, r); } },
    { hps::PrimitiveType::Sphere, "ball",
      [=](auto& p, auto& r) { return sampleSphere(p, 2.0, 0, kPi, n, r); } },
    { hps::PrimitiveType::Cylinder, "tube",
      [=](auto& p, auto& r) { return sampleCylinder(p, 1.0, 3.0, 2 * kPi, n, r); } },
    { hps::PrimitiveType::Cylinder, "half tube",
      [=](auto& p, auto& r) { return sampleCylinder(p, 2.0, 3.0, kPi, n, r); } },
    { hps::PrimitiveType::Cone, "steep cone",
      [=](auto& p, auto& r) { return sampleCone(p, 0.35, 1.0, 3.0, 2 * kPi, n, r); } },
    { hps::PrimitiveType::Cone, "flat cone",
      [=](auto& p, auto& r) { return sampleCone(p, 1.1, 0.5, 1.5, 2 * kPi, n, r); } },
    { hps::PrimitiveType::Torus, "ring",
      [=](auto& p, auto& r) { return sampleTorus(p, 3.0, 1.0, 2 * kPi, 0, 2 * kPi, n, r); } },
    { hps::PrimitiveType::Torus, "fillet",
      [=](auto& p, auto& r) {
        return sampleTorus(p, 5.0, 1.0, 2 * kPi, kPi, 1.5 * kPi, n, r, true);
      } },
  };
}
} // namespace

TEST(PrimitiveSelection, OwnSamplesAreExplainedByTheirOwnType)
{
  std::mt19937_64 rng(71);
  for (const Case& c : cases()) {
    for (double noise : { 0.0, 0.001, 0.0025, 0.005 }) {
      for (int trial = 0; trial < 3; ++trial) {
        Sample s = c.sample(randomPose(rng, 10), rng);
        const double diag = diagonalOf(s.data);
        s.addNoise(noise * diag, rng);
        hps::PrimitiveFits fits;
        hps::fitAllPrimitives(s.all(), hps::kAllPrimitives, fits);
        hps::PrimitiveSelectionOptions options;
        options.residual_floor = 1e-6 * diag;
        const int chosen =
            hps::selectPrimitive(fits, hps::weightSum(s.all()), s.data.size(), options);
        ASSERT_GE(chosen, 0);
        EXPECT_EQ(static_cast<hps::PrimitiveType>(chosen), c.type)
            << c.what << " at noise " << noise << " chose "
            << hps::toString(static_cast<hps::PrimitiveType>(chosen));
      }
    }
  }
}

TEST(PrimitiveSelection, LowestResidualIsAlgorithmOnesCost)
{
  std::mt19937_64 rng(72);
  Sample s = sampleCylinder(randomPose(rng, 1), 1.0, 2.0, 2 * kPi, 500, rng);
  s.addNoise(0.01, rng);
  hps::PrimitiveFits fits;
  hps::fitAllPrimitives(s.all(), hps::kAllPrimitives, fits);
  const int lowest = hps::lowestResidual(fits);
  ASSERT_GE(lowest, 0);
  for (const hps::PrimitiveFit& f : fits) {
    if (f.ok()) {
      EXPECT_LE(fits[lowest].residual, f.residual);
    }
  }
}

TEST(PrimitiveSelection, DisabledTypesAreNotFitted)
{
  std::mt19937_64 rng(73);
  const Sample s = sampleSphere(Pose(), 1.0, 0, 1.0, 300, rng);
  hps::PrimitiveFits fits;
  hps::fitAllPrimitives(s.all(), hps::maskOf(hps::PrimitiveType::Plane), fits);
  EXPECT_TRUE(fits[0].ok());
  for (int t = 1; t < hps::kPrimitiveTypeCount; ++t)
    EXPECT_FALSE(fits[t].ok());
  EXPECT_EQ(hps::selectPrimitive(fits, 300, 300), 0);
  hps::fitAllPrimitives(s.all(), 0, fits);
  EXPECT_EQ(hps::lowestResidual(fits), -1);
  EXPECT_EQ(hps::selectPrimitive(fits, 300, 300), -1);
}

#include <pcl_hierarchical_seg/core/geometric_refinement.h>
#include <pcl_hierarchical_seg/core/segmentation.h>
#include <pcl_hierarchical_seg/core/segmentation_pipeline.h>
#include <pcl_hierarchical_seg/generator/generator.h>

#include <cstdio>

namespace {

// The bend of the generator's pipe_elbow with noise of 0.2 % of the diagonal, with the
// pipeline's own normals and curvatures: the torus on the cylinder's radius, polished, fits
// both walls at the noise with the true radii, and the segment fit chooses a torus. The
// torus's closed form alone, printed beside it, starts far off (RMS 0.040 and 0.027 of the
// diagonal, against 0.008 and 0.005 on the cylinder's radius).
TEST(TorusFromCylinder, FitsANoisyPipeBendAtTheNoise)
{
  hps::generator::GeneratorOptions options;
  options.points = 30000;
  options.noise = 0.002;
  const auto m = hps::generator::generateModel("pipe_elbow", options);
  const hps::PipelineResult r =
      hps::runSegmentationPipeline(m.points.positions, hps::SegmentationParameters());
  const double scale = r.geometry.frame.scale;
  int bends = 0;
  for (const auto& patch : m.patches) {
    if (patch.type != hps::PrimitiveType::Torus)
      continue;
    ++bends;
    std::vector<hps::PointIndex> points; // of the geometry, in processing order
    for (std::size_t p = 0; p < r.input_index.size(); ++p)
      if (m.labels[r.input_index[p]] == patch.label)
        points.push_back(static_cast<hps::PointIndex>(p));
    const hps::PointSubset bend =
        hps::PointSubset::of(r.geometry.data, points.data(), points.size());
    const auto rms = [&](const hps::PrimitiveFit& f) {
      return std::sqrt(f.residual / static_cast<double>(points.size()));
    };
    hps::PrimitiveFits fits;
    hps::fitAllPrimitives(bend, hps::kAllPrimitives, fits);
    const double closed = fits[4].ok() ? rms(fits[4]) : -1;
    hps::addTorusFromCylinder(bend, hps::kAllPrimitives, fits);
    ASSERT_TRUE(fits[4].ok()) << patch.role;
    const double started = rms(fits[4]);
    hps::Primitive polished = fits[4].primitive;
    const double polished_rms = std::sqrt(hps::refineGeometrically(polished, bend) /
                                          static_cast<double>(points.size()));
    const auto& torus = std::get<hps::Torus>(polished);
    const auto& truth = std::get<hps::Torus>(patch.primitive);
    std::printf("[%s] %zu points: torus RMS %.4f closed form, %.4f on the cylinder's radius, "
                "%.4f polished (noise %.4f); R %.4f (true %.4f), r %.4f (true %.4f)\n",
                patch.role.c_str(), points.size(), closed, started, polished_rms, options.noise,
                torus.major_radius, truth.major_radius / scale, torus.minor_radius,
                truth.minor_radius / scale);
    EXPECT_LT(polished_rms, 1.5 * options.noise) << patch.role;
    EXPECT_NEAR(torus.major_radius, truth.major_radius / scale,
                0.05 * truth.major_radius / scale);
    EXPECT_NEAR(torus.minor_radius, truth.minor_radius / scale,
                0.05 * truth.minor_radius / scale);
    hps::SegmentFitOptions fit;
    fit.geometric_refinement = true;
    EXPECT_EQ(hps::fitSegment(bend, fit).type(), hps::PrimitiveType::Torus) << patch.role;
  }
  EXPECT_EQ(bends, 2) << "the bend's outer wall and bore";
}

} // namespace
