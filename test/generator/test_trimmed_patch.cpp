// Each curved patch type against an independent parametrisation written here: the area by
// triangulating a fine grid of it, the sample density cell by cell against the cells'
// triangulated areas, points and normals against the core primitives, and the trim test.

#include <pcl_hierarchical_seg/generator/trimmed_patch.h>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace {
using namespace hps::generator;
using Eigen::Vector2d;
using Eigen::Vector3d;

const Frame kTilted = Frame::withZ(Vector3d(3, -2, 5), Vector3d(1, 2, 2), Vector3d(0, 0, 1));

Vector3d
radial(const Frame& f, double angle)
{
  return std::cos(angle) * f.x() + std::sin(angle) * f.y();
}

/// A patch with a map (s, t) in [0, 1]^2 onto it and the inverse map.
struct Case
{
  std::string name;
  PatchGeometry patch;
  std::function<Vector3d(double, double)> at;
  std::function<Vector2d(const Vector3d&)> params;
};

/// gtest prints the case by its name, not as bytes.
void
PrintTo(const Case& c, std::ostream* os)
{
  *os << c.name;
}

double
wrapTo(double angle, double start)
{
  double d = std::fmod(angle - start, kTwoPi);
  return d < 0 ? d + kTwoPi : d;
}

std::vector<Case>
cases()
{
  std::vector<Case> out;
  {
    CylinderBand b;
    b.frame = kTilted;
    b.radius = 3;
    b.z_min = -1;
    b.z_max = 4;
    b.angle_start = 1.0;
    b.angle_span = 4.0;
    b.orientation = -1;
    out.push_back(
        { "partial hole wall", b,
          [=](double s, double t) {
            return Vector3d(b.frame.origin + (b.z_min + t * 5) * b.frame.z() +
                            b.radius * radial(b.frame, b.angle_start + s * b.angle_span));
          },
          [=](const Vector3d& p) {
            const Vector3d q = b.frame.toLocal(p);
            return Vector2d(wrapTo(std::atan2(q.y(), q.x()), b.angle_start) / b.angle_span,
                            (q.z() - b.z_min) / 5);
          } });
  }
  for (const auto& [r0, r1, orientation] :
       { std::make_tuple(1.0, 4.0, 1), std::make_tuple(3.0, 0.0, -1) }) {
    ConeBand b;
    b.frame = kTilted;
    b.z_min = 2;
    b.z_max = 7;
    b.radius_at_min = r0;
    b.radius_at_max = r1;
    b.orientation = orientation;
    out.push_back({ r1 > 0 ? "widening cone" : "cone to a tip", b,
                    [=](double s, double t) {
                      return Vector3d(b.frame.origin + (b.z_min + t * 5) * b.frame.z() +
                                      (r0 + t * (r1 - r0)) * radial(b.frame, s * kTwoPi));
                    },
                    [=](const Vector3d& p) {
                      const Vector3d q = b.frame.toLocal(p);
                      return Vector2d(wrapTo(std::atan2(q.y(), q.x()), 0) / kTwoPi,
                                      (q.z() - b.z_min) / 5);
                    } });
  }
  {
    SphereZone b;
    b.frame = kTilted;
    b.radius = 5;
    b.z_min = -2;
    b.z_max = 5; // up to the pole
    b.angle_start = -0.5;
    b.angle_span = 3;
    // Parametrised by the polar angle, not by height, so that the area check is independent
    // of the sampler's (Archimedes) parametrisation.
    const double th0 = std::acos(b.z_max / b.radius), th1 = std::acos(b.z_min / b.radius);
    out.push_back({ "sphere zone to the pole", b,
                    [=](double s, double t) {
                      const double th = th0 + t * (th1 - th0);
                      return Vector3d(b.frame.origin + b.radius * std::cos(th) * b.frame.z() +
                                      b.radius * std::sin(th) *
                                          radial(b.frame, b.angle_start + s * b.angle_span));
                    },
                    [=](const Vector3d& p) {
                      const Vector3d q = b.frame.toLocal(p);
                      const double th = std::acos(std::clamp(q.z() / b.radius, -1.0, 1.0));
                      return Vector2d(wrapTo(std::atan2(q.y(), q.x()), b.angle_start) /
                                          b.angle_span,
                                      (th - th0) / (th1 - th0));
                    } });
  }
  for (const auto& [big, small, v0, v1, orientation] :
       { std::make_tuple(6.0, 2.0, -2.5, 2.0, 1),
         std::make_tuple(17.0, 3.0, kPi, 1.5 * kPi, -1) }) {
    TorusBand b;
    b.frame = kTilted;
    b.major_radius = big;
    b.minor_radius = small;
    b.tube_start = v0;
    b.tube_end = v1;
    b.angle_start = 2;
    b.angle_span = 5;
    b.orientation = orientation;
    out.push_back(
        { orientation > 0 ? "torus band with saddle part" : "concave fillet quarter", b,
          [=](double s, double t) {
            const double v = v0 + t * (v1 - v0);
            return Vector3d(b.frame.origin + small * std::sin(v) * b.frame.z() +
                            (big + small * std::cos(v)) *
                                radial(b.frame, b.angle_start + s * b.angle_span));
          },
          [=](const Vector3d& p) {
            const Vector3d q = b.frame.toLocal(p);
            const double v = std::atan2(q.z(), std::hypot(q.x(), q.y()) - big);
            return Vector2d(wrapTo(std::atan2(q.y(), q.x()), b.angle_start) / b.angle_span,
                            wrapTo(v, v0) / (v1 - v0));
          } });
  }
  return out;
}

/// Area of the part of the map's image with s in [s0, s1], t in [t0, t1], by triangles.
double
triangulatedArea(const Case& c, double s0, double s1, double t0, double t1, int n)
{
  double area = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double sa = s0 + (s1 - s0) * i / n, sb = s0 + (s1 - s0) * (i + 1) / n;
      const double ta = t0 + (t1 - t0) * j / n, tb = t0 + (t1 - t0) * (j + 1) / n;
      const Vector3d p00 = c.at(sa, ta), p10 = c.at(sb, ta), p01 = c.at(sa, tb),
                     p11 = c.at(sb, tb);
      area += 0.5 * ((p10 - p00).cross(p11 - p00).norm() + (p11 - p00).cross(p01 - p00).norm());
    }
  return area;
}

class GeneratorCurvedPatch : public ::testing::TestWithParam<Case>
{
};

TEST_P(GeneratorCurvedPatch, AreaMatchesATriangulation)
{
  const Case& c = GetParam();
  EXPECT_NO_THROW(validatePatch(c.patch));
  EXPECT_NEAR(patchArea(c.patch), triangulatedArea(c, 0, 1, 0, 1, 600),
              2e-5 * patchArea(c.patch));
  // The map really covers the patch (and only it, as far as the trim test can tell).
  for (double s : { 0.0, 0.3, 1.0 })
    for (double t : { 0.0, 0.5, 1.0 })
      EXPECT_TRUE(patchContains(c.patch, c.at(s, t), 1e-9)) << s << " " << t;
}

TEST_P(GeneratorCurvedPatch, SamplesAreAreaUniform)
{
  const Case& c = GetParam();
  constexpr int kSamples = 40000, kCells = 4;
  Random random(3);
  std::vector<int> counts(kCells * kCells, 0);
  for (int i = 0; i < kSamples; ++i) {
    const Vector2d st = c.params(samplePatch(c.patch, random).position);
    ASSERT_GE(st.minCoeff(), -1e-9);
    ASSERT_LE(st.maxCoeff(), 1 + 1e-9);
    ++counts[std::min(int(st(0) * kCells), kCells - 1) * kCells +
             std::min(int(st(1) * kCells), kCells - 1)];
  }
  const double total = patchArea(c.patch);
  for (int a = 0; a < kCells; ++a)
    for (int b = 0; b < kCells; ++b) {
      const double cell = triangulatedArea(c, double(a) / kCells, double(a + 1) / kCells,
                                           double(b) / kCells, double(b + 1) / kCells, 100);
      const double expected = kSamples * cell / total;
      EXPECT_NEAR(counts[a * kCells + b], expected, 5 * std::sqrt(expected) + 1)
          << c.name << " cell " << a << "," << b;
    }
}

TEST_P(GeneratorCurvedPatch, SamplesLieOnTheCarrierWithOrientedNormals)
{
  const Case& c = GetParam();
  const hps::Primitive carrier = carrierPrimitive(c.patch);
  EXPECT_EQ(hps::typeOf(carrier), patchType(c.patch));
  const hps::PrimitiveType expected =
      std::holds_alternative<CylinderBand>(c.patch) ? hps::PrimitiveType::Cylinder
      : std::holds_alternative<ConeBand>(c.patch)   ? hps::PrimitiveType::Cone
      : std::holds_alternative<SphereZone>(c.patch) ? hps::PrimitiveType::Sphere
                                                    : hps::PrimitiveType::Torus;
  EXPECT_EQ(patchType(c.patch), expected);
  const int sign = orientationSign(c.patch);
  Random random(9);
  const Eigen::AlignedBox3d bounds = patchBounds(c.patch, Eigen::Isometry3d::Identity());
  for (int i = 0; i < 2000; ++i) {
    const SurfaceSample s = samplePatch(c.patch, random);
    EXPECT_LT(hps::distance(carrier, s.position), 1e-12 * 20);
    EXPECT_GT(sign * s.normal.dot(hps::normalAt(carrier, s.position)), 1 - 1e-12);
    EXPECT_TRUE(patchContains(c.patch, s.position, 1e-12));
    EXPECT_TRUE(bounds.exteriorDistance(s.position) < 1e-3) << c.name;
  }
}

TEST_P(GeneratorCurvedPatch, TrimTestRejectsPointsBeyondTheTrim)
{
  const Case& c = GetParam();
  const hps::Primitive carrier = carrierPrimitive(c.patch);
  // Just past the trimmed edge in t (on the carrier), and off the surface.
  const Vector3d inside = c.at(0.5, 0.5);
  EXPECT_TRUE(patchContains(c.patch, inside, 1e-9));
  EXPECT_FALSE(patchContains(c.patch, inside + 1e-3 * hps::normalAt(carrier, inside), 1e-6));
  const Vector3d edge = c.at(0.5, 1.0), before = c.at(0.5, 0.99);
  const Vector3d beyond = hps::project(carrier, edge + 2 * (edge - before));
  const bool closes_at_pole = std::holds_alternative<SphereZone>(c.patch) ||
                              (std::holds_alternative<ConeBand>(c.patch) &&
                               std::get<ConeBand>(c.patch).radius_at_max == 0);
  if (!closes_at_pole) {
    EXPECT_FALSE(patchContains(c.patch, beyond, 1e-6)) << c.name;
  }
  // Past the azimuth range (all cases but the full cones have one).
  const Vector3d side = c.at(1.0, 0.5), before_side = c.at(0.99, 0.5);
  if (!std::holds_alternative<ConeBand>(c.patch)) {
    EXPECT_FALSE(
        patchContains(c.patch, hps::project(carrier, side + 2 * (side - before_side)), 1e-6))
        << c.name;
  }
}

INSTANTIATE_TEST_SUITE_P(Types, GeneratorCurvedPatch, ::testing::ValuesIn(cases()),
                         [](const auto& info) {
                           std::string n = info.param.name;
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch)))
                               ch = '_';
                           return n;
                         });

TEST(GeneratorPlanarFace, SamplesItsRegionWithTheFrameNormal)
{
  PlanarFace f{ kTilted,
                Region2d{ rectangle(-4, -2, 4, 2), { Circle2d{ Vector2d(1, 0), 1 } } } };
  const hps::Primitive carrier = carrierPrimitive(f);
  ASSERT_EQ(hps::typeOf(carrier), hps::PrimitiveType::Plane);
  EXPECT_TRUE(std::get<hps::Plane>(carrier).normal.isApprox(kTilted.z()));
  EXPECT_NEAR(patchArea(f), 32 - kPi, 1e-12);
  Random random(4);
  for (int i = 0; i < 1000; ++i) {
    const SurfaceSample s = samplePatch(f, random);
    EXPECT_LT(hps::distance(carrier, s.position), 1e-12);
    EXPECT_EQ(s.normal, kTilted.z());
    EXPECT_EQ(s.curvatures, Vector2d::Zero());
    const Vector3d q = kTilted.toLocal(s.position);
    EXPECT_GT((q.head<2>() - Vector2d(1, 0)).norm(), 1);
  }
  EXPECT_FALSE(patchContains(f, kTilted.toWorld(Vector3d(1, 0, 0)), 1e-9)); // in the hole
  EXPECT_TRUE(patchContains(f, kTilted.toWorld(Vector3d(-3, 1, 1e-10)), 1e-9));
  EXPECT_FALSE(patchContains(f, kTilted.toWorld(Vector3d(-3, 1, 1e-3)), 1e-9)); // off the plane
}

TEST(GeneratorTrimmedPatch, CurvaturesFollowTheOrientation)
{
  Random random(5);
  CylinderBand shaft;
  shaft.radius = 2;
  EXPECT_EQ(samplePatch(shaft, random).curvatures, Vector2d(0, 0.5));
  shaft.orientation = -1;
  EXPECT_EQ(samplePatch(shaft, random).curvatures, Vector2d(-0.5, 0));
  SphereZone cup;
  cup.radius = 4;
  cup.orientation = -1;
  EXPECT_EQ(samplePatch(cup, random).curvatures, Vector2d(-0.25, -0.25));
  // A torus on its outer equator: (1/(R + r), 1/r); on the inner equator: saddle.
  TorusBand t;
  t.major_radius = 3;
  t.minor_radius = 1;
  t.tube_start = -1e-9;
  t.tube_end = 1e-9;
  EXPECT_TRUE(samplePatch(t, random).curvatures.isApprox(Vector2d(0.25, 1), 1e-6));
  t.tube_start = kPi - 1e-9;
  t.tube_end = kPi + 1e-9;
  EXPECT_TRUE(samplePatch(t, random).curvatures.isApprox(Vector2d(-0.5, 1), 1e-6));
}

TEST(GeneratorTrimmedPatch, ConeCarrierHasItsApexWhereTheRadiusVanishes)
{
  ConeBand c;
  c.frame = kTilted;
  c.z_min = 1;
  c.z_max = 3;
  c.radius_at_min = 4;
  c.radius_at_max = 2; // narrowing upwards: apex above, axis pointing down into the cone
  const auto cone = std::get<hps::Cone>(carrierPrimitive(c));
  EXPECT_TRUE(cone.apex.isApprox(kTilted.toWorld(Vector3d(0, 0, 5)), 1e-12));
  EXPECT_TRUE(cone.axis_dir.isApprox(-kTilted.z(), 1e-12));
  EXPECT_NEAR(cone.half_angle, kPi / 4, 1e-12);
}

TEST(GeneratorTrimmedPatch, MalformedPatchesAreRejected)
{
  CylinderBand c;
  c.radius = 0;
  EXPECT_THROW(validatePatch(c), std::logic_error);
  c.radius = 1;
  c.z_max = c.z_min;
  EXPECT_THROW(validatePatch(c), std::logic_error);
  c.z_max = 1;
  c.orientation = 0;
  EXPECT_THROW(validatePatch(c), std::logic_error);
  ConeBand k;
  k.radius_at_max = k.radius_at_min;
  EXPECT_THROW(validatePatch(k), std::logic_error);
  SphereZone s;
  s.z_max = 2;
  EXPECT_THROW(validatePatch(s), std::logic_error);
  TorusBand t;
  t.major_radius = 1;
  t.minor_radius = 2; // spindle torus
  EXPECT_THROW(validatePatch(t), std::logic_error);
  t.major_radius = 3;
  t.angle_span = 7;
  EXPECT_THROW(validatePatch(t), std::logic_error);
  PlanarFace empty{ Frame(), Region2d{ Circle2d{ Vector2d::Zero(), 1 },
                                       { Circle2d{ Vector2d::Zero(), 1 } } } };
  EXPECT_THROW(validatePatch(empty), std::logic_error);
}

TEST(GeneratorTrimmedPatch, AngleRangesWrap)
{
  EXPECT_TRUE(angleInRange(-3.0, 3.0, 1.0, 0)); // -3 = 3.28 - 2 pi
  EXPECT_FALSE(angleInRange(2.9, 3.0, 1.0, 0));
  EXPECT_TRUE(angleInRange(2.9, 3.0, 1.0, 0.2));
  EXPECT_TRUE(angleInRange(123.0, 0, kTwoPi, 0));
}

TEST(GeneratorTrimmedPatch, BoundsOfACircularFaceAreExact)
{
  // A disc of radius 2 whose normal is tilted: its extent along each axis is 2 sqrt(1 - n_i^2).
  PlanarFace disc{ kTilted, Region2d{ Circle2d{ Vector2d::Zero(), 2 }, {} } };
  const Eigen::AlignedBox3d b = patchBounds(disc, Eigen::Isometry3d::Identity());
  const Vector3d n = kTilted.z();
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(b.max()(i) - kTilted.origin(i), 2 * std::sqrt(1 - n(i) * n(i)), 1e-12);
}

} // namespace
