// One primitive or two (core/description_length.h): compareSplit on sheets bent or not, with
// and without noise, and its shortcut when the whole costs no more than any split could.
#include <pcl_hierarchical_seg/core/description_length.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace {

/// A sheet of nx by ny points at spacing h in the x-y plane, bent about the line x = 0 by
/// `bend` radians (the half x > 0 tilts up), exact normals; `noise` along the normal.
/// Points with x < 0 come first.
hps::PointData
bentSheet(int nx, int ny, double h, double bend, double noise)
{
  hps::PointData data;
  std::mt19937 rng(3);
  std::normal_distribution<double> gauss(0.0, noise > 0 ? noise : 1.0);
  for (int side = 0; side < 2; ++side)
    for (int i = 0; i < nx / 2; ++i)
      for (int j = 0; j < ny; ++j) {
        const double s = (i + 0.5) * h; // distance from the bend
        const double a = side == 0 ? 0.0 : bend;
        const Eigen::Vector3d along(side == 0 ? -1.0 : std::cos(a), 0, std::sin(a));
        const Eigen::Vector3d normal(-std::sin(a), 0, std::cos(a));
        data.positions.push_back(s * along + Eigen::Vector3d(0, j * h, 0) +
                                 (noise > 0 ? gauss(rng) : 0.0) * normal);
        data.normals.push_back(normal);
      }
  return data;
}

hps::DescriptionLengthOptions
options(double noise)
{
  hps::DescriptionLengthOptions o;
  o.noise_level = noise;
  return o;
}

hps::SplitComparison
compareHalves(const hps::PointData& data, const hps::DescriptionLengthOptions& o)
{
  std::vector<hps::PointIndex> all(data.size());
  for (std::size_t i = 0; i < all.size(); ++i)
    all[i] = static_cast<hps::PointIndex>(i);
  return hps::compareSplit(data, all.data(), all.size(), all.size() / 2, o);
}

} // namespace

TEST(DescriptionLength, AFlatNoiseFreeSheetStaysWhole)
{
  const hps::PointData data = bentSheet(40, 40, 0.01, 0.0, 0.0);
  const hps::DescriptionLengthOptions o = options(0.0); // the floor: 2.5e-4
  const hps::SplitComparison c = compareHalves(data, o);
  EXPECT_FALSE(c.splitIsBetter());
  // The parts' figure is their least (prices and plane parameters, residual 0; the strided
  // sample of 1,024 points halved): where compareSplit no longer fits them, and what the
  // fits would give up to round-off.
  const double least = 2 * (o.segment_cost + 0.5 * 4 * std::log(512.0));
  EXPECT_NEAR(c.parts, least, 1e-9);
  EXPECT_LE(c.whole, least);
}

TEST(DescriptionLength, ABentSheetSplitsAtItsBend)
{
  for (const double noise : { 0.0, 2e-4 }) {
    const hps::PointData data = bentSheet(40, 40, 0.01, 20 * M_PI / 180, noise);
    const hps::SplitComparison c = compareHalves(data, options(noise));
    EXPECT_TRUE(c.splitIsBetter())
        << "noise " << noise << ": whole " << c.whole << ", parts " << c.parts;
  }
}

TEST(DescriptionLength, ANoisyFlatSheetStaysWholeAfterFittingItsHalves)
{
  const double noise = 2e-3;
  const hps::PointData data = bentSheet(40, 40, 0.01, 0.0, noise);
  const hps::DescriptionLengthOptions o = options(noise);
  const hps::SplitComparison c = compareHalves(data, o);
  EXPECT_FALSE(c.splitIsBetter()) << "whole " << c.whole << ", parts " << c.parts;
  // Fitted: the residuals (about one noise level a point) are far above the least.
  EXPECT_GT(c.parts, 2 * (o.segment_cost + 0.5 * 4 * std::log(512.0)) + 100);
}

TEST(DescriptionLength, PartsOfAFacesWorthPayTheirDiscountedSegmentCost)
{
  // Fitted parts (a bent sheet's halves) and unfitted ones (a flat sheet's, at their least):
  // with both halves over face_part_points the second half costs face_part_cost of a segment,
  // in the DL and in the least alike; one point short of it, the whole price.
  for (const double bend : { 20 * M_PI / 180, 0.0 }) {
    const hps::PointData data = bentSheet(40, 40, 0.01, bend, 0.0);
    const hps::DescriptionLengthOptions full = options(0.0);
    hps::DescriptionLengthOptions faces = full;
    faces.face_part_points = 800; // each half holds 800 points
    faces.face_part_cost = 0.25;
    hps::DescriptionLengthOptions short_of = faces;
    short_of.face_part_points = 801;
    const hps::SplitComparison a = compareHalves(data, full);
    const hps::SplitComparison b = compareHalves(data, faces);
    const hps::SplitComparison c = compareHalves(data, short_of);
    EXPECT_NEAR(a.parts - b.parts, 0.75 * full.segment_cost, 1e-9) << "bend " << bend;
    EXPECT_EQ(c.parts, a.parts) << "bend " << bend;
    EXPECT_EQ(b.whole, a.whole);
  }
}
