// Tests of Algorithm 2 (core/boundary_refinement.h): a jagged boundary between two planes is
// straightened; the local variant touches only the clusters it is given.
#include <pcl_hierarchical_seg/core/boundary_refinement.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numeric>
#include <random>

#include "labelled_edges.h"
#include "primitive_sampling.h"

using namespace hps_test;

namespace {
/// A roof: two planes meeting at a 60-degree ridge along the x axis, points of the first
/// plane at y < 0 and of the second at y > 0.
Roof
roof(std::mt19937_64& rng, int per_side)
{
  Roof r;
  const double slope = std::tan(kPi / 6);
  for (int side = 0; side < 2; ++side)
    for (int i = 0; i < per_side; ++i) {
      const double x = uniform(rng, 0, 2), t = uniform(rng, 0, 1);
      const double y = side ? t : -t;
      r.data.positions.emplace_back(x, y, -slope * std::abs(y));
      r.data.normals.push_back(Eigen::Vector3d(0, side ? slope : -slope, 1).normalized());
      r.truth.push_back(static_cast<std::uint32_t>(side));
    }
  return r;
}
} // namespace

TEST(BoundaryRefinement, StraightensAJaggedBoundary)
{
  std::mt19937_64 rng(101);
  Roof r = roof(rng, 800);
  const hps::NeighbourGraph graph = tenNeighbourGraph(r.data.positions);
  // Jag the boundary: points within 0.15 of the ridge take the other side's label at random.
  std::vector<std::uint32_t> labels = r.truth;
  std::size_t wrong_before = 0;
  for (std::size_t p = 0; p < labels.size(); ++p)
    if (std::abs(r.data.positions[p].y()) < 0.15 && uniform(rng, 0, 1) < 0.5) {
      labels[p] = 1 - labels[p];
      ++wrong_before;
    }
  ASSERT_GT(wrong_before, 50u);
  std::vector<std::uint32_t> strided = labels;
  const hps::BoundaryRefinementResult result = hps::refineBoundaries(r.data, graph, labels, {});
  // Fitting each side on an even stride of 64 of its ~800 points moves the same points.
  hps::BoundaryRefinementOptions few;
  few.max_fit_points = 64;
  hps::refineBoundaries(r.data, graph, strided, few);
  EXPECT_EQ(strided, labels);
  std::size_t wrong_after = 0;
  for (std::size_t p = 0; p < labels.size(); ++p)
    wrong_after += labels[p] != r.truth[p] && std::abs(r.data.positions[p].y()) > 1e-9;
  EXPECT_EQ(wrong_after, 0u) << "from " << wrong_before;
  EXPECT_TRUE(result.converged);
  EXPECT_LE(result.rounds, 4);
}

TEST(BoundaryRefinement, SliversDissolveAndTheLocalVariantStaysLocal)
{
  std::mt19937_64 rng(102);
  Roof r = roof(rng, 600);
  const hps::NeighbourGraph graph = tenNeighbourGraph(r.data.positions);
  std::vector<std::uint32_t> labels = r.truth;
  // Two points of side 0 form their own cluster 2: no primitive fits them, so they dissolve.
  labels[0] = labels[1] = 2;
  std::vector<std::uint32_t> global = labels;
  hps::refineBoundaries(r.data, graph, global, {});
  EXPECT_EQ(std::count(global.begin(), global.end(), 2u), 0);
  // Only clusters 0 and 2 may change: no point of cluster 1 moves, and none moves into it.
  std::vector<std::uint32_t> local = labels;
  const std::vector<bool> movable = { true, false, true };
  hps::refineBoundaries(r.data, graph, local, {}, &movable);
  for (std::size_t p = 0; p < labels.size(); ++p)
    EXPECT_EQ(local[p] == 1u, labels[p] == 1u);
  EXPECT_EQ(std::count(local.begin(), local.end(), 2u), 0);
  EXPECT_EQ(hps::adjacentLabels(graph, r.truth, 0), (std::vector<std::uint32_t>{ 1 }));
}

// Points on the ridge itself lie on both planes: which is nearer is round-off. A fragment of
// ridge points must dissolve the same way whatever the scale and the order of the input:
// every one of them to the lower label (the tie rule), none by the last bit of a distance.
TEST(BoundaryRefinement, RidgePointsTieToTheLowerLabelWhateverTheScaleOrOrder)
{
  // Mirror images of each other, so that the two planes' fits and each ridge point's two
  // distances are equal but for round-off.
  std::mt19937_64 rng(103);
  Roof r = roof(rng, 600);
  for (std::size_t i = 0; i < 600; ++i) {
    const Eigen::Vector3d& p = r.data.positions[i];
    r.data.positions[600 + i] = Eigen::Vector3d(p.x(), -p.y(), p.z());
    const Eigen::Vector3d& n = r.data.normals[i];
    r.data.normals[600 + i] = Eigen::Vector3d(n.x(), -n.y(), n.z());
  }
  const std::size_t sides = r.data.size();
  for (int i = 0; i < 40; ++i) { // the fragment: points on the ridge line y = 0, z = 0
    r.data.positions.emplace_back(0.05 * i, 0, 0);
    r.data.normals.push_back(Eigen::Vector3d::UnitZ());
    r.truth.push_back(2);
  }
  const auto refined = [&](double scale, const std::vector<std::size_t>& order) {
    hps::PointData d;
    std::vector<std::uint32_t> labels;
    for (std::size_t i : order) {
      d.positions.push_back(scale * r.data.positions[i]);
      d.normals.push_back(r.data.normals[i]);
      labels.push_back(r.truth[i]);
    }
    const hps::NeighbourGraph graph = tenNeighbourGraph(d.positions);
    hps::BoundaryRefinementOptions o;
    o.min_segment_points = 50;     // the 40 ridge points are a fragment
    o.tie_distance = 1e-9 * scale; // in length units
    hps::refineBoundaries(d, graph, labels, o);
    std::vector<std::uint32_t> back(order.size());
    for (std::size_t i = 0; i < order.size(); ++i)
      back[order[i]] = labels[i];
    return back;
  };
  std::vector<std::size_t> order(r.data.size());
  std::iota(order.begin(), order.end(), 0);
  const std::vector<std::uint32_t> reference = refined(1.0, order);
  for (std::size_t p = sides; p < reference.size(); ++p)
    EXPECT_EQ(reference[p], 0u) << "ridge point " << p - sides;
  for (std::size_t p = 0; p < sides; ++p)
    EXPECT_EQ(reference[p], r.truth[p]);
  EXPECT_EQ(refined(1000.0 / 3.0, order), reference);
  std::shuffle(order.begin(), order.end(), rng);
  EXPECT_EQ(refined(1.0, order), reference);
}

// Under noise, the nearest primitive is a biased judge at a tangent-continuous join: a fillet
// point pushed outwards by its noise lies nearer the faces' planes (which pass outside the
// fillet), so plain nearest-primitive moves strip the fillet of its outer points, its refit
// radius shrinks, and the next round strips more. A move must beat the point's own primitive
// by the noise the two segments' fits show (margin_factor times the smaller RMS).
TEST(BoundaryRefinement, AMarginOfTheSegmentsNoiseKeepsANoisyFilletFromShrinking)
{
  std::mt19937_64 rng(104);
  const Roof edge = roundedEdge(rng, 0.5, 1.0, 0.01, 1500);
  const hps::NeighbourGraph graph = tenNeighbourGraph(edge.data.positions);
  const auto wrongAfter = [&](std::vector<std::uint32_t> labels, double margin_factor) {
    hps::BoundaryRefinementOptions o;
    o.margin_factor = margin_factor;
    hps::refineBoundaries(edge.data, graph, labels, o);
    std::size_t wrong = 0;
    for (std::size_t p = 0; p < labels.size(); ++p)
      wrong += labels[p] != edge.truth[p];
    return wrong;
  };
  // From the true labels, the nearest primitive strips the fillet; the margin keeps it.
  const std::size_t plain = wrongAfter(edge.truth, 0.0);
  const std::size_t kept = wrongAfter(edge.truth, 1.0);
  // A cut that gave the fillet's first 0.4 (of 0.79, along the surface) to the top plane:
  // beyond the noise, the points are clearly nearer the cylinder, and the margin still lets
  // them go back, up to where the two primitives are within the noise of each other.
  std::vector<std::uint32_t> overgrown = edge.truth;
  std::size_t wrong_before = 0;
  for (std::size_t p = 0; p < overgrown.size(); ++p) {
    const Eigen::Vector3d& x = edge.data.positions[p];
    if (edge.truth[p] == 1 && 0.5 * std::atan2(x.x(), x.z() + 0.5) < 0.4) {
      overgrown[p] = 0;
      ++wrong_before;
    }
  }
  const std::size_t recovered = wrongAfter(overgrown, 1.0);
  const std::size_t recovered_plain = wrongAfter(overgrown, 0.0);
  std::cout << "points off their true face (of " << edge.truth.size()
            << "), from the truth: nearest primitive " << plain << ", with the noise margin "
            << kept << "; from an overgrown top plane (" << wrong_before
            << " wrong): nearest primitive " << recovered_plain << ", with the margin "
            << recovered << "\n";
  EXPECT_GT(plain, 200u);
  EXPECT_LT(10 * kept, plain);
  EXPECT_LT(2 * recovered, wrong_before);
  EXPECT_LT(recovered, recovered_plain);
}
