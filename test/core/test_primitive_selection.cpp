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
