// 2D trimming regions: areas, signed distances, containment with tolerance, uniform sampling.

#include <pcl_hierarchical_seg/generator/frame.h>
#include <pcl_hierarchical_seg/generator/region2d.h>

#include <gtest/gtest.h>

#include <cmath>

namespace {
using namespace hps::generator;
using Eigen::Vector2d;

const Polygon2d kLShape{ { Vector2d(0, 0), Vector2d(4, 0), Vector2d(4, 1), Vector2d(1, 1),
                           Vector2d(1, 3), Vector2d(0, 3) } };

double
monteCarloArea(const Region2d& r, int n, std::uint64_t seed)
{
  const Eigen::Vector4d b = shapeBounds(r.outer);
  Random random(seed);
  int in = 0;
  for (int i = 0; i < n; ++i)
    in += r.contains(Vector2d(random.uniform(b(0), b(2)), random.uniform(b(1), b(3))));
  return (b(2) - b(0)) * (b(3) - b(1)) * in / n;
}

TEST(GeneratorRegion2d, ShapeAreas)
{
  EXPECT_NEAR(shapeArea(Circle2d{ Vector2d(1, 2), 3 }), 9 * kPi, 1e-12);
  EXPECT_NEAR(shapeArea(kLShape), 6, 1e-12);
  Polygon2d clockwise = kLShape;
  std::reverse(clockwise.vertices.begin(), clockwise.vertices.end());
  EXPECT_NEAR(shapeArea(clockwise), 6, 1e-12);
  EXPECT_NEAR(shapeArea(Stadium2d{ Vector2d(0, 0), Vector2d(3, 4), 1 }), kPi + 10, 1e-12);
  EXPECT_NEAR(shapeArea(rectangle(-1, -2, 3, 1)), 12, 1e-12);
}

TEST(GeneratorRegion2d, AreaOfARegionWithHolesMatchesMonteCarlo)
{
  const Region2d r{ rectangle(-10, -5, 10, 5),
                    { Circle2d{ Vector2d(-6, 0), 2 },
                      Stadium2d{ Vector2d(0, 0), Vector2d(5, 1), 1.5 },
                      Polygon2d{ { Vector2d(7, -4), Vector2d(9, -4), Vector2d(8, -2) } } } };
  EXPECT_NEAR(r.area(), 200 - 4 * kPi - (2.25 * kPi + 3 * std::hypot(5, 1)) - 2, 1e-12);
  EXPECT_NEAR(monteCarloArea(r, 400000, 1), r.area(), 0.01 * r.area());
}

TEST(GeneratorRegion2d, SignedDistances)
{
  EXPECT_NEAR(signedDistance(Circle2d{ Vector2d::Zero(), 2 }, Vector2d(3, 0)), 1, 1e-12);
  EXPECT_NEAR(signedDistance(Circle2d{ Vector2d::Zero(), 2 }, Vector2d(0.5, 0)), -1.5, 1e-12);
  EXPECT_NEAR(signedDistance(kLShape, Vector2d(2, 2)), 1,
              1e-12); // in the notch: to (1, 1)-ish edges
  EXPECT_NEAR(signedDistance(kLShape, Vector2d(0.5, 2)), -0.5, 1e-12);
  EXPECT_NEAR(signedDistance(kLShape, Vector2d(5, 0.5)), 1, 1e-12);
  EXPECT_NEAR(signedDistance(Stadium2d{ Vector2d(0, 0), Vector2d(4, 0), 1 }, Vector2d(2, 3)), 2,
              1e-12);
  EXPECT_NEAR(signedDistance(Stadium2d{ Vector2d(0, 0), Vector2d(4, 0), 1 }, Vector2d(-2, 0)),
              1, 1e-12);
}

TEST(GeneratorRegion2d, ContainsAllowsTheToleranceAcrossEitherBoundary)
{
  const Region2d annulus{ Circle2d{ Vector2d::Zero(), 2 },
                          { Circle2d{ Vector2d::Zero(), 1 } } };
  EXPECT_TRUE(annulus.contains(Vector2d(1.5, 0)));
  EXPECT_FALSE(annulus.contains(Vector2d(0.999, 0)));
  EXPECT_TRUE(annulus.contains(Vector2d(0.999, 0), 0.01));
  EXPECT_FALSE(annulus.contains(Vector2d(2.001, 0)));
  EXPECT_TRUE(annulus.contains(Vector2d(2.001, 0), 0.01));
  EXPECT_NEAR(annulus.area(), 3 * kPi, 1e-12);
}

TEST(GeneratorRegion2d, SamplesAreUniformAndInside)
{
  const Region2d r{ kLShape, { Circle2d{ Vector2d(0.5, 2.2), 0.3 } } };
  Random random(7);
  constexpr int kSamples = 60000;
  int in_foot = 0; // the 4 x 1 foot of the L, area 4 of 6 - 0.09 pi
  for (int i = 0; i < kSamples; ++i) {
    const Vector2d q = r.sample(random);
    ASSERT_TRUE(r.contains(q));
    in_foot += q.y() < 1;
  }
  const double p = 4 / r.area();
  EXPECT_NEAR(in_foot, kSamples * p, 5 * std::sqrt(kSamples * p * (1 - p)));
}

TEST(GeneratorRegion2d, SamplingARegionWithNoAreaThrows)
{
  const Region2d none{ Circle2d{ Vector2d::Zero(), 1 }, { Circle2d{ Vector2d::Zero(), 1.5 } } };
  Random random(1);
  EXPECT_THROW(none.sample(random), std::logic_error);
}

TEST(GeneratorRegion2d, PointInPolygon)
{
  EXPECT_TRUE(insidePolygon(kLShape, Vector2d(0.5, 2.5)));
  EXPECT_TRUE(insidePolygon(kLShape, Vector2d(3.5, 0.5)));
  EXPECT_FALSE(insidePolygon(kLShape, Vector2d(2, 2)));
  EXPECT_FALSE(insidePolygon(kLShape, Vector2d(-1, 0.5)));
}

} // namespace
