// Profile splits (core/segment_splitting.h): the exact break searches on known profiles, the
// order of an open arc across the angle's wrap-around, and whole segments under noise: a
// countersink's cone and bore taken as one segment come apart, a bevel and its land too,
// while a true torus and a true cylinder stay whole, in any input order.
#include <pcl_hierarchical_seg/core/segment_splitting.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "primitive_sampling.h"

namespace {

using Eigen::Vector3d;
using hps_test::Pose;
using hps_test::Sample;

// An already ordered profile of points on straight pieces through `corners`, `per_piece`
// points a piece, with Gaussian noise of `noise` across.
hps::SegmentProfile
polyline(const std::vector<Eigen::Vector2d>& corners, int per_piece, double noise)
{
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0, noise > 0 ? noise : 1);
  hps::SegmentProfile profile;
  for (std::size_t c = 0; c + 1 < corners.size(); ++c)
    for (int i = 0; i < per_piece; ++i) {
      const double t = (i + 0.5) / per_piece;
      const Eigen::Vector2d p = corners[c] + t * (corners[c + 1] - corners[c]);
      profile.x.push_back(p.x() + (noise > 0 ? g(rng) : 0.0));
      profile.y.push_back(p.y() + (noise > 0 ? g(rng) : 0.0));
    }
  profile.order.resize(profile.x.size());
  std::iota(profile.order.begin(), profile.order.end(), std::size_t{ 0 });
  return profile;
}

hps::InlierTestOptions
testOptions(double noise)
{
  hps::InlierTestOptions o;
  o.noise_level = noise;
  return o;
}

std::vector<std::uint32_t>
oneLabel(std::size_t n)
{
  return std::vector<std::uint32_t>(n, 0);
}

// The fraction of points whose label's majority truth is their own truth: 1 when every
// found segment lies within one true face.
double
purity(const std::vector<std::uint32_t>& labels, const std::vector<int>& truth)
{
  const std::uint32_t count = hps::labelCount(labels);
  std::vector<std::array<std::size_t, 2>> votes(count, { 0, 0 });
  for (std::size_t p = 0; p < labels.size(); ++p)
    ++votes[labels[p]][static_cast<std::size_t>(truth[p])];
  std::size_t agree = 0;
  for (const auto& v : votes)
    agree += std::max(v[0], v[1]);
  return static_cast<double>(agree) / static_cast<double>(labels.size());
}

// A countersink: the bore (cylinder of radius 3 along z, z in [-5, 0]) and its 45-degree
// cone (radius 3 to 4.5 over z in [0, 1.5]), as one segment; truth 0 the bore, 1 the cone.
Sample
countersink(double noise, std::vector<int>& truth)
{
  std::mt19937_64 rng(11);
  const Pose pose = hps_test::randomPose(rng, 10);
  Pose bore_pose = pose, cone_pose = pose;
  bore_pose.translation = pose.apply(Vector3d(0, 0, -5));
  cone_pose.translation = pose.apply(Vector3d(0, 0, -3)); // the cone's apex
  Sample s = hps_test::sampleCylinder(bore_pose, 3.0, 5.0, 2 * hps_test::kPi, 1800, rng);
  truth.assign(s.data.size(), 0);
  const Sample cone =
      hps_test::sampleCone(cone_pose, hps_test::kPi / 4, 3.0, 4.5, 2 * hps_test::kPi, 900, rng);
  for (std::size_t i = 0; i < cone.data.size(); ++i) {
    s.add(cone.data.positions[i], cone.data.normals[i]);
    truth.push_back(1);
  }
  s.addNoise(noise, rng);
  return s;
}

// A strip of two planes meeting at 20 degrees along the y axis: a land (x in [-5, 0]) and a
// bevel (5 wide, tilted up), 40 long; truth 0 the land, 1 the bevel.
Sample
bevelAndLand(double noise, std::vector<int>& truth)
{
  std::mt19937_64 rng(13);
  const Pose pose = hps_test::randomPose(rng, 10);
  const double a = 20 * hps_test::kPi / 180;
  Sample s;
  for (int i = 0; i < 4000; ++i) {
    const double u = hps_test::uniform(rng, -5, 5), y = hps_test::uniform(rng, 0, 40);
    const bool bevel = u > 0;
    const Vector3d p =
        bevel ? Vector3d(u * std::cos(a), y, u * std::sin(a)) : Vector3d(u, y, 0);
    const Vector3d n = bevel ? Vector3d(-std::sin(a), 0, std::cos(a)) : Vector3d::UnitZ();
    s.add(pose.apply(p), pose.rotate(n));
    truth.push_back(bevel ? 1 : 0);
  }
  s.addNoise(noise, rng);
  return s;
}

} // namespace

TEST(SegmentSplitting, TwoLinesBreakAtTheirCorner)
{
  // Exact pieces: the break is the corner's index, to the point.
  const hps::SegmentProfile exact = polyline({ { 0, 0 }, { 1, 0 }, { 1.5, 1 } }, 300, 0.0);
  const hps::TwoLineBreak b = hps::bestTwoLineBreak(exact, 20);
  EXPECT_EQ(b.at, 300u);
  EXPECT_NEAR(b.residual, 0.0, 1e-12); // round-off of the moments' differences
  // With noise, within a few points of it; and no break when the parts cannot be that large.
  const hps::SegmentProfile noisy = polyline({ { 0, 0 }, { 1, 0 }, { 1.5, 1 } }, 300, 0.01);
  EXPECT_NEAR(static_cast<double>(hps::bestTwoLineBreak(noisy, 20).at), 300.0, 8.0);
  EXPECT_EQ(hps::bestTwoLineBreak(noisy, 301).at, 0u);
}

TEST(SegmentSplitting, ThreeLinesBreakAtAGroovesTwoCorners)
{
  // A groove's wall, floor and wall: both breaks within one step of the search's grid.
  const hps::SegmentProfile groove =
      polyline({ { 0, 1 }, { 0, 0 }, { 1, 0 }, { 1, 1 } }, 400, 0.005);
  const std::size_t steps = 256, grid = (groove.order.size() + steps - 1) / steps;
  const hps::ThreeLineBreaks b = hps::bestThreeLineBreaks(groove, 20, steps);
  EXPECT_NEAR(static_cast<double>(b.at[0]), 400.0, static_cast<double>(grid + 4));
  EXPECT_NEAR(static_cast<double>(b.at[1]), 800.0, static_cast<double>(grid + 4));
  // Two pieces explain it far worse.
  EXPECT_GT(hps::bestTwoLineBreak(groove, 20).residual, 100 * b.residual);
  EXPECT_EQ(hps::bestThreeLineBreaks(groove, 401, steps).at[0], 0u);
}

TEST(SegmentSplitting, AnOpenArcIsOrderedAcrossTheAnglesWrapAround)
{
  // An arc from 150 to 250 degrees about the z axis: atan2 jumps from pi to -pi inside it,
  // and the order must still run from one end of the arc to the other.
  hps::PointData data;
  std::vector<hps::PointIndex> points;
  std::mt19937_64 rng(3);
  for (int i = 0; i < 500; ++i) {
    const double phi = hps_test::uniform(rng, 150, 250) * hps_test::kPi / 180;
    data.positions.emplace_back(5 * std::cos(phi), 5 * std::sin(phi),
                                hps_test::uniform(rng, 0, 3));
    points.push_back(static_cast<hps::PointIndex>(i));
  }
  const hps::SegmentProfile profile = hps::crossSection(data, points, Vector3d::UnitZ());
  ASSERT_EQ(profile.order.size(), points.size());
  const auto angle = [&](std::size_t k) {
    const Vector3d& p = data.positions[points[profile.order[k]]];
    double a = std::atan2(p.y(), p.x()) * 180 / hps_test::kPi;
    return a < 0 ? a + 360 : a;
  };
  const double first = angle(0), last = angle(points.size() - 1);
  EXPECT_NEAR(std::min(first, last), 150.0, 1.0);
  EXPECT_NEAR(std::max(first, last), 250.0, 1.0);
  bool monotonic = true;
  for (std::size_t k = 1; k < points.size(); ++k)
    monotonic =
        monotonic && (first < last ? angle(k) >= angle(k - 1) : angle(k) <= angle(k - 1));
  EXPECT_TRUE(monotonic);
}

TEST(SegmentSplitting, ANoisyCountersinkComesApartIntoItsConeAndBore)
{
  std::vector<int> truth;
  const Sample s = countersink(0.02, truth);
  std::vector<std::uint32_t> labels = oneLabel(s.data.size());
  std::vector<hps::PrimitiveMask> types;
  EXPECT_GE(hps::splitCompositeSegments(s.data, labels, testOptions(0.02), {}, &types), 1u);
  EXPECT_GE(hps::labelCount(labels), 2u);
  EXPECT_GT(purity(labels, truth), 0.97);
  // Each part is judged as a face of a straight profile piece: a cone band may not be
  // refitted as the sphere a narrow band also fits, nor as the torus it came from.
  ASSERT_EQ(types.size(), hps::labelCount(labels));
  for (const hps::PrimitiveMask t : types) {
    EXPECT_TRUE(t & hps::maskOf(hps::PrimitiveType::Cone));
    EXPECT_FALSE(t & hps::maskOf(hps::PrimitiveType::Sphere));
    EXPECT_FALSE(t & hps::maskOf(hps::PrimitiveType::Torus));
  }
}

TEST(SegmentSplitting, ANoisyBevelComesApartFromItsLand)
{
  std::vector<int> truth;
  const Sample s = bevelAndLand(0.05, truth);
  std::vector<std::uint32_t> labels = oneLabel(s.data.size());
  hps::splitCompositeSegments(s.data, labels, testOptions(0.05));
  EXPECT_GE(hps::labelCount(labels), 2u);
  EXPECT_GT(purity(labels, truth), 0.97);
}

TEST(SegmentSplitting, TrueCurvedFacesStayWhole)
{
  std::mt19937_64 rng(17);
  const Pose pose = hps_test::randomPose(rng, 10);
  // A quarter of a torus's tube (a fillet), half a cylinder and a cone's band, noisy.
  std::vector<Sample> faces;
  faces.push_back(hps_test::sampleTorus(pose, 10.0, 3.0, 2 * hps_test::kPi, 0.0,
                                        hps_test::kPi / 2, 3000, rng));
  faces.push_back(hps_test::sampleCylinder(pose, 4.0, 10.0, hps_test::kPi, 2000, rng));
  faces.push_back(hps_test::sampleCone(pose, 0.5, 2.0, 6.0, 2 * hps_test::kPi, 2000, rng));
  for (Sample& face : faces) {
    face.addNoise(0.02, rng);
    std::vector<std::uint32_t> labels = oneLabel(face.data.size());
    std::vector<hps::PrimitiveMask> types;
    EXPECT_EQ(hps::splitCompositeSegments(face.data, labels, testOptions(0.02), {}, &types),
              0u);
    EXPECT_EQ(labels, oneLabel(face.data.size()));
    EXPECT_EQ(types, std::vector<hps::PrimitiveMask>(1, hps::kAllPrimitives));
  }
}

TEST(SegmentSplitting, TheSplitDoesNotDependOnThePointsOrder)
{
  std::vector<int> truth;
  const Sample s = countersink(0.02, truth);
  std::vector<std::uint32_t> labels = oneLabel(s.data.size());
  hps::splitCompositeSegments(s.data, labels, testOptions(0.02));
  // The same points reversed: the same partition (up to the labels' names).
  hps::PointData reversed;
  reversed.positions.assign(s.data.positions.rbegin(), s.data.positions.rend());
  reversed.normals.assign(s.data.normals.rbegin(), s.data.normals.rend());
  std::vector<std::uint32_t> other = oneLabel(s.data.size());
  hps::splitCompositeSegments(reversed, other, testOptions(0.02));
  std::reverse(other.begin(), other.end());
  ASSERT_EQ(hps::labelCount(other), hps::labelCount(labels));
  std::vector<std::uint32_t> rename(hps::labelCount(labels), hps::kUnlabelled);
  std::size_t mismatched = 0;
  for (std::size_t p = 0; p < labels.size(); ++p) {
    if (rename[labels[p]] == hps::kUnlabelled)
      rename[labels[p]] = other[p];
    mismatched += rename[labels[p]] != other[p];
  }
  EXPECT_LE(mismatched, labels.size() / 100); // ties in the profile's order may differ
}

TEST(SegmentSplitting, NothingSplitsWithoutTheDescriptionLength)
{
  std::vector<int> truth;
  const Sample s = countersink(0.02, truth);
  std::vector<std::uint32_t> labels = oneLabel(s.data.size());
  hps::InlierTestOptions o = testOptions(0.02);
  o.use_description_length = false;
  EXPECT_EQ(hps::splitCompositeSegments(s.data, labels, o), 0u);
  EXPECT_EQ(labels, oneLabel(s.data.size()));
}

TEST(SegmentSplitting, APartIsRefittedWithinItsJudgedTypes)
{
  // makeSegmentation's types_of_label, which the pipeline passes the splits' part types:
  // a noisy cone band fitted within {cone} is a cone, and a label the list does not reach,
  // or whose types are empty, gets the free fit.
  std::mt19937_64 rng(19);
  const Pose pose = hps_test::randomPose(rng, 10);
  Sample band =
      hps_test::sampleCone(pose, hps_test::kPi / 4, 3.0, 3.6, 2 * hps_test::kPi, 600, rng);
  band.addNoise(0.02, rng);
  const std::vector<std::uint32_t> labels = oneLabel(band.data.size());
  const hps::SegmentFitOptions free;
  const hps::Segmentation within = hps::makeSegmentation(
      band.data, labels, free, 1.0, {}, 1, { hps::maskOf(hps::PrimitiveType::Cone) });
  ASSERT_EQ(within.segments.size(), 1u);
  ASSERT_TRUE(within.segments[0].fit.ok());
  EXPECT_EQ(within.segments[0].fit.type(), hps::PrimitiveType::Cone);
  const hps::Segmentation unrestricted = hps::makeSegmentation(band.data, labels, free, 1.0);
  // Freely the simplest type that explains the narrow band wins, a sphere: so the cone
  // above is the restriction's doing.
  EXPECT_NE(unrestricted.segments[0].fit.type(), hps::PrimitiveType::Cone);
  for (const std::vector<hps::PrimitiveMask>& types :
       { std::vector<hps::PrimitiveMask>(), std::vector<hps::PrimitiveMask>{ 0 } }) {
    const hps::Segmentation other =
        hps::makeSegmentation(band.data, labels, free, 1.0, {}, 1, types);
    EXPECT_EQ(other.segments[0].fit.type(), unrestricted.segments[0].fit.type());
    EXPECT_DOUBLE_EQ(other.segments[0].fit.residual, unrestricted.segments[0].fit.residual);
  }
}
