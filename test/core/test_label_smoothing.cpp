// Tests of the boundary smoothing (core/label_smoothing.h): at a noisy tangent join, where a
// point's own distances decide its side little better than a coin, the cuts place the
// boundary by its neighbourhood's evidence; exact boundaries and the input order do not
// change the result.
#include <pcl_hierarchical_seg/core/label_smoothing.h>
#include <pcl_hierarchical_seg/core/segmentation_pipeline.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <numeric>
#include <random>

#include "labelled_edges.h"
#include "pipeline_fixtures.h"

using namespace hps_test;

namespace {
/// Each point's nearest primitive: the labels a point's own distances give.
std::vector<std::uint32_t>
nearestLabels(const hps::PointData& data, const std::vector<std::optional<hps::Primitive>>& p)
{
  std::vector<std::uint32_t> labels(data.size());
  for (std::size_t i = 0; i < data.size(); ++i) {
    double best = 1e300;
    for (std::uint32_t l = 0; l < p.size(); ++l) {
      const double d = hps::distance(*p[l], data.positions[i]);
      if (d < best) {
        best = d;
        labels[i] = l;
      }
    }
  }
  return labels;
}

} // namespace

TEST(LabelSmoothing, PlacesANoisyTangentBoundaryByItsNeighbourhood)
{
  std::mt19937_64 rng(211);
  constexpr double radius = 0.5, sigma = 0.01;
  const Roof edge = roundedEdge(rng, radius, 1.0, sigma, 1500);
  const auto primitives = roundedEdgePrimitives(radius);
  const hps::NeighbourGraph graph = tenNeighbourGraph(edge.data.positions);
  const std::vector<std::uint32_t> nearest = nearestLabels(edge.data, primitives);
  std::vector<std::uint32_t> smoothed = nearest;
  hps::LabelSmoothingOptions options;
  options.noise_level = sigma;
  const hps::LabelSmoothingResult result =
      hps::smoothLabels(edge.data, graph, primitives, smoothed, options);
  const std::size_t before = wrongLabels(nearest, edge.truth);
  const std::size_t after = wrongLabels(smoothed, edge.truth);
  std::cout << "points off their true face (of " << edge.truth.size() << "): nearest primitive "
            << before << ", smoothed " << after << " (" << result.moved << " moves, "
            << result.sweeps << " sweeps)\n";
  ASSERT_GT(before, 300u);          // the tangent joins are ambiguous within the noise
  EXPECT_LT(3 * after, 2 * before); // 693 -> 329 when written
  EXPECT_GT(result.moved, 0u);
  EXPECT_LE(result.sweeps, options.max_sweeps);
}

// The angle between a point's normal and each primitive's tells the sides of a tangent join
// apart to first order in the distance from the tangent line (the distances only to second
// order): with normals tilted by 3 degrees of noise, far fewer points stay on the wrong side.
TEST(LabelSmoothing, NormalsSharpenATangentBoundary)
{
  std::mt19937_64 rng(215);
  constexpr double radius = 0.5, sigma = 0.01, tilt_deg = 3.0;
  const Roof edge = roundedEdge(rng, radius, 1.0, sigma, 1500);
  const auto primitives = roundedEdgePrimitives(radius);
  const hps::NeighbourGraph graph = tenNeighbourGraph(edge.data.positions);
  std::normal_distribution<double> tilt(0.0, tilt_deg * kPi / 180.0);
  std::vector<Eigen::Vector3d> normals = edge.data.normals;
  for (Eigen::Vector3d& n : normals)
    n = (n + Eigen::Vector3d(tilt(rng), tilt(rng), tilt(rng))).normalized();
  const std::vector<std::uint32_t> nearest = nearestLabels(edge.data, primitives);
  hps::LabelSmoothingOptions options;
  options.noise_level = sigma;
  std::vector<std::uint32_t> by_distance = nearest, with_angles = nearest;
  hps::smoothLabels(edge.data, graph, primitives, by_distance, options);
  options.normals = &normals;
  options.normal_sigma = 2 * tilt_deg * kPi / 180.0;
  hps::smoothLabels(edge.data, graph, primitives, with_angles, options);
  const std::size_t wrong_distance = wrongLabels(by_distance, edge.truth);
  const std::size_t wrong_angles = wrongLabels(with_angles, edge.truth);
  std::cout << "points off their true face: distances " << wrong_distance
            << ", distances and angles " << wrong_angles << "\n";
  EXPECT_LT(2 * wrong_angles, wrong_distance);
  // Normals of the wrong size are ignored, not read past their end.
  std::vector<Eigen::Vector3d> short_normals(normals.begin(), normals.begin() + 10);
  options.normals = &short_normals;
  std::vector<std::uint32_t> ignored = nearest;
  hps::smoothLabels(edge.data, graph, primitives, ignored, options);
  EXPECT_EQ(ignored, by_distance);
}

TEST(LabelSmoothing, LeavesExactBoundariesAndFarPointsAlone)
{
  // A noise-free rounded edge labelled by its faces, smoothed as if its noise level were
  // 0.002: away from the tangent lines every point lies on its own primitive and beyond the
  // truncation of the others, so no arc price outweighs its data.
  std::mt19937_64 rng(212);
  constexpr double radius = 0.5;
  const Roof edge = roundedEdge(rng, radius, 1.0, 0.0, 1000);
  const hps::NeighbourGraph graph = tenNeighbourGraph(edge.data.positions);
  std::vector<std::uint32_t> labels = edge.truth;
  hps::LabelSmoothingOptions options;
  options.noise_level = 0.002; // as a noisy cloud would measure it
  hps::smoothLabels(edge.data, graph, roundedEdgePrimitives(radius), labels, options);
  // Within the noise level of the tangent lines both primitives explain a point: the few
  // that move there are all the change.
  std::size_t moved = 0;
  for (std::size_t p = 0; p < labels.size(); ++p)
    if (labels[p] != edge.truth[p]) {
      ++moved;
      const Eigen::Vector3d& x = edge.data.positions[p];
      const double from_top = std::abs(x.x()), from_side = std::abs(x.z() + radius);
      EXPECT_LT(std::min(from_top, from_side), 0.1 * radius) << "point " << p;
    }
  EXPECT_LT(moved * 20, labels.size());
}

TEST(LabelSmoothing, SameLabelsInAnyInputOrder)
{
  std::mt19937_64 rng(213);
  constexpr double radius = 0.5, sigma = 0.01;
  const Roof edge = roundedEdge(rng, radius, 1.0, sigma, 800);
  const auto primitives = roundedEdgePrimitives(radius);
  hps::LabelSmoothingOptions options;
  options.noise_level = sigma;
  const std::vector<std::uint32_t> nearest = nearestLabels(edge.data, primitives);
  const auto smoothed = [&](const std::vector<std::size_t>& order) {
    return relabelledInOrder(edge, nearest, order,
                             [&](const hps::PointData& data, const hps::NeighbourGraph& graph,
                                 std::vector<std::uint32_t>& labels) {
                               hps::smoothLabels(data, graph, primitives, labels, options);
                             });
  };
  std::vector<std::size_t> order(edge.data.size());
  std::iota(order.begin(), order.end(), 0);
  const std::vector<std::uint32_t> reference = smoothed(order);
  std::shuffle(order.begin(), order.end(), rng);
  EXPECT_EQ(smoothed(order), reference);
}

TEST(LabelSmoothing, WithoutANoiseLevelOrAMatchingGraphNothingChanges)
{
  std::mt19937_64 rng(214);
  const Roof edge = roundedEdge(rng, 0.5, 1.0, 0.01, 300);
  const auto primitives = roundedEdgePrimitives(0.5);
  const hps::NeighbourGraph graph = tenNeighbourGraph(edge.data.positions);
  const std::vector<std::uint32_t> nearest = nearestLabels(edge.data, primitives);
  std::vector<std::uint32_t> labels = nearest;
  hps::LabelSmoothingOptions options; // noise_level 0
  EXPECT_EQ(hps::smoothLabels(edge.data, graph, primitives, labels, options).moved, 0u);
  EXPECT_EQ(labels, nearest);
  options.noise_level = 0.01;
  const hps::NeighbourGraph empty;
  EXPECT_EQ(hps::smoothLabels(edge.data, empty, primitives, labels, options).moved, 0u);
  EXPECT_EQ(labels, nearest);
  // Unlabelled points neither move nor pull their neighbours.
  labels.assign(labels.size(), hps::kUnlabelled);
  EXPECT_EQ(hps::smoothLabels(edge.data, graph, primitives, labels, options).moved, 0u);
  // Nor among labelled ones: every third point unlabelled stays so, and no labelled point
  // loses its label, while the others' boundaries still move.
  labels = nearest;
  for (std::size_t p = 0; p < labels.size(); p += 3)
    labels[p] = hps::kUnlabelled;
  const std::vector<std::uint32_t> holed = labels;
  EXPECT_GT(hps::smoothLabels(edge.data, graph, primitives, labels, options).moved, 0u);
  for (std::size_t p = 0; p < labels.size(); ++p)
    EXPECT_EQ(labels[p] == hps::kUnlabelled, holed[p] == hps::kUnlabelled) << "point " << p;
}

// In the pipeline: a noisy part's tangent joins (rounded_box: six faces, twelve quarter
// cylinders and eight sphere octants, all tangent-continuous) gain, and a clean part's labels
// do not change.
TEST(LabelSmoothing, InThePipelineANoisyPartsTangentJoinsGainAndACleanPartIsUntouched)
{
  hps::SegmentationParameters off, on;
  off.boundary_smoothing = 0;
  const auto noisy = hps_test::generatedPart("rounded_box", 30000, 0.002);
  const hps_test::TwoRuns n = hps_test::runBoth(noisy, off, on);
  std::printf(
      "[rounded_box, 30k, 0.2 %% noise] mIoU without the cuts %.3f (%zu segments), with "
      "%.3f (%zu)\n",
      n.miou_a, n.a.segmentation.segments.size(), n.miou_b, n.b.segmentation.segments.size());
  EXPECT_GT(n.miou_b, n.miou_a + 0.05); // 0.577 -> 0.835 when written
  const auto clean = hps_test::generatedPart("rounded_box", 30000, 0.0);
  const hps_test::TwoRuns c = hps_test::runBoth(clean, off, on);
  EXPECT_EQ(c.a.segmentation.labels, c.b.segmentation.labels);
}
