// Tests of the Levenberg-Marquardt polish (core/geometric_refinement.h).
#include <pcl_hierarchical_seg/core/geometric_refinement.h>

#include "fit_checks.h"
#include "primitive_sampling.h"

using namespace hps_test;

namespace {
/// Tilts every normal by a random angle of about `sigma` radians, as estimated normals are.
void
perturbNormals(Sample& s, double sigma, std::mt19937_64& rng)
{
  std::normal_distribution<double> g(0, sigma);
  for (auto& n : s.data.normals)
    n = (n + Eigen::Vector3d(g(rng), g(rng), g(rng))).normalized();
}
} // namespace

TEST(GeometricRefinement, RemovesTheBiasOfNoisyNormals)
{
  std::mt19937_64 rng(81);
  const double sigma = 0.01;
  struct Case
  {
    const char* what;
    Sample sample;
    hps::PrimitiveType type;
  };
  std::vector<Case> cases;
  cases.push_back({ "sphere", sampleSphere(randomPose(rng, 3), 1.0, 0, 1.0, 2000, rng),
                    hps::PrimitiveType::Sphere });
  cases.push_back({ "cylinder", sampleCylinder(randomPose(rng, 3), 1.0, 2.0, 2.0, 2000, rng),
                    hps::PrimitiveType::Cylinder });
  cases.push_back({ "cone", sampleCone(randomPose(rng, 3), 0.5, 1.0, 2.5, 3.0, 2000, rng),
                    hps::PrimitiveType::Cone });
  cases.push_back({ "torus",
                    sampleTorus(randomPose(rng, 3), 3.0, 1.0, 2.0, -1.2, 1.2, 2000, rng),
                    hps::PrimitiveType::Torus });
  for (Case& c : cases) {
    SCOPED_TRACE(c.what);
    c.sample.addNoise(sigma, rng);
    perturbNormals(c.sample, 0.08, rng);
    hps::Primitive p;
    ASSERT_EQ(hps::fitPrimitive(c.type, c.sample.all(), p), hps::FitStatus::Ok);
    const double before = rmsResidual(p, c.sample.all());
    const double after2 = hps::refineGeometrically(p, c.sample.all());
    const double after = std::sqrt(after2 / c.sample.data.size());
    EXPECT_EQ(hps::typeOf(p), c.type);
    EXPECT_LE(after, before);
    EXPECT_NEAR(after / sigma, 1.0, 0.06) << "before " << before / sigma << " sigma";
    EXPECT_NEAR(after, rmsResidual(p, c.sample.all()), 1e-12);
  }
}

TEST(GeometricRefinement, KeepsAnExactFitAndPlanes)
{
  std::mt19937_64 rng(82);
  const Sample s = sampleCylinder(randomPose(rng, 3), 1.0, 2.0, 2 * kPi, 500, rng);
  hps::Primitive p;
  ASSERT_EQ(hps::fitPrimitive(hps::PrimitiveType::Cylinder, s.all(), p), hps::FitStatus::Ok);
  const hps::Cylinder before = std::get<hps::Cylinder>(p);
  EXPECT_LT(hps::refineGeometrically(p, s.all()), 1e-18);
  EXPECT_LT(lineAngle(std::get<hps::Cylinder>(p).axis_dir, before.axis_dir), 1e-8);
  const Sample plane = samplePlane(randomPose(rng, 3), 1.0, 100, rng);
  hps::Primitive q;
  ASSERT_EQ(hps::fitPrimitive(hps::PrimitiveType::Plane, plane.all(), q), hps::FitStatus::Ok);
  EXPECT_LT(hps::refineGeometrically(q, plane.all()), 1e-20);
}
