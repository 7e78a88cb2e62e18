// Tests of the tangent joins' boundary placement (core/tangent_boundaries.h): a boundary
// left anywhere in the band where two tangent primitives lie within the noise of each other
// goes to the tangent line, whatever the fits' bias; creases, two pieces of one surface and
// clean clouds are left alone; the input order does not matter.
#include <pcl_hierarchical_seg/core/segmentation_pipeline.h>
#include <pcl_hierarchical_seg/core/tangent_boundaries.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>

#include "labelled_edges.h"
#include "pipeline_fixtures.h"

using namespace hps_test;

namespace {
constexpr double kRadius = 0.5, kSigma = 0.01;

/// The true labels, with the top plane grown `into` (arc length) over the fillet: where a
/// boundary stays when both primitives explain the points past it.
std::vector<std::uint32_t>
topGrownIntoFillet(const Roof& edge, double radius, double into)
{
  std::vector<std::uint32_t> labels = edge.truth;
  for (std::size_t p = 0; p < labels.size(); ++p) {
    const Eigen::Vector3d& x = edge.data.positions[p];
    if (labels[p] == 1 && std::atan2(x.x(), x.z() + radius) * radius < into)
      labels[p] = 0;
  }
  return labels;
}

hps::TangentBoundaryOptions
noiseOf(double sigma)
{
  hps::TangentBoundaryOptions options;
  options.noise_level = sigma;
  return options;
}
} // namespace

/// A boundary moved 0.05 into the fillet of a noisy rounded edge (the band of the top plane
/// and the fillet, where their offset t^2 / (2 r) is under half a noise level: |t| < 0.07),
/// then placed with the fillet's radius off by `bias`: the points off their face before and
/// after.
struct Placed
{
  std::size_t before = 0, after = 0;
  hps::TangentBoundaryResult result;
  bool side_kept = true; ///< no side-plane point took the top's label (no pair of theirs)
};

Placed
misplacedAndPlaced(std::uint64_t seed, double bias)
{
  std::mt19937_64 rng(seed);
  const Roof edge = roundedEdge(rng, kRadius, 1.0, kSigma, 1500);
  const hps::NeighbourGraph graph = tenNeighbourGraph(edge.data.positions);
  std::vector<std::uint32_t> labels = topGrownIntoFillet(edge, kRadius, 0.05);
  Placed r;
  r.before = wrongLabels(labels, edge.truth);
  r.result = hps::placeTangentBoundaries(edge.data, graph, roundedEdgePrimitives(kRadius, bias),
                                         labels, noiseOf(kSigma));
  r.after = wrongLabels(labels, edge.truth);
  for (std::size_t p = 0; p < labels.size(); ++p)
    r.side_kept = r.side_kept && !(edge.truth[p] == 2 && labels[p] == 0);
  return r;
}

// The boundary comes back to the tangent line; the noise leaves a few points either side.
TEST(TangentBoundaries, AMisplacedTangentBoundaryGoesToTheTangentLine)
{
  const Placed r = misplacedAndPlaced(311, 0.0);
  std::printf("points off their face: %zu before, %zu after (%zu pairs placed, %zu moved)\n",
              r.before, r.after, r.result.pairs, r.result.moved);
  ASSERT_GT(r.before, 100u);
  EXPECT_LT(2 * r.after, r.before); // 148 -> 51 when written
  EXPECT_GE(r.result.pairs, 1u);
  EXPECT_TRUE(r.side_kept); // a pair hands out only its own two labels
}

// A fillet fitted half a noise level too large: the offset is then c t^2 + b, its band still
// symmetric about the tangent line.
TEST(TangentBoundaries, ABiasedFitStillPutsTheBoundaryOnTheTangentLine)
{
  const Placed r = misplacedAndPlaced(311, 0.5 * kSigma);
  std::printf("biased fillet: %zu before, %zu after\n", r.before, r.after);
  EXPECT_LT(2 * r.after, r.before); // 148 -> 48 when written
  EXPECT_TRUE(r.side_kept);
}

// Two planes meeting at a crease: the distances tell its sides apart, and its offset is not
// free of the noise, so the pair is no tangent join and nothing moves, however wrong the
// boundary. At a right angle the misplaced points lie outside any band; at 20 degrees the
// boundary is moved 0.01 (a noise level) past the crease, inside the band (the offset
// x sin 20 under half a noise level up to x = 0.015), where without the tangency test the
// pass moves them (checked by admitting any angle: 75 points move).
TEST(TangentBoundaries, ACreaseIsLeftAlone)
{
  std::mt19937_64 rng(313);
  const Roof edge = roundedEdge(rng, 0.0, 1.0, kSigma, 1500); // no fillet: a sharp edge
  const hps::NeighbourGraph graph = tenNeighbourGraph(edge.data.positions);
  const auto primitives = roundedEdgePrimitives(0.0);
  std::vector<std::uint32_t> labels = edge.truth;
  for (std::size_t p = 0; p < labels.size(); ++p)
    if (labels[p] == 2 && edge.data.positions[p].z() > -0.05)
      labels[p] = 0;
  const std::vector<std::uint32_t> before = labels;
  const hps::TangentBoundaryResult r = hps::placeTangentBoundaries(
      edge.data, graph, { primitives[0], primitives[1], primitives[2] }, labels,
      noiseOf(kSigma));
  EXPECT_EQ(r.moved, 0u);
  EXPECT_EQ(labels, before);

  // z = 0 for x < 0, z = -x tan 20 beyond; labels 0 and 1, 1 starting at x = 0.01.
  const double slope = std::tan(20 * kPi / 180);
  const Eigen::Vector3d down = Eigen::Vector3d(slope, 0, 1).normalized();
  std::normal_distribution<double> noise(0.0, kSigma);
  hps::PointData shallow;
  std::vector<std::uint32_t> sides;
  for (int i = -40; i < 40; ++i)
    for (int j = 0; j < 60; ++j) {
      const double x = (i + 0.5) * 0.005, y = j * 0.005;
      const Eigen::Vector3d n = x < 0 ? Eigen::Vector3d::UnitZ() : down;
      shallow.positions.push_back(Eigen::Vector3d(x, y, x < 0 ? 0.0 : -x * slope) +
                                  noise(rng) * n);
      sides.push_back(x < 0.01 ? 0 : 1);
    }
  hps::Plane flat, tilted;
  flat.normal = Eigen::Vector3d::UnitZ();
  flat.d = 0;
  tilted.normal = down;
  tilted.d = 0;
  const hps::NeighbourGraph shallow_graph = tenNeighbourGraph(shallow.positions);
  const std::vector<std::uint32_t> shallow_before = sides;
  EXPECT_EQ(hps::placeTangentBoundaries(shallow, shallow_graph, { flat, tilted }, sides,
                                        noiseOf(kSigma))
                .moved,
            0u);
  EXPECT_EQ(sides, shallow_before);
}

// Two pieces of one plane: every point lies in their band, so neither side has unambiguous
// points and there is no middle to find; and without a noise level nothing is done.
TEST(TangentBoundaries, PiecesOfOneSurfaceAndCleanCloudsAreLeftAlone)
{
  std::mt19937_64 rng(314);
  const Roof edge = roundedEdge(rng, kRadius, 1.0, kSigma, 1000);
  const hps::NeighbourGraph graph = tenNeighbourGraph(edge.data.positions);
  auto primitives = roundedEdgePrimitives(kRadius);
  primitives.push_back(primitives[0]); // label 3: the top plane's other half
  std::vector<std::uint32_t> labels = edge.truth;
  for (std::size_t p = 0; p < labels.size(); ++p)
    if (labels[p] == 0 && edge.data.positions[p].x() < -0.5)
      labels[p] = 3;
  const std::vector<std::uint32_t> split = labels;
  hps::placeTangentBoundaries(edge.data, graph, primitives, labels, noiseOf(kSigma));
  for (std::size_t p = 0; p < labels.size(); ++p)
    if (split[p] == 3 || edge.data.positions[p].x() < -0.2) {
      EXPECT_EQ(labels[p], split[p]) << "point " << p;
    }

  std::vector<std::uint32_t> grown = topGrownIntoFillet(edge, kRadius, 0.05);
  const std::vector<std::uint32_t> unchanged = grown;
  EXPECT_EQ(hps::placeTangentBoundaries(edge.data, graph, roundedEdgePrimitives(kRadius), grown,
                                        noiseOf(0.0))
                .moved,
            0u);
  EXPECT_EQ(grown, unchanged);
  const hps::NeighbourGraph empty;
  EXPECT_EQ(hps::placeTangentBoundaries(edge.data, empty, roundedEdgePrimitives(kRadius), grown,
                                        noiseOf(kSigma))
                .moved,
            0u);
}

TEST(TangentBoundaries, SameLabelsInAnyInputOrder)
{
  std::mt19937_64 rng(315);
  const Roof edge = roundedEdge(rng, kRadius, 1.0, kSigma, 800);
  const std::vector<std::uint32_t> grown = topGrownIntoFillet(edge, kRadius, 0.05);
  const auto placed = [&](const std::vector<std::size_t>& order) {
    return relabelledInOrder(edge, grown, order,
                             [&](const hps::PointData& data, const hps::NeighbourGraph& graph,
                                 std::vector<std::uint32_t>& labels) {
                               hps::placeTangentBoundaries(data, graph,
                                                           roundedEdgePrimitives(kRadius),
                                                           labels, noiseOf(kSigma));
                             });
  };
  std::vector<std::size_t> order(edge.data.size());
  std::iota(order.begin(), order.end(), 0);
  const std::vector<std::uint32_t> reference = placed(order);
  EXPECT_NE(reference, grown);
  std::shuffle(order.begin(), order.end(), rng);
  EXPECT_EQ(placed(order), reference);
}

// In the pipeline: the noisy pipe elbow's legs had grown into its bends (0.850 mIoU without
// the pass when written, 0.886 with it); a clean part's labels do not change.
TEST(TangentBoundaries, InThePipelineANoisyElbowGainsAndACleanPartIsUntouched)
{
  hps::SegmentationParameters off, on;
  off.tangent_boundaries = false;
  const auto noisy = hps_test::generatedPart("pipe_elbow", 30000, 0.002);
  const hps_test::TwoRuns n = hps_test::runBoth(noisy, off, on);
  std::printf("[pipe_elbow, 30k, 0.2 %% noise] mIoU without %.3f, with %.3f\n", n.miou_a,
              n.miou_b);
  EXPECT_GT(n.miou_b, n.miou_a + 0.03);
  const auto clean = hps_test::generatedPart("rounded_box", 30000, 0.0);
  const hps_test::TwoRuns c = hps_test::runBoth(clean, off, on);
  EXPECT_EQ(c.a.segmentation.labels, c.b.segmentation.labels);
}
