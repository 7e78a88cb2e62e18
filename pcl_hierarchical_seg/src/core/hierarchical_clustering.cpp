#include <pcl_hierarchical_seg/core/cluster_statistics.h>
#include <pcl_hierarchical_seg/core/component_bridges.h>
#include <pcl_hierarchical_seg/core/hierarchical_clustering.h>
#include <pcl_hierarchical_seg/core/primitive_selection.h>

#include <algorithm>
#include <cmath>
#include <omp.h>
#include <queue>
#include <stdexcept>
#include <tuple>

namespace hps {

namespace {
/// An arc of the current graph, as queued.
struct QueuedArc
{
  std::uint8_t tier; ///< 0 inside a superpoint, 1 an arc of U, 2 a bridge: lower goes first
  double cost;       ///< the cost, or (not fresh) a lower bound of it
  float bend;        ///< tie-break: how much the two clusters' mean normals disagree
  std::uint64_t far_anchor, near_anchor; ///< tie-break: the ends' anchors, larger first
  NodeId high, low;                      ///< the two end nodes, high > low
  PrimitiveType type;
  bool has_fit;
  bool fresh; ///< cost is the arc's true cost, not a lower bound

  auto
  key() const
  {
    return std::tie(tier, cost, bend, far_anchor, near_anchor, high, low);
  }
};

/// Priority order: arcs inside superpoints, then the other arcs of U, then bridges; within a
/// tier by cost, then the pair whose mean normals agree best, then by the clusters' anchors
/// (their lexicographically first points: geometry, not input order, decides), then ids.
struct Later
{
  bool
  operator()(const QueuedArc& a, const QueuedArc& b) const
  {
    return a.key() > b.key();
  }
};

constexpr std::uint8_t kSuperpointTier = 0, kGraphTier = 1, kBridgeTier = 2;

struct Neighbour
{
  NodeId node;
  std::uint8_t tier; ///< the lowest tier of the arcs between the two clusters
  double known;      ///< the key the arc is queued with (its cost or a lower bound of it)
};

/// Cost(e) of the union of two clusters, with the type that achieves it.
struct ArcCost
{
  double cost = 0;
  PrimitiveType type = PrimitiveType::Plane;
  bool has_fit = false;
};

/// Per-thread buffers, reused so that an evaluation allocates nothing.
struct Scratch
{
  std::vector<PointIndex> points;
};

class Engine
{
public:
  Engine(const PointData& data, const NeighbourGraph& graph, const ClusteringOptions& options,
         const std::vector<std::uint32_t>* superpoints) :
    data_(data),
    options_(options), n_(data.size()), sampled_(options.sample_size > 0),
    capacity_(options.sample_size)
  {
    const std::size_t nodes = 2 * n_ - 1;
    if (sampled_) {
      samples_.resize(nodes);
      moments_.resize(nodes);
    } else {
      members_.resize(nodes);
    }
    count_.assign(nodes, 0);
    weight_.assign(nodes, 0);
    normal_sum_.assign(nodes, Eigen::Vector3d::Zero());
    anchor_ = placeKeys(data.positions);
    anchor_.resize(nodes, 0);
    rank_.resize(n_);
    for (std::size_t i = 0; i < n_; ++i)
      rank_[i] = sampleRank(anchor_[i]);
    own_cost_.assign(nodes, 0);
    adjacency_.resize(nodes);
    alive_.assign(nodes, false);
    for (std::size_t i = 0; i < n_; ++i) {
      const double w = data.weights.empty() ? 1.0 : data.weights[i];
      if (sampled_) {
        samples_[i] = { static_cast<PointIndex>(i) };
        moments_[i] = PlaneMoments::ofPoint(data.positions[i], w,
                                            data.normals.empty() ? Eigen::Vector3d::Zero()
                                                                 : data.normals[i]);
      } else {
        members_[i] = { static_cast<PointIndex>(i) };
      }
      count_[i] = 1;
      weight_[i] = w;
      if (!data.normals.empty())
        normal_sum_[i] = w * data.normals[i];
      alive_[i] = true;
      for (const PointIndex* j = graph.begin(i); j != graph.end(i); ++j) {
        const bool inside = superpoints && (*superpoints)[i] == (*superpoints)[*j];
        adjacency_[i].push_back({ *j, inside ? kSuperpointTier : kGraphTier, 0.0 });
      }
    }
    std::vector<PointIndex> component;
    const std::size_t count = connectedComponents(graph, component);
    for (const auto& [i, j] : componentBridges(data.positions, component, count)) {
      adjacency_[i].push_back({ j, kBridgeTier, 0.0 });
      adjacency_[j].push_back({ i, kBridgeTier, 0.0 });
    }
    for (auto& list : adjacency_)
      std::sort(list.begin(), list.end(),
                [](const Neighbour& a, const Neighbour& b) { return a.node < b.node; });
    threads_ = options.threads > 0 ? options.threads : omp_get_max_threads();
    scratch_.resize(static_cast<std::size_t>(threads_));
    floor2_ = options.cost_floor_rms * options.cost_floor_rms;
  }

  std::vector<MergeRecord>
  run()
  {
    // The initial arcs join two single points: nothing fits two points, so they cost 0.
    for (std::size_t i = 0; i < n_; ++i)
      for (const Neighbour& nb : adjacency_[i])
        if (nb.node > i)
          push(nb.tier, 0.0, nb.node, static_cast<NodeId>(i), PrimitiveType::Plane, false,
               true);
    std::vector<MergeRecord> merges;
    merges.reserve(n_ - 1);
    const std::size_t report_every = std::max<std::size_t>(1, (n_ - 1) / 100);
    while (!queue_.empty() && merges.size() + 1 < n_) {
      QueuedArc arc = queue_.top();
      queue_.pop();
      if (!alive_[arc.high] || !alive_[arc.low])
        continue; // an end was merged since: the arc now lives on at the new node
      if (!arc.fresh) {
        // A lower bound reached the top: price the arc, and merge only if it still leads.
        const ArcCost c = evaluate(arc.high, arc.low, scratch_[0]);
        arc.cost = std::max(c.cost, 0.0);
        arc.type = c.type;
        arc.has_fit = c.has_fit;
        arc.fresh = true;
        setKnown(arc.high, arc.low, arc.cost);
        if (!queue_.empty() && queue_.top().key() < arc.key()) {
          queue_.push(arc);
          continue;
        }
      }
      merges.push_back(contract(arc, static_cast<NodeId>(n_ + merges.size())));
      if (options_.progress && merges.size() % report_every == 0)
        options_.progress(merges.size(), n_ - 1);
    }
    if (merges.size() + 1 != n_)
      throw std::logic_error("buildClusterTree: the graph with bridges is not connected");
    return merges;
  }

private:
  /// Cost(e) for the union of clusters a and b.
  ArcCost
  evaluate(NodeId a, NodeId b, Scratch& scratch) const
  {
    // The two ends in the order of their anchors, not their ids: sums then run in the same
    // order whatever the input order, so round-off cannot make the tree depend on it.
    if (anchor_[b] < anchor_[a])
      std::swap(a, b);
    ArcCost c;
    if (count_[a] + count_[b] < 3)
      return c; // nothing fits two points: perfectly explained
    std::vector<PointIndex>& buffer = scratch.points;
    double weight_scale = 1.0;
    PrimitiveMask types = options_.primitives;
    double plane_cost = -1;
    if (sampled_) {
      mergeSamples(samples_[a], samples_[b], rank_, capacity_, buffer);
      // The plane is exact from moments; the other types are fitted on the sample.
      if (types & maskOf(PrimitiveType::Plane)) {
        plane_cost = moments_[a].merged(moments_[b]).planeResidual(options_.normal_weight);
        types &= static_cast<PrimitiveMask>(~maskOf(PrimitiveType::Plane));
      }
    } else {
      buffer.clear();
      buffer.insert(buffer.end(), members_[a].begin(), members_[a].end());
      buffer.insert(buffer.end(), members_[b].begin(), members_[b].end());
    }
    const PointSubset subset = PointSubset::of(data_, buffer.data(), buffer.size());
    const double union_weight = weight_[a] + weight_[b];
    if (sampled_ && buffer.size() < count_[a] + count_[b])
      weight_scale = union_weight / weightSum(subset);
    PrimitiveFits fits;
    fitAllPrimitives(subset, types, fits);
    if (options_.normal_weight > 0)
      for (PrimitiveFit& f : fits)
        if (f.ok())
          f.residual += options_.normal_weight * weightedNormalResidual(f.primitive, subset);
    int best = lowestResidual(fits);
    double best_cost = best >= 0 ? fits[best].residual * weight_scale : 0;
    if (plane_cost >= 0 && (best < 0 || plane_cost <= best_cost)) {
      best = static_cast<int>(PrimitiveType::Plane);
      best_cost = plane_cost;
    }
    if (best < 0)
      return c; // degenerate everywhere (collinear, coincident): explained by any fit
    c.type = static_cast<PrimitiveType>(best);
    c.has_fit = true;
    c.cost = best_cost <= floor2_ * union_weight ? 0.0 : best_cost;
    return c;
  }

  /// Queues arc {a, b} (a > b).
  void
  push(std::uint8_t tier, double cost, NodeId a, NodeId b, PrimitiveType type, bool has_fit,
       bool fresh)
  {
    queue_.push({ tier, cost, bend(a, b), std::max(anchor_[a], anchor_[b]),
                  std::min(anchor_[a], anchor_[b]), a, b, type, has_fit, fresh });
  }

  /// 1 - cos of the angle between the clusters' mean normals, rounded to 1e-3 so that
  /// round-off (of the sums, of float input moved far from the origin) cannot decide a tie;
  /// near-parallel normals then tie, and the anchors decide (1 without normals).
  float
  bend(NodeId a, NodeId b) const
  {
    const double la = normal_sum_[a].norm(), lb = normal_sum_[b].norm();
    if (!(la > 0) || !(lb > 0))
      return 1.0f;
    const double d = 1.0 - normal_sum_[a].dot(normal_sum_[b]) / (la * lb);
    return static_cast<float>(std::round(std::max(0.0, d) * 1e3) * 1e-3);
  }

  /// Records the queued key of arc {a, b} on both sides.
  void
  setKnown(NodeId a, NodeId b, double cost)
  {
    for (auto [x, y] : { std::make_pair(a, b), std::make_pair(b, a) }) {
      auto& list = adjacency_[x];
      auto it = std::lower_bound(list.begin(), list.end(), y,
                                 [](const Neighbour& nb, NodeId id) { return nb.node < id; });
      if (it != list.end() && it->node == y)
        it->known = cost;
    }
  }

  /// The union's primitive for the tree, fitted on all points or on the sample.
  PrimitiveFit
  nodeFit(NodeId self, PrimitiveType type) const
  {
    if (sampled_) {
      const std::vector<PointIndex>& s = samples_[self];
      if (type == PrimitiveType::Plane) {
        Eigen::Vector3d hint = Eigen::Vector3d::Zero();
        if (!data_.normals.empty())
          for (PointIndex p : s)
            hint += data_.normals[p];
        PrimitiveFit fit;
        fit.status = FitStatus::Ok;
        fit.primitive = moments_[self].plane(hint);
        fit.residual = moments_[self].planeResidual();
        return fit;
      }
      return fitWithResidual(type, PointSubset::of(data_, s.data(), s.size()));
    }
    const std::vector<PointIndex>& m = members_[self];
    return fitWithResidual(type, PointSubset::of(data_, m.data(), m.size()));
  }

  MergeRecord
  contract(const QueuedArc& arc, NodeId self)
  {
    MergeRecord record;
    // Left is the child with the smaller anchor: the depth-first point order of the tree (and
    // every fit over a node's points) then does not depend on the input's order.
    const bool low_left = anchor_[arc.low] <= anchor_[arc.high];
    record.left = low_left ? arc.low : arc.high;
    record.right = low_left ? arc.high : arc.low;
    record.cost = arc.cost;
    record.bridge = arc.tier == kBridgeTier;
    count_[self] = count_[arc.low] + count_[arc.high];
    weight_[self] = weight_[arc.low] + weight_[arc.high];
    own_cost_[self] = arc.cost;
    normal_sum_[self] = normal_sum_[arc.low] + normal_sum_[arc.high];
    anchor_[self] = std::min(anchor_[arc.low], anchor_[arc.high]);
    record.weight_sum = weight_[self];

    if (sampled_) {
      mergeSamples(samples_[arc.low], samples_[arc.high], rank_, capacity_, samples_[self]);
      const bool low_first = anchor_[arc.low] <= anchor_[arc.high];
      moments_[self] = low_first ? moments_[arc.low].merged(moments_[arc.high])
                                 : moments_[arc.high].merged(moments_[arc.low]);
      for (NodeId dead : { arc.low, arc.high })
        std::vector<PointIndex>().swap(samples_[dead]);
    } else {
      // Members: the larger list absorbs the smaller (each point is copied O(log N) times).
      NodeId big = arc.low, small = arc.high;
      if (members_[big].size() < members_[small].size() ||
          (members_[big].size() == members_[small].size() && anchor_[small] < anchor_[big]))
        std::swap(big, small);
      members_[self] = std::move(members_[big]);
      members_[self].insert(members_[self].end(), members_[small].begin(),
                            members_[small].end());
      std::vector<PointIndex>().swap(members_[small]);
    }
    if (arc.has_fit)
      record.fit = nodeFit(self, arc.type);

    // Adjacency: the union of both lists without the two ends; an arc takes the lower tier of
    // the arcs it replaces. Its lower bound is the larger of the two parent arcs'
    // keys. Every neighbour swaps the two dead ids for the new one (appended: ids grow, so
    // lists stay sorted).
    std::vector<Neighbour>& merged = adjacency_[self];
    const auto& la = adjacency_[arc.low];
    const auto& lb = adjacency_[arc.high];
    merged.reserve(la.size() + lb.size());
    std::size_t ia = 0, ib = 0;
    while (ia < la.size() || ib < lb.size()) {
      Neighbour next;
      if (ib == lb.size() || (ia < la.size() && la[ia].node < lb[ib].node))
        next = la[ia++];
      else if (ia == la.size() || lb[ib].node < la[ia].node)
        next = lb[ib++];
      else {
        next = { la[ia].node, std::min(la[ia].tier, lb[ib].tier),
                 std::max(la[ia].known, lb[ib].known) };
        ++ia;
        ++ib;
      }
      if (next.node != arc.low && next.node != arc.high)
        merged.push_back(next);
    }
    std::vector<Neighbour>().swap(adjacency_[arc.low]);
    std::vector<Neighbour>().swap(adjacency_[arc.high]);
    alive_[arc.low] = alive_[arc.high] = false;
    alive_[self] = true;
    for (Neighbour& nb : merged) {
      nb.known = std::max({ nb.known, own_cost_[self], own_cost_[nb.node] });
      auto& list = adjacency_[nb.node];
      list.erase(std::remove_if(list.begin(), list.end(),
                                [&](const Neighbour& x) {
                                  return x.node == arc.low || x.node == arc.high;
                                }),
                 list.end());
      list.push_back({ self, nb.tier, nb.known });
    }

    if (options_.lazy_updates) {
      for (const Neighbour& nb : merged)
        push(nb.tier, nb.known, self, nb.node, PrimitiveType::Plane, false, false);
      return record;
    }
    // Eager: re-key every arc at the new node now (Algorithm 1, line 9). The unions are
    // independent, so they are evaluated in parallel when there is enough work.
    std::vector<ArcCost> costs(merged.size());
    std::size_t work = 0;
    for (const Neighbour& nb : merged)
      work += std::min(count_[nb.node] + count_[self],
                       sampled_ ? capacity_ * 2 : count_[nb.node] + count_[self]);
    const bool parallel = threads_ > 1 && merged.size() > 1 && work > 20000;
#pragma omp parallel for schedule(dynamic) num_threads(threads_) if (parallel)
    for (std::size_t k = 0; k < merged.size(); ++k)
      costs[k] = evaluate(self, merged[k].node,
                          scratch_[static_cast<std::size_t>(omp_get_thread_num())]);
    for (std::size_t k = 0; k < merged.size(); ++k) {
      merged[k].known = costs[k].cost;
      setKnown(merged[k].node, self, costs[k].cost);
      push(merged[k].tier, costs[k].cost, self, merged[k].node, costs[k].type, costs[k].has_fit,
           true);
    }
    return record;
  }

  const PointData& data_;
  const ClusteringOptions& options_;
  std::size_t n_;
  bool sampled_;
  std::size_t capacity_;
  int threads_ = 1;
  double floor2_ = 0;
  std::vector<std::vector<PointIndex>> members_; ///< every point (exact fits)
  std::vector<std::vector<PointIndex>> samples_; ///< bottom-k samples (sampled fits)
  std::vector<PlaneMoments> moments_;            ///< sampled fits: the exact plane
  std::vector<std::size_t> count_;
  std::vector<double> weight_;
  std::vector<double> own_cost_;            ///< each node's merge cost
  std::vector<Eigen::Vector3d> normal_sum_; ///< sum of w n over each node's points
  std::vector<std::uint64_t> anchor_;       ///< each node's least place key (placeKeys)
  std::vector<std::uint64_t> rank_;         ///< each point's sample rank
  std::vector<std::vector<Neighbour>> adjacency_;
  std::vector<bool> alive_;
  std::vector<Scratch> scratch_;
  std::priority_queue<QueuedArc, std::vector<QueuedArc>, Later> queue_;
};
} // namespace

double
boundingBoxDiagonal(const std::vector<Eigen::Vector3d>& positions)
{
  if (positions.empty())
    return 0;
  Eigen::Vector3d lo = positions.front(), hi = positions.front();
  for (const Eigen::Vector3d& p : positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

ClusterTree
buildClusterTree(const PointData& data, const NeighbourGraph& graph,
                 const ClusteringOptions& options)
{
  if (data.size() == 0)
    throw std::invalid_argument("buildClusterTree: the cloud is empty");
  if (!options.superpoints.empty() && options.superpoints.size() != data.size())
    throw std::invalid_argument("buildClusterTree: one superpoint label per point is needed");
  if (graph.size() != data.size())
    throw std::invalid_argument("buildClusterTree: the graph has " +
                                std::to_string(graph.size()) + " vertices for " +
                                std::to_string(data.size()) + " points");
  const double diagonal =
      options.bbox_diagonal > 0 ? options.bbox_diagonal : boundingBoxDiagonal(data.positions);
  std::vector<MergeRecord> merges;
  if (data.size() > 1)
    merges = Engine(data, graph, options,
                    options.superpoints.empty() ? nullptr : &options.superpoints)
                 .run();
  return ClusterTree(data.size(), std::move(merges), data.weights,
                     diagonal > 0 ? diagonal : 1.0);
}

} // namespace hps
