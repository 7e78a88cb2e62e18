// Tests of the primitive interface (core/primitive.h): exact distances against a brute-force
// oracle, projections, normals, dispatch and names.
#include <pcl_hierarchical_seg/core/linear_algebra.h>
#include <pcl_hierarchical_seg/core/primitive.h>

#include "fit_checks.h"
#include "primitive_sampling.h"

using namespace hps_test;
using Eigen::Vector3d;

namespace {
/// A primitive with the parametrisation of its surface over a rectangle large enough to hold
/// the nearest point of every test point (periodic parameters run over more than a period,
/// so that no minimum sits on the rectangle's border).
struct Parametrised
{
  hps::Primitive primitive;
  std::function<Vector3d(double, double)> surface;
  double u0, u1, v0, v1;
};

std::vector<Parametrised>
posedPrimitives(std::mt19937_64& rng)
{
  std::vector<Parametrised> out;
  const double L = 8;
  for (int trial = 0; trial < 3; ++trial) {
    const Pose pose = randomPose(rng, 3);
    const Vector3d o = pose.translation, z = pose.rotate(Vector3d::UnitZ()),
                   x = pose.rotate(Vector3d::UnitX()), y = pose.rotate(Vector3d::UnitY());
    auto radial = [=](double phi) { return Vector3d(std::cos(phi) * x + std::sin(phi) * y); };
    hps::Plane plane;
    plane.normal = z;
    plane.d = -z.dot(o);
    out.push_back({ plane, [=](double u, double v) { return Vector3d(o + u * x + v * y); },
                    -3 * L, 3 * L, -3 * L, 3 * L });
    const hps::Sphere sphere{ o, 1.5 };
    out.push_back({ sphere,
                    [=](double t, double phi) {
                      return Vector3d(o + 1.5 * (std::sin(t) * radial(phi) + std::cos(t) * z));
                    },
                    -kPi, 2 * kPi, -kPi, 3 * kPi });
    const hps::Cylinder cyl{ o, z, 1.2 };
    out.push_back(
        { cyl, [=](double phi, double h) { return Vector3d(o + 1.2 * radial(phi) + h * z); },
          -kPi, 3 * kPi, -3 * L, 3 * L });
    const double angle = 0.3 + 0.4 * trial;
    const hps::Cone cone{ o, z, angle };
    out.push_back({ cone,
                    [=](double phi, double t) {
                      return Vector3d(
                          o + t * (std::sin(angle) * radial(phi) + std::cos(angle) * z));
                    },
                    -kPi, 3 * kPi, 0, 6 * L });
    const double R = trial == 2 ? 0.6 : 2.5, r = 1.0; // the last one is a spindle torus
    const hps::Torus torus{ o, z, R, r };
    out.push_back({ torus,
                    [=](double u, double v) {
                      return Vector3d(o + (R + r * std::cos(v)) * radial(u) +
                                      r * std::sin(v) * z);
                    },
                    -kPi, 3 * kPi, -kPi, 3 * kPi });
  }
  return out;
}
} // namespace

TEST(Primitive, DistanceMatchesBruteForceMinimisation)
{
  std::mt19937_64 rng(61);
  for (const Parametrised& p : posedPrimitives(rng)) {
    SCOPED_TRACE(hps::toString(hps::typeOf(p.primitive)));
    for (int i = 0; i < 25; ++i) {
      const Vector3d q =
          p.surface(p.u0 + (p.u1 - p.u0) * uniform(rng, 0.3, 0.7),
                    p.v0 + (p.v1 - p.v0) * uniform(rng, 0.3, 0.7)) +
          Vector3d(uniform(rng, -4, 4), uniform(rng, -4, 4), uniform(rng, -4, 4));
      const double oracle = bruteForceDistance(p.surface, p.u0, p.u1, p.v0, p.v1, q);
      EXPECT_NEAR(hps::distance(p.primitive, q), oracle, 1e-6) << q.transpose();
    }
  }
}

TEST(Primitive, ProjectionLiesOnTheSurfaceAtTheDistance)
{
  std::mt19937_64 rng(62);
  for (const Parametrised& p : posedPrimitives(rng)) {
    SCOPED_TRACE(hps::toString(hps::typeOf(p.primitive)));
    for (int i = 0; i < 50; ++i) {
      const Vector3d q =
          p.surface(uniform(rng, p.u0, p.u1), uniform(rng, p.v0, p.v1) * 0.1) +
          Vector3d(uniform(rng, -3, 3), uniform(rng, -3, 3), uniform(rng, -3, 3));
      const Vector3d f = hps::project(p.primitive, q);
      EXPECT_LT(hps::distance(p.primitive, f), 1e-9);
      EXPECT_NEAR((q - f).norm(), hps::distance(p.primitive, q), 1e-9);
    }
  }
}

TEST(Primitive, NormalIsOrthogonalToTheSurfaceAndUnit)
{
  std::mt19937_64 rng(63);
  for (const Parametrised& p : posedPrimitives(rng)) {
    SCOPED_TRACE(hps::toString(hps::typeOf(p.primitive)));
    for (int i = 0; i < 50; ++i) {
      const double u = uniform(rng, p.u0, p.u1) * 0.98 + 0.01 * (p.u1 - p.u0);
      const double v = p.v0 + (p.v1 - p.v0) * uniform(rng, 0.02, 0.5);
      const Vector3d s = p.surface(u, v);
      const Vector3d n = hps::normalAt(p.primitive, s);
      const double h = 1e-6;
      const Vector3d tu = (p.surface(u + h, v) - p.surface(u - h, v)) / (2 * h);
      const Vector3d tv = (p.surface(u, v + h) - p.surface(u, v - h)) / (2 * h);
      EXPECT_NEAR(n.norm(), 1.0, 1e-12);
      if (tu.norm() > 1e-3) {
        EXPECT_LT(std::abs(n.dot(tu.normalized())), 1e-6);
      }
      if (tv.norm() > 1e-3) {
        EXPECT_LT(std::abs(n.dot(tv.normalized())), 1e-6);
      }
    }
  }
}

TEST(Primitive, ClosedShapesHaveOutwardNormals)
{
  const hps::Sphere sphere{ Vector3d(1, 2, 3), 2.0 };
  EXPECT_GT(hps::normalAt(sphere, Vector3d(1, 2, 6)).dot(Vector3d::UnitZ()), 0.999);
  const hps::Cylinder cyl{ Vector3d::Zero(), Vector3d::UnitZ(), 1.0 };
  EXPECT_GT(hps::normalAt(cyl, Vector3d(0.5, 0, 7)).dot(Vector3d::UnitX()), 0.999);
  const hps::Cone cone{ Vector3d::Zero(), Vector3d::UnitZ(), kPi / 4 };
  EXPECT_GT(hps::normalAt(cone, Vector3d(1, 0, 1)).dot(Vector3d(1, 0, -1).normalized()), 0.999);
  const hps::Torus torus{ Vector3d::Zero(), Vector3d::UnitZ(), 3, 1 };
  EXPECT_GT(hps::normalAt(torus, Vector3d(4.5, 0, 0)).dot(Vector3d::UnitX()), 0.999);
  EXPECT_GT(hps::normalAt(torus, Vector3d(1.5, 0, 0)).dot(-Vector3d::UnitX()), 0.999);
}

TEST(Primitive, ConePointsBehindTheApexAreNearestToTheApex)
{
  const hps::Cone cone{ Vector3d(1, 1, 1), Vector3d::UnitZ(), 0.4 };
  const Vector3d q(1.2, 1, -5);
  EXPECT_NEAR(hps::distance(cone, q), (q - cone.apex).norm(), 1e-12);
  EXPECT_LT((hps::project(cone, q) - cone.apex).norm(), 1e-12);
}

TEST(Primitive, DispatchAndNames)
{
  for (int i = 0; i < hps::kPrimitiveTypeCount; ++i) {
    const auto type = static_cast<hps::PrimitiveType>(i);
    EXPECT_EQ(hps::primitiveTypeFromString(hps::toString(type)), type);
  }
  EXPECT_FALSE(hps::primitiveTypeFromString("ellipsoid").has_value());
  EXPECT_EQ(hps::typeOf(hps::Primitive(hps::Torus{})), hps::PrimitiveType::Torus);
  EXPECT_EQ(hps::minimumPoints(hps::PrimitiveType::Torus), 7u);
  std::mt19937_64 rng(64);
  const Sample s = sampleCylinder(randomPose(rng, 1), 1.0, 2.0, 2 * kPi, 100, rng);
  const hps::PrimitiveFit fit = hps::fitWithResidual(hps::PrimitiveType::Cylinder, s.all());
  ASSERT_TRUE(fit.ok());
  EXPECT_EQ(fit.type(), hps::PrimitiveType::Cylinder);
  EXPECT_LT(fit.residual, 1e-20);
  EXPECT_EQ(
      hps::fitWithResidual(hps::PrimitiveType::Torus, samplePlane(Pose(), 1, 50, rng).all())
          .status,
      hps::FitStatus::Degenerate);
}

TEST(LinearAlgebra, PerpendicularIsUnitAndOrthogonal)
{
  std::mt19937_64 rng(65);
  for (int i = 0; i < 100; ++i) {
    Vector3d v =
        Vector3d(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)).normalized();
    if (i < 3)
      v = Vector3d::Unit(i);
    const Vector3d p = hps::anyPerpendicular(v);
    EXPECT_NEAR(p.norm(), 1.0, 1e-12);
    EXPECT_LT(std::abs(p.dot(v)), 1e-12);
  }
}

TEST(LinearAlgebra, CircleFitIsExactAndRejectsCollinearPoints)
{
  hps::CircleFit2 fit;
  for (int i = 0; i < 20; ++i)
    fit.add(Eigen::Vector2d(3 + 2 * std::cos(i * 0.2), -1 + 2 * std::sin(i * 0.2)), 1.0);
  Eigen::Vector2d c;
  double r = 0;
  ASSERT_TRUE(fit.solve(c, r));
  EXPECT_LT((c - Eigen::Vector2d(3, -1)).norm(), 1e-9);
  EXPECT_NEAR(r, 2.0, 1e-9);
  hps::CircleFit2 line;
  for (int i = 0; i < 20; ++i)
    line.add(Eigen::Vector2d(i, 2 * i), 1.0);
  EXPECT_FALSE(line.solve(c, r));
}
