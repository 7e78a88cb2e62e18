// Tests of Algorithm 1 (core/hierarchical_clustering.h): the engine against a naive oracle
// that recomputes every arc cost from scratch each step, determinism, components.
#include <pcl_hierarchical_seg/core/cluster_statistics.h>
#include <pcl_hierarchical_seg/core/component_bridges.h>
#include <pcl_hierarchical_seg/core/hierarchical_clustering.h>
#include <pcl_hierarchical_seg/core/primitive_selection.h>

#include <gtest/gtest.h>

#include <cmath>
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
  int tier;   ///< 0 inside a superpoint, 1 an arc of U, 2 a bridge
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
/// With `superpoints`, a pair of clusters joined by an arc of U inside one superpoint goes
/// before every other pair (ClusteringOptions::superpoints).
std::vector<Merge>
naiveAlgorithmOne(const hps::PointData& data, const hps::NeighbourGraph& graph,
                  double floor_rms, const std::vector<std::uint32_t>& superpoints = {})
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
    // (low, high) -> tier: 0 inside a superpoint, 1 an arc of U, 2 a bridge.
    std::map<std::pair<hps::NodeId, hps::NodeId>, int> arcs;
    for (std::size_t i = 0; i < n; ++i)
      for (const hps::PointIndex* j = graph.begin(i); j != graph.end(i); ++j)
        if (owner[i] != owner[*j]) {
          const int tier = !superpoints.empty() && superpoints[i] == superpoints[*j] ? 0 : 1;
          auto [at, fresh] = arcs.emplace(
              std::make_pair(std::min(owner[i], owner[*j]), std::max(owner[i], owner[*j])),
              tier);
          if (!fresh)
            at->second = std::min(at->second, tier);
        }
    for (const auto& [i, j] : bridges)
      if (owner[i] != owner[j])
        arcs.emplace(std::make_pair(std::min(owner[i], owner[j]), std::max(owner[i], owner[j])),
                     2);
    bool found = false;
    Merge best{};
    for (const auto& [ends, tier] : arcs) {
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
                     tier,
                     bendOf(data, alive[ends.first], alive[ends.second]),
                     std::max(anchor_a, anchor_b),
                     std::min(anchor_a, anchor_b) };
      if (!found || std::tie(m.tier, m.cost, m.bend, m.far_anchor, m.near_anchor, m.high,
                             m.low) < std::tie(best.tier, best.cost, best.bend, best.far_anchor,
                                               best.near_anchor, best.high, best.low)) {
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

/// The tree makes the oracle's merges, in the oracle's order and at its costs.
void
expectOracleMerges(const hps::ClusterTree& tree, const std::vector<Merge>& oracle)
{
  ASSERT_EQ(tree.nodeCount(), 2 * oracle.size() + 1);
  for (std::size_t m = 0; m < oracle.size(); ++m) {
    const hps::NodeId node = tree.nodeOfMerge(m);
    const auto kids = tree.children(node);
    ASSERT_EQ(std::min(kids[0], kids[1]), oracle[m].low) << "merge " << m;
    ASSERT_EQ(std::max(kids[0], kids[1]), oracle[m].high) << "merge " << m;
    ASSERT_NEAR(tree.mergeCost(node), oracle[m].cost, 1e-12 * (1 + oracle[m].cost))
        << "merge " << m;
  }
}
} // namespace

namespace {
/// Superpoints for a test: cells of a grid of side `cell`, so that some cells hold two
/// pieces of surface that no arc inside the cell joins.
std::vector<std::uint32_t>
gridCells(const hps::PointData& data, double cell)
{
  std::map<std::tuple<long, long, long>, std::uint32_t> ids;
  std::vector<std::uint32_t> label(data.size());
  for (std::size_t i = 0; i < data.size(); ++i) {
    const Eigen::Vector3d& p = data.positions[i];
    const auto key = std::make_tuple(std::lround(std::floor(p.x() / cell)),
                                     std::lround(std::floor(p.y() / cell)),
                                     std::lround(std::floor(p.z() / cell)));
    label[i] = ids.emplace(key, static_cast<std::uint32_t>(ids.size())).first->second;
  }
  return label;
}
} // namespace

// Reference mode, without superpoints and with them. With them, the first phase contracts
// each superpoint piece on its own queue (on one thread or two) and then numbers the merges
// as one global queue would have made them: merge for merge the oracle's either way.
TEST(HierarchicalClustering, MatchesTheNaiveAlgorithmMergeForMerge)
{
  std::mt19937_64 rng(91);
  const Sample s = smallPart(rng, 50);
  const hps::NeighbourGraph graph = graphOf(s.data, 6);
  hps::ClusteringOptions options = hps::ClusteringOptions::reference();
  options.cost_floor_rms = 1e-9;
  for (const double cell : { 0.0, 0.35 })
    for (const int threads : { 1, 2 }) {
      SCOPED_TRACE(cell > 0 ? "superpoints" : "no superpoints");
      options.superpoints = cell > 0 ? gridCells(s.data, cell) : std::vector<std::uint32_t>{};
      options.threads = threads;
      const hps::ClusterTree tree = hps::buildClusterTree(s.data, graph, options);
      const std::vector<Merge> oracle =
          naiveAlgorithmOne(s.data, graph, options.cost_floor_rms, options.superpoints);
      ASSERT_EQ(oracle.size(), s.data.size() - 1);
      expectOracleMerges(tree, oracle);
      if (cell > 0) {
        // Not trivial: many merges inside superpoints, many between them.
        std::size_t inside = 0;
        for (const Merge& m : oracle)
          inside += m.tier == 0;
        EXPECT_GT(inside, s.data.size() / 2);
        EXPECT_LT(inside, s.data.size() - 10);
      }
    }
}

// The fast default (lazy keys, sampled fits), without superpoints and with them: the same
// tree on one thread and on two; with them, each superpoint piece is one subtree made before
// any merge between pieces.
TEST(HierarchicalClustering, IsDeterministicAndSuperpointPiecesAreSubtreesMadeFirst)
{
  std::mt19937_64 rng(96);
  const Sample s = smallPart(rng, 150);
  const hps::NeighbourGraph graph = graphOf(s.data, 8);
  hps::ClusteringOptions options;
  options.cost_floor_rms = 1e-6;
  hps::ClusterTree a;
  for (const double cell : { 0.0, 0.2 }) {
    options.superpoints = cell > 0 ? gridCells(s.data, cell) : std::vector<std::uint32_t>{};
    options.threads = 2;
    a = hps::buildClusterTree(s.data, graph, options);
    options.threads = 1;
    const hps::ClusterTree b = hps::buildClusterTree(s.data, graph, options);
    for (hps::NodeId n = 0; n < a.nodeCount(); ++n) {
      ASSERT_EQ(a.children(n), b.children(n));
      ASSERT_EQ(a.mergeCost(n), b.mergeCost(n));
    }
  }
  // Pieces: points joined by arcs of U inside one superpoint (union-find).
  const std::size_t n = s.data.size();
  std::vector<std::size_t> owner(n);
  for (std::size_t i = 0; i < n; ++i)
    owner[i] = i;
  const auto find = [&](std::size_t x) {
    while (owner[x] != x)
      x = owner[x] = owner[owner[x]];
    return x;
  };
  for (std::size_t i = 0; i < n; ++i)
    for (const hps::PointIndex* j = graph.begin(i); j != graph.end(i); ++j)
      if (options.superpoints[i] == options.superpoints[*j])
        owner[find(i)] = find(*j);
  std::map<std::size_t, std::size_t> piece_size;
  for (std::size_t i = 0; i < n; ++i)
    ++piece_size[find(i)];
  std::size_t inside_merges = 0;
  for (const auto& [piece, size] : piece_size)
    inside_merges += size - 1;
  ASSERT_GT(piece_size.size(), 10u);
  // Every merge among the first `inside_merges` stays inside one piece; the piece's top
  // node holds exactly its points.
  std::size_t tops = 0;
  for (std::size_t m = 0; m < inside_merges; ++m) {
    const hps::NodeId node = a.nodeOfMerge(m);
    const hps::PointSpan pts = a.points(node);
    const std::size_t piece = find(*pts.begin());
    for (hps::PointIndex p : pts)
      ASSERT_EQ(find(p), piece) << "merge " << m << " leaves its superpoint piece";
    tops += pts.size() == piece_size[piece];
  }
  std::size_t multi = 0;
  for (const auto& [piece, size] : piece_size)
    multi += size > 1;
  EXPECT_EQ(tops, multi);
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

// The fast default's cost floor: a union that a plane fits within cost_floor_rms costs 0 and
// is a plane, its curved fits skipped, even where a cylinder would fit it closer still (a few
// points of a noise-free cylinder); one the plane misses takes the simplest curved type within
// the floor, the richer ones not fitted. The root of the patch is a cylinder.
TEST(HierarchicalClustering, UnionsAPlaneFitsWithinTheFloorArePlanes)
{
  std::mt19937_64 rng(17);
  Pose pose;
  const Sample s = sampleCylinder(pose, 0.4, 1.0, kPi, 900, rng); // noise-free
  const hps::NeighbourGraph graph = graphOf(s.data, 8);
  hps::ClusteringOptions options; // sampled fits, lazy keys
  options.cost_floor_rms = 2e-3;
  options.normal_weight = 0;
  const hps::ClusterTree tree = hps::buildClusterTree(s.data, graph, options);
  std::size_t floored = 0, curved_above = 0;
  for (hps::NodeId n = static_cast<hps::NodeId>(s.data.size()); n < tree.nodeCount(); ++n) {
    if (!tree.hasPrimitive(n))
      continue;
    const hps::PointSpan pts = tree.points(n);
    const hps::PointSubset subset = hps::PointSubset::of(s.data, pts.begin(), pts.size());
    const hps::PrimitiveFit plane = hps::fitWithResidual(hps::PrimitiveType::Plane, subset);
    const double floor2 = options.cost_floor_rms * options.cost_floor_rms * pts.size();
    if (plane.ok() && plane.residual <= 0.5 * floor2) {
      ++floored;
      EXPECT_EQ(tree.mergeCost(n), 0.0);
      EXPECT_EQ(tree.type(n), hps::PrimitiveType::Plane) << pts.size() << " points";
    } else if (plane.ok() && plane.residual > floor2 &&
               tree.type(n) != hps::PrimitiveType::Plane) {
      ++curved_above; // fitted: a cylinder explains what the plane does not
      // The simplest type within the floor, not the lowest of round-off residuals. (Unions of
      // up to sample_size points are fitted on all of them: the same fits here.)
      if (pts.size() <= options.sample_size) {
        int simplest = -1;
        for (int t = 1; t < hps::kPrimitiveTypeCount && simplest < 0; ++t) {
          const hps::PrimitiveFit f =
              hps::fitWithResidual(static_cast<hps::PrimitiveType>(t), subset);
          if (f.ok() && f.residual <= floor2)
            simplest = t;
        }
        if (simplest >= 0) {
          EXPECT_EQ(static_cast<int>(tree.type(n)), simplest) << pts.size() << " points";
        }
      }
    }
  }
  EXPECT_GT(floored, 100u);     // many small nodes below the floor
  EXPECT_GT(curved_above, 10u); // and curved ones above it (at cost 0 too: noise-free)
  EXPECT_EQ(tree.type(tree.root()), hps::PrimitiveType::Cylinder);
}
