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

// The polish's Jacobian is analytic: each row must be the derivative of the signed distance
// along applyParameterUpdate's steps, which central differences give to about 1e-9 here.
TEST(GeometricRefinement, TheDistanceGradientIsTheDerivativeOfTheUpdate)
{
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  const auto randomUnit = [&] {
    return Eigen::Vector3d(u(rng), u(rng), u(rng) + 2).normalized();
  };
  std::vector<hps::Primitive> primitives;
  primitives.push_back(hps::Sphere{ Eigen::Vector3d(0.3, -0.2, 0.1), 1.3 });
  primitives.push_back(hps::Cylinder{ Eigen::Vector3d(0.1, 0.2, -0.3), randomUnit(), 0.8 });
  primitives.push_back(hps::Cone{ Eigen::Vector3d(-0.2, 0.1, 0.4), randomUnit(), 0.6 });
  primitives.push_back(hps::Torus{ Eigen::Vector3d(0.2, 0.1, -0.1), randomUnit(), 1.5, 0.4 });
  int behind_apex = 0;
  for (const hps::Primitive& p : primitives) {
    SCOPED_TRACE(hps::toString(hps::typeOf(p)));
    const int dof = hps::parameterCount(hps::typeOf(p));
    const hps::DistanceGradient gradient_of(p);
    for (int trial = 0; trial < 200; ++trial) {
      const Eigen::Vector3d x(2 * u(rng), 2 * u(rng), 2 * u(rng));
      Eigen::Matrix<double, 7, 1> g;
      const double d = gradient_of(x, g);
      ASSERT_NEAR(d, hps::signedDistance(p, x), 1e-12);
      if (const hps::Cone* c = std::get_if<hps::Cone>(&p))
        behind_apex += (x - c->apex).dot(c->axis_dir) <
                       -std::tan(c->half_angle) * (x - c->apex).cross(c->axis_dir).norm();
      for (int j = 0; j < 7; ++j) {
        if (j >= dof) {
          EXPECT_EQ(g(j), 0);
          continue;
        }
        const double h = 1e-6;
        Eigen::Matrix<double, 7, 1> step = Eigen::Matrix<double, 7, 1>::Zero();
        step(j) = h;
        const double plus = hps::signedDistance(hps::applyParameterUpdate(p, step), x);
        const double minus = hps::signedDistance(hps::applyParameterUpdate(p, -step), x);
        EXPECT_NEAR(g(j), (plus - minus) / (2 * h), 1e-6) << "parameter " << j;
      }
    }
  }
  EXPECT_GT(behind_apex, 0); // the cone's apex branch was exercised
}
