// The subsample the provisional segmentation of a large cloud runs on
// (core/geometry_subsample.h) and the labels spread back from it.
#include <pcl_hierarchical_seg/core/geometry_subsample.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "pipeline_fixtures.h"

using hps_test::framedGeometry;
using hps_test::generatedPart;

namespace {

/// A path 0 - 1 - ... - (n-1) as a graph.
hps::NeighbourGraph
path(std::size_t n)
{
  hps::NeighbourGraph g;
  g.offsets.push_back(0);
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0)
      g.targets.push_back(static_cast<hps::PointIndex>(i - 1));
    if (i + 1 < n)
      g.targets.push_back(static_cast<hps::PointIndex>(i + 1));
    g.offsets.push_back(g.targets.size());
  }
  return g;
}

} // namespace

TEST(GeometrySubsample, KeepsAnEvenShareOfThePointsAndTheirGeometry)
{
  const auto m = generatedPart("flange", 20000);
  const hps::PointGeometry g = framedGeometry(m.points.positions);
  const hps::GeometrySubsample sub = hps::subsampleGeometry(g, 5000, 10);
  const std::vector<hps::PointIndex>& c = sub.chosen;
  ASSERT_EQ(c.size(), 5000u); // stride 4
  EXPECT_TRUE(std::is_sorted(c.begin(), c.end()));
  EXPECT_EQ(std::adjacent_find(c.begin(), c.end()), c.end());
  const hps::PointGeometry& s = sub.geometry;
  ASSERT_EQ(s.data.size(), c.size());
  ASSERT_EQ(s.graph.size(), c.size());
  for (std::size_t i = 0; i < c.size(); i += 97) {
    EXPECT_EQ(s.data.positions[i], g.data.positions[c[i]]);
    EXPECT_EQ(s.data.normals[i], g.data.normals[c[i]]);
    EXPECT_EQ(s.data.curvatures[i], g.data.curvatures[c[i]]);
    EXPECT_EQ(s.plane_residuals[i], g.plane_residuals[c[i]]);
  }
  EXPECT_EQ(s.noise_level, g.noise_level);
  // A quarter of the points on a surface: about twice the spacing.
  EXPECT_GT(s.spacing, 1.6 * g.spacing);
  EXPECT_LT(s.spacing, 2.4 * g.spacing);
  // Every patch keeps about its share (the Z-order stride is even in space).
  std::vector<double> full(m.patches.size()), kept(m.patches.size());
  for (std::uint32_t l : m.labels)
    full[l] += 1;
  for (hps::PointIndex i : c)
    kept[m.labels[i]] += 1;
  for (std::size_t p = 0; p < full.size(); ++p)
    if (full[p] >= 400) {
      SCOPED_TRACE(p);
      EXPECT_NEAR(kept[p] / full[p], 0.25, 0.05);
    }
  // Not more than asked, and no subsample of a cloud that is small enough.
  EXPECT_EQ(hps::subsampleGeometry(g, 20000, 10).chosen.size(), 20000u);
  EXPECT_LE(hps::subsampleGeometry(g, 6999, 10).chosen.size(), 6999u);
  EXPECT_THROW(hps::subsampleGeometry(g, 1, 10), std::invalid_argument);
}

TEST(GeometrySubsample, TheChoiceDoesNotDependOnScaleOrOffset)
{
  const auto m = generatedPart("stepped_shaft", 12000);
  std::vector<Eigen::Vector3d> moved = m.points.positions;
  for (Eigen::Vector3d& p : moved)
    p = 1000.0 * p + Eigen::Vector3d(3e4, -2e4, 1e4);
  const auto a = hps::subsampleGeometry(framedGeometry(m.points.positions), 3000, 10);
  const auto b = hps::subsampleGeometry(framedGeometry(moved), 3000, 10);
  EXPECT_EQ(a.chosen, b.chosen);
}

TEST(GeometrySubsample, LabelsSpreadToTheNearestChosenPointInHops)
{
  // 0 1 2 3 4 5 6 7 8 | 9 10 (a second component with no chosen point)
  hps::NeighbourGraph g = path(9);
  g.targets.push_back(10);
  g.offsets.push_back(g.targets.size());
  g.targets.push_back(9);
  g.offsets.push_back(g.targets.size());
  const std::vector<std::uint32_t> labels = hps::spreadLabels(g, { 1, 5, 8 }, { 7, 3, 4 });
  // 3 is two hops from both 1 and 5: the earlier chosen point wins; 6 and 7 are nearer 5
  // and 8.
  const std::vector<std::uint32_t> expected = {
    7, 7, 7, 7, 3, 3, 3, 4, 4, hps::kUnlabelled, hps::kUnlabelled
  };
  EXPECT_EQ(labels, expected);
  // A chosen point without a label spreads nothing.
  const std::vector<std::uint32_t> some =
      hps::spreadLabels(path(4), { 0, 3 }, { hps::kUnlabelled, 2 });
  EXPECT_EQ(some, std::vector<std::uint32_t>(4, 2));
  EXPECT_THROW(hps::spreadLabels(path(4), { 0, 3 }, { 1 }), std::invalid_argument);
  EXPECT_THROW(hps::spreadLabels(path(4), { 7 }, { 1 }), std::invalid_argument);
}

// In the pipeline: the provisional segmentation made on a quarter of the points gives the
// final segmentation nearly the quality of the one made on all of them.
TEST(GeometrySubsample, AProvisionalSegmentationOnASubsampleServesTheWholeCloud)
{
  for (const char* name : { "plate_holes", "stepped_shaft" }) {
    SCOPED_TRACE(name);
    const auto m = generatedPart(name, 40000);
    hps::SegmentationParameters all, quarter;
    all.provisional_points = 0;
    quarter.provisional_points = 10000;
    const hps_test::TwoRuns r = hps_test::runBoth(m, all, quarter);
    std::printf("[%s, 40k] provisional pass on all points: %zu segments, mIoU %.3f (%.2f s); "
                "on 10k: %zu, %.3f (%.2f s)\n",
                name, r.a.segmentation.segments.size(), r.miou_a, r.a.timings.primitive_normals,
                r.b.segmentation.segments.size(), r.miou_b, r.b.timings.primitive_normals);
    EXPECT_GE(r.miou_b, r.miou_a - 0.03);
    EXPECT_GE(r.miou_b, 0.9);
    if (std::string(name) == "plate_holes") {
      // The parameter is read: a subsample too small to hold the part's faces gives the final
      // tree other normals (on all points and on 10k, the same provisional faces give the
      // same normals).
      hps::SegmentationParameters tiny;
      tiny.provisional_points = 300;
      const hps::PipelineResult c = hps::runSegmentationPipeline(m.points.positions, tiny);
      EXPECT_NE(r.a.geometry.data.normals, c.geometry.data.normals);
    }
  }
}
