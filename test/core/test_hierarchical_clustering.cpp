// Tests of Algorithm 1 (core/hierarchical_clustering.h): the engine against a naive oracle
// that recomputes every arc cost from scratch each step, determinism, components.
#include <pcl_hierarchical_seg/core/cluster_statistics.h>
#include <pcl_hierarchical_seg/core/component_bridges.h>
#include <pcl_hierarchical_seg/core/hierarchical_clustering.h>
#include <pcl_hierarchical_seg/core/primitive_selection.h>

#include <gtest/gtest.h>

#include <map>
#include <set>
#include <tuple>

#include "primitive_sampling.h"

using namespace hps_test;

namespace {
/// Two planes meeting at an edge and a cylinder piece beside them, with a little noise.
Sample
smallPart(std::mt19937_64& rng, int per_patch)
{
  Sample s;
  auto append = [&](const Sample& part) {
    for (std::size_t i = 0; i < part.data.size(); ++i)
      s.add(part.data.positions[i], part.data.normals[i], part.data.curvatures[i]);
  };
  Pose a;
  append(samplePlane(a, 1.0, per_patch, rng));
  Pose b;
  b.rotation = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  b.translation = Eigen::Vector3d(0, 0.5, 0.5);
  append(samplePlane(b, 1.0, per_patch, rng));
  Pose c;
  c.translation = Eigen::Vector3d(1.2, 0, -0.5);
  append(sampleCylinder(c, 0.4, 1.0, kPi, per_patch, rng));
  s.addNoise(1e-3, rng);
  return s;
}

struct Merge
{
  hps::NodeId low, high;
  double cost;
  bool bridge;
  float bend; ///< the tie-break: 1 - cos of the angle between the mean normals, to 1e-3
  std::uint64_t far_anchor, near_anchor; ///< then the clusters' least place keys
};

float
bendOf(const hps::PointData& data, const std::set<hps::PointIndex>& a,
       const std::set<hps::PointIndex>& b)
{
  Eigen::Vector3d na = Eigen::Vector3d::Zero(), nb = Eigen::Vector3d::Zero();
  for (hps::PointIndex p : a)
    na += data.normals[p];
  for (hps::PointIndex p : b)
    nb += data.normals[p];
  const double d = 1.0 - na.dot(nb) / (na.norm() * nb.norm());
  return static_cast<float>(std::round(std::max(0.0, d) * 1e3) * 1e-3);
}

/// Algorithm 1 as printed, with nothing clever: every step recomputes the cost of every
/// arc between the current clusters and contracts the least by the engine's tie rule.
std::vector<Merge>
naiveAlgorithmOne(const hps::PointData& data, const hps::NeighbourGraph& graph,
                  double floor_rms)
{
  const std::size_t n = data.size();
  std::map<hps::NodeId, std::set<hps::PointIndex>> alive;
  std::vector<hps::NodeId> owner(n);
  for (std::size_t i = 0; i < n; ++i) {
    alive[static_cast<hps::NodeId>(i)] = { static_cast<hps::PointIndex>(i) };
    owner[i] = static_cast<hps::NodeId>(i);
  }
  std::vector<hps::PointIndex> component;
  const std::size_t count = hps::connectedComponents(graph, component);
  const auto bridges = hps::componentBridges(data.positions, component, count);
  const std::vector<std::uint64_t> keys = hps::placeKeys(data.positions);
  std::vector<Merge> merges;
  hps::NodeId next = static_cast<hps::NodeId>(n);
  while (alive.size() > 1) {
    // Arcs between current clusters: ordinary if any edge of U joins them.
    std::map<std::pair<hps::NodeId, hps::NodeId>, bool> arcs; // (low, high) -> bridge
    for (std::size_t i = 0; i < n; ++i)
      for (const hps::PointIndex* j = graph.begin(i); j != graph.end(i); ++j)
        if (owner[i] != owner[*j])
          arcs[{ std::min(owner[i], owner[*j]), std::max(owner[i], owner[*j]) }] = false;
    for (const auto& [i, j] : bridges)
      if (owner[i] != owner[j])
        arcs.emplace(std::make_pair(std::min(owner[i], owner[j]), std::max(owner[i], owner[j])),
                     true);
    bool found = false;
    Merge best{};
    for (const auto& [ends, bridge] : arcs) {
      std::vector<hps::PointIndex> u(alive[ends.first].begin(), alive[ends.first].end());
      u.insert(u.end(), alive[ends.second].begin(), alive[ends.second].end());
      const hps::PointSubset subset = hps::PointSubset::of(data, u.data(), u.size());
      hps::PrimitiveFits fits;
      hps::fitAllPrimitives(subset, hps::kAllPrimitives, fits);
      const int t = hps::lowestResidual(fits);
      double cost = t < 0 ? 0 : fits[t].residual;
      if (cost <= floor_rms * floor_rms * hps::weightSum(subset))
        cost = 0;
      std::uint64_t anchor_a = ~0ull, anchor_b = ~0ull;
      for (hps::PointIndex p : alive[ends.first])
        anchor_a = std::min(anchor_a, keys[p]);
      for (hps::PointIndex p : alive[ends.second])
        anchor_b = std::min(anchor_b, keys[p]);
      const Merge m{ ends.first,
                     ends.second,
                     cost,
                     bridge,
                     bendOf(data, alive[ends.first], alive[ends.second]),
                     std::max(anchor_a, anchor_b),
                     std::min(anchor_a, anchor_b) };
      if (!found ||
          std::tie(m.bridge, m.cost, m.bend, m.far_anchor, m.near_anchor, m.high, m.low) <
              std::tie(best.bridge, best.cost, best.bend, best.far_anchor, best.near_anchor,
                       best.high, best.low)) {
        best = m;
        found = true;
      }
    }
    if (!found)
      break;
    merges.push_back(best);
    std::set<hps::PointIndex> joined = alive[best.low];
    joined.insert(alive[best.high].begin(), alive[best.high].end());
    alive.erase(best.low);
    alive.erase(best.high);
    for (hps::PointIndex p : joined)
      owner[p] = next;
    alive[next++] = std::move(joined);
  }
  return merges;
}

hps::NeighbourGraph
graphOf(const hps::PointData& data, std::size_t k)
{
  return hps::symmetricKnnGraph(hps::bruteForceKnnTable(data.positions, k), k);
}
} // namespace

TEST(HierarchicalClustering, MatchesTheNaiveAlgorithmMergeForMerge)
{
  std::mt19937_64 rng(91);
  const Sample s = smallPart(rng, 50);
  const hps::NeighbourGraph graph = graphOf(s.data, 6);
  hps::ClusteringOptions options = hps::ClusteringOptions::reference();
  options.cost_floor_rms = 1e-9;
  const hps::ClusterTree tree = hps::buildClusterTree(s.data, graph, options);
  const std::vector<Merge> oracle = naiveAlgorithmOne(s.data, graph, options.cost_floor_rms);
  ASSERT_EQ(oracle.size(), s.data.size() - 1);
  ASSERT_EQ(tree.nodeCount(), 2 * s.data.size() - 1);
  for (std::size_t m = 0; m < oracle.size(); ++m) {
    const hps::NodeId node = tree.nodeOfMerge(m);
    const auto kids = tree.children(node);
    ASSERT_EQ(std::min(kids[0], kids[1]), oracle[m].low) << "merge " << m;
    ASSERT_EQ(std::max(kids[0], kids[1]), oracle[m].high) << "merge " << m;
    ASSERT_NEAR(tree.mergeCost(node), oracle[m].cost, 1e-12 * (1 + oracle[m].cost))
        << "merge " << m;
  }
}

TEST(HierarchicalClustering, IsDeterministic)
{
  std::mt19937_64 rng(92);
  const Sample s = smallPart(rng, 120);
  const hps::NeighbourGraph graph = graphOf(s.data, 8);
  hps::ClusteringOptions options;
  options.cost_floor_rms = 1e-6;
  const hps::ClusterTree a = hps::buildClusterTree(s.data, graph, options);
  options.threads = 1;
  const hps::ClusterTree b = hps::buildClusterTree(s.data, graph, options);
  for (hps::NodeId n = 0; n < a.nodeCount(); ++n) {
    ASSERT_EQ(a.children(n), b.children(n));
    ASSERT_EQ(a.mergeCost(n), b.mergeCost(n));
  }
}

TEST(HierarchicalClustering, JoinsComponentsLastThroughBridges)
{
  std::mt19937_64 rng(93);
  Sample s = samplePlane(Pose(), 1.0, 150, rng);
  Pose far;
  far.translation = Eigen::Vector3d(5, 0, 0);
  const Sample other = sampleSphere(far, 0.5, 0, 1.5, 150, rng);
  for (std::size_t i = 0; i < other.data.size(); ++i)
    s.add(other.data.positions[i], other.data.normals[i], other.data.curvatures[i]);
  const hps::NeighbourGraph graph = graphOf(s.data, 8);
  std::vector<hps::PointIndex> component;
  ASSERT_GE(hps::connectedComponents(graph, component), 2u);
  const hps::ClusterTree tree = hps::buildClusterTree(s.data, graph);
  EXPECT_EQ(tree.size(tree.root()), s.data.size());
  EXPECT_TRUE(tree.isBridge(tree.root()));
  // The last merge joins the two patches: each child holds exactly one of them.
  for (hps::NodeId child : tree.children(tree.root())) {
    std::set<bool> sides;
    for (hps::PointIndex p : tree.points(child))
      sides.insert(p >= 150);
    EXPECT_EQ(sides.size(), 1u);
  }
  // Every other merge stays inside a component.
  for (hps::NodeId n = static_cast<hps::NodeId>(s.data.size()); n < tree.root(); ++n)
    EXPECT_FALSE(tree.isBridge(n));
}

TEST(HierarchicalClustering, RejectsBadInput)
{
  hps::PointData empty;
  EXPECT_THROW(hps::buildClusterTree(empty, hps::NeighbourGraph{}), std::invalid_argument);
  std::mt19937_64 rng(94);
  const Sample s = samplePlane(Pose(), 1, 20, rng);
  const hps::NeighbourGraph graph = graphOf(s.data, 4);
  hps::PointData fewer = s.data;
  fewer.positions.pop_back();
  fewer.normals.pop_back();
  fewer.curvatures.pop_back();
  EXPECT_THROW(hps::buildClusterTree(fewer, graph), std::invalid_argument);
  // One point: a tree that is just a leaf.
  hps::PointData one;
  one.positions = { Eigen::Vector3d(1, 2, 3) };
  hps::NeighbourGraph single;
  single.offsets = { 0, 0 };
  const hps::ClusterTree t = hps::buildClusterTree(one, single);
  EXPECT_EQ(t.nodeCount(), 1u);
  EXPECT_EQ(t.root(), 0u);
}
