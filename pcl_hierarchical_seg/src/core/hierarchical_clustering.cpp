#include <pcl_hierarchical_seg/core/cluster_statistics.h>
#include <pcl_hierarchical_seg/core/component_bridges.h>
#include <pcl_hierarchical_seg/core/hierarchical_clustering.h>
#include <pcl_hierarchical_seg/core/primitive_selection.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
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
  /// The curved fit of the union priceLeader priced last (its residual without the normal
  /// term), for the merge that follows: the node's fit is then not fitted a second time.
  NodeId fitted_high = 0, fitted_low = 0;
  PrimitiveFit fitted;
};

using ArcQueue = std::priority_queue<QueuedArc, std::vector<QueuedArc>, Later>;

/// Where the clusters of the first phase come from: the connected pieces of the superpoints
/// (points joined by arcs of U inside one superpoint), as point lists.
struct Groups
{
  std::vector<std::size_t> first; ///< group g holds points[first[g] .. first[g + 1])
  std::vector<PointIndex> points; ///< ascending within each group
  std::vector<PointIndex> of;     ///< each point's group
};

Groups
superpointGroups(const NeighbourGraph& graph, const std::vector<std::uint32_t>* superpoints)
{
  // The groups are the connected components of U's arcs inside one superpoint, numbered by
  // their smallest point (as connectedComponents() numbers them); without superpoints,
  // single points. A walk on U itself (symmetric), not on a copy of its inside arcs
  // handed to Boost's depth-first search: 0.33 -> 0.05 s at 1M points, the same groups.
  const std::size_t n = graph.size();
  Groups g;
  constexpr PointIndex kUnseen = std::numeric_limits<PointIndex>::max();
  g.of.assign(n, kUnseen);
  std::vector<PointIndex> frontier;
  std::size_t count = 0;
  for (std::size_t start = 0; start < n; ++start) {
    if (g.of[start] != kUnseen)
      continue;
    const PointIndex c = static_cast<PointIndex>(count++);
    g.of[start] = c;
    if (!superpoints)
      continue;
    frontier.assign(1, static_cast<PointIndex>(start));
    while (!frontier.empty()) {
      const PointIndex i = frontier.back();
      frontier.pop_back();
      for (const PointIndex* j = graph.begin(i); j != graph.end(i); ++j)
        if (g.of[*j] == kUnseen && (*superpoints)[*j] == (*superpoints)[i]) {
          g.of[*j] = c;
          frontier.push_back(*j);
        }
    }
  }
  g.first.assign(count + 1, 0);
  for (const PointIndex c : g.of)
    ++g.first[c + 1];
  for (std::size_t k = 0; k < count; ++k)
    g.first[k + 1] += g.first[k];
  g.points.resize(n);
  std::vector<std::size_t> fill(g.first.begin(), g.first.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    g.points[fill[g.of[i]]++] = static_cast<PointIndex>(i);
  return g;
}

class Engine
{
public:
  Engine(const PointData& data, const NeighbourGraph& graph, const ClusteringOptions& options,
         const std::vector<std::uint32_t>* superpoints) :
    data_(data),
    graph_(graph), options_(options), n_(data.size()), sampled_(options.sample_size > 0),
    capacity_(options.sample_size), groups_(superpointGroups(graph, superpoints))
  {
    const std::size_t nodes = 2 * n_ - 1;
    if (sampled_) {
      samples_.resize(n_);
      moments_.resize(n_);
    } else {
      members_.resize(nodes);
    }
    slot_.assign(nodes, 0);
    count_.assign(nodes, 0);
    weight_.assign(nodes, 0);
    normal_sum_.assign(n_, Eigen::Vector3d::Zero());
    anchor_ = placeKeys(data.positions);
    anchor_.resize(nodes, 0);
    rank_.resize(n_);
    for (std::size_t i = 0; i < n_; ++i)
      rank_[i] = sampleRank(anchor_[i]);
    own_cost_.assign(nodes, 0);
    inner_cost_.assign(nodes, 0);
    adjacency_.resize(nodes);
    alive_.assign(nodes, 0);
    threads_ = options.threads > 0 ? options.threads : omp_get_max_threads();
    // Each point's own state only: on every thread (the first writes of ~300 MB at 1M points).
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (std::size_t i = 0; i < n_; ++i) {
      const double w = data.weights.empty() ? 1.0 : data.weights[i];
      slot_[i] = static_cast<PointIndex>(i);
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
      alive_[i] = 1;
    }
    scratch_.resize(static_cast<std::size_t>(threads_));
    floor2_ = options.cost_floor_rms * options.cost_floor_rms;
  }

  std::vector<MergeRecord>
  run()
  {
    merges_.resize(n_ - 1);
    std::vector<NodeId> root(groups_.first.size() - 1);
    const std::size_t inside = contractGroups(root);
    if (options_.progress && inside > 0)
      options_.progress(inside, n_ - 1);
    linkGroups(root);
    const std::size_t report_every = std::max<std::size_t>(1, (n_ - 1) / 100);
    std::size_t done = inside;
    while (!queue_.empty() && done + 1 < n_) {
      QueuedArc arc = queue_.top();
      queue_.pop();
      if (!alive_[arc.high] || !alive_[arc.low])
        continue; // an end was merged since: the arc now lives on at the new node
      if (!arc.fresh && !priceLeader(arc, queue_, scratch_[0]))
        continue;
      merges_[done] = contract(arc, static_cast<NodeId>(n_ + done), queue_, scratch_[0], true);
      ++done;
      if (options_.progress && done % report_every == 0)
        options_.progress(done, n_ - 1);
    }
    if (done + 1 != n_)
      throw std::logic_error("buildClusterTree: the graph with bridges is not connected");
    return std::move(merges_);
  }

private:
  /// The first phase: every group (a superpoint's connected piece) contracted to one cluster
  /// by its own arcs, as Algorithm 1 orders them. Arcs inside a group all go before any other
  /// arc and no merge inside one group changes the cost of an arc inside another, so each
  /// group runs on its own queue (small, and in parallel) with the same merges as one global
  /// queue would make; the merges are then put in the order the global queue would pop them
  /// (by their keys, each group's in its own order) and numbered in that order.
  /// \param root out: each group's top node.
  /// \return the merges made (written to merges_[0 .. return)).
  std::size_t
  contractGroups(std::vector<NodeId>& root)
  {
    const std::size_t groups = root.size();
    std::vector<std::size_t> first_merge(groups + 1, 0); // temporary ids by group
    for (std::size_t g = 0; g < groups; ++g)
      first_merge[g + 1] = first_merge[g] + (groups_.first[g + 1] - groups_.first[g] - 1);
    const std::size_t total = first_merge[groups];
    for (std::size_t g = 0; g < groups; ++g)
      root[g] = groups_.points[groups_.first[g]];
    if (total == 0)
      return 0;
    std::vector<QueuedArc> popped(total); // each merge's arc, for the global order
#pragma omp parallel num_threads(threads_)
    {
      Scratch& scratch = scratch_[static_cast<std::size_t>(omp_get_thread_num())];
      ArcQueue queue;
#pragma omp for schedule(dynamic, 16)
      for (std::size_t g = 0; g < groups; ++g) {
        if (first_merge[g + 1] == first_merge[g])
          continue;
        const std::uint32_t group = static_cast<std::uint32_t>(g);
        for (std::size_t k = groups_.first[g]; k < groups_.first[g + 1]; ++k) {
          const PointIndex i = groups_.points[k];
          for (const PointIndex* j = graph_.begin(i); j != graph_.end(i); ++j)
            if (groups_.of[*j] == group)
              adjacency_[i].push_back({ *j, kSuperpointTier, 0.0 });
          sortByNode(adjacency_[i]);
          for (const Neighbour& nb : adjacency_[i])
            if (nb.node > i)
              push(queue, kSuperpointTier, 0.0, nb.node, i, PrimitiveType::Plane, false, true);
        }
        std::size_t next = first_merge[g];
        while (!queue.empty()) {
          QueuedArc arc = queue.top();
          queue.pop();
          if (!alive_[arc.high] || !alive_[arc.low])
            continue;
          if (!arc.fresh && !priceLeader(arc, queue, scratch))
            continue;
          const NodeId self = static_cast<NodeId>(n_ + next);
          merges_[next] = contract(arc, self, queue, scratch, false);
          popped[next] = arc;
          root[g] = self;
          ++next;
        }
      }
    }
    renumberInGlobalOrder(first_merge, popped, root);
    return total;
  }

  /// Renumbers the first phase's nodes (made group by group) in the order one global queue
  /// pops their arcs: the groups' merge sequences interleaved by their keys.
  void
  renumberInGlobalOrder(const std::vector<std::size_t>& first_merge,
                        const std::vector<QueuedArc>& popped, std::vector<NodeId>& root)
  {
    const std::size_t total = popped.size();
    using Head = std::pair<std::size_t, std::size_t>; // (next merge, group)
    const auto later = [&](const Head& a, const Head& b) {
      const auto ka = popped[a.first].key(), kb = popped[b.first].key();
      // The ids in the keys are temporary: compare without them.
      const auto ta = std::tie(std::get<0>(ka), std::get<1>(ka), std::get<2>(ka),
                               std::get<3>(ka), std::get<4>(ka));
      const auto tb = std::tie(std::get<0>(kb), std::get<1>(kb), std::get<2>(kb),
                               std::get<3>(kb), std::get<4>(kb));
      return ta != tb ? ta > tb : a.second > b.second;
    };
    std::priority_queue<Head, std::vector<Head>, decltype(later)> heads(later);
    for (std::size_t g = 0; g + 1 < first_merge.size(); ++g)
      if (first_merge[g + 1] > first_merge[g])
        heads.push({ first_merge[g], g });
    std::vector<NodeId> renamed(total); // temporary index -> final index
    for (std::size_t order = 0; order < total; ++order) {
      const auto [m, g] = heads.top();
      heads.pop();
      renamed[m] = static_cast<NodeId>(order);
      if (m + 1 < first_merge[g + 1])
        heads.push({ m + 1, g });
    }
    const auto node = [&](NodeId id) {
      return id < n_ ? id : static_cast<NodeId>(n_ + renamed[id - n_]);
    };
    for (std::size_t m = 0; m < total; ++m) {
      MergeRecord& r = merges_[m];
      r.left = node(r.left);
      r.right = node(r.right);
    }
    for (NodeId& r : root)
      r = node(r);
    const auto permute = [&](auto& values, std::size_t offset) {
      std::vector<typename std::decay_t<decltype(values)>::value_type> moved(total);
      for (std::size_t m = 0; m < total; ++m)
        moved[renamed[m]] = std::move(values[offset + m]);
      std::move(moved.begin(), moved.end(),
                values.begin() + static_cast<std::ptrdiff_t>(offset));
    };
    permute(merges_, 0);
    permute(count_, n_);
    permute(weight_, n_);
    permute(own_cost_, n_);
    permute(inner_cost_, n_);
    permute(anchor_, n_);
    permute(alive_, n_);
    permute(slot_, n_);
    if (!sampled_)
      permute(members_, n_);
  }

  /// The second phase's graph: an arc between two groups' clusters wherever U has an arc
  /// between their points (tier 1), and the bridges between U's components (tier 2); all
  /// queued, with their costs or (lazily) lower bounds.
  void
  linkGroups(const std::vector<NodeId>& root)
  {
    std::vector<std::vector<Neighbour>> around(root.size());
#pragma omp parallel for schedule(dynamic, 64) num_threads(threads_)
    for (std::size_t g = 0; g < root.size(); ++g)
      for (std::size_t k = groups_.first[g]; k < groups_.first[g + 1]; ++k) {
        const PointIndex i = groups_.points[k];
        for (const PointIndex* j = graph_.begin(i); j != graph_.end(i); ++j)
          if (groups_.of[*j] != g)
            around[g].push_back({ root[groups_.of[*j]], kGraphTier, 0.0 });
      }
    std::vector<PointIndex> component;
    const std::size_t count = connectedComponents(graph_, component);
    for (const auto& [i, j] : componentBridges(data_.positions, component, count)) {
      around[groups_.of[i]].push_back({ root[groups_.of[j]], kBridgeTier, 0.0 });
      around[groups_.of[j]].push_back({ root[groups_.of[i]], kBridgeTier, 0.0 });
    }
    for (std::size_t g = 0; g < root.size(); ++g) {
      std::vector<Neighbour>& list = around[g];
      std::sort(list.begin(), list.end(), [](const Neighbour& a, const Neighbour& b) {
        return a.node != b.node ? a.node < b.node : a.tier < b.tier;
      });
      list.erase(
          std::unique(list.begin(), list.end(),
                      [](const Neighbour& a, const Neighbour& b) { return a.node == b.node; }),
          list.end()); // keeps each pair's lowest tier
      adjacency_[root[g]] = std::move(list);
    }
    // Arcs between single points cost 0 (nothing fits two points); others are priced now
    // (eager) or queued with the larger of their ends' merge costs (lazy: a lower bound).
    std::vector<std::pair<NodeId, std::size_t>> arcs; // (end, position in its list)
    for (const NodeId a : root)
      for (std::size_t k = 0; k < adjacency_[a].size(); ++k)
        if (adjacency_[a][k].node > a)
          arcs.emplace_back(a, k);
    const bool eager = !options_.lazy_updates;
    std::vector<ArcCost> costs(arcs.size()); // lazy: only those of single points, all 0
    if (eager) {
#pragma omp parallel for schedule(dynamic, 64) num_threads(threads_)
      for (std::size_t k = 0; k < arcs.size(); ++k) {
        const auto [a, at] = arcs[k];
        costs[k] = evaluate(adjacency_[a][at].node, a, adjacency_[a][at].tier,
                            scratch_[static_cast<std::size_t>(omp_get_thread_num())]);
      }
    }
    for (std::size_t k = 0; k < arcs.size(); ++k) {
      const auto [a, at] = arcs[k];
      const Neighbour nb = adjacency_[a][at];
      if (eager || count_[a] + count_[nb.node] < 3) {
        setKnown(a, nb.node, costs[k].cost);
        push(queue_, nb.tier, costs[k].cost, nb.node, a, costs[k].type, costs[k].has_fit, true);
      } else {
        const double bound = std::max(inner_cost_[a], inner_cost_[nb.node]);
        setKnown(a, nb.node, bound);
        push(queue_, nb.tier, bound, nb.node, a, PrimitiveType::Plane, false, false);
      }
    }
  }

  static void
  sortByNode(std::vector<Neighbour>& list)
  {
    std::sort(list.begin(), list.end(),
              [](const Neighbour& a, const Neighbour& b) { return a.node < b.node; });
  }

  /// A lower bound reached the top of `queue`: prices the arc and returns true if it still
  /// leads (merge it now), else queues it again with its cost.
  bool
  priceLeader(QueuedArc& arc, ArcQueue& queue, Scratch& scratch)
  {
    const ArcCost c = evaluate(arc.high, arc.low, arc.tier, scratch, &scratch.fitted);
    scratch.fitted_high = arc.high;
    scratch.fitted_low = arc.low;
    arc.cost = std::max(c.cost, 0.0);
    arc.type = c.type;
    arc.has_fit = c.has_fit;
    arc.fresh = true;
    setKnown(arc.high, arc.low, arc.cost);
    if (!queue.empty() && queue.top().key() < arc.key()) {
      queue.push(arc);
      return false;
    }
    return true;
  }

  /// Cost(e) for the union of clusters a and b, joined by an arc of the given tier.
  /// \param curved_fit if given: the chosen type's fit when it is not the plane (fitted on
  ///        the union's points or sample, with its plain residual), else Degenerate.
  ArcCost
  evaluate(NodeId a, NodeId b, std::uint8_t tier, Scratch& scratch,
           PrimitiveFit* curved_fit = nullptr) const
  {
    if (curved_fit)
      *curved_fit = PrimitiveFit{};
    // The two ends in the order of their anchors, not their ids: sums then run in the same
    // order whatever the input order, so round-off cannot make the tree depend on it.
    if (anchor_[b] < anchor_[a])
      std::swap(a, b);
    ArcCost c;
    if (count_[a] + count_[b] < 3)
      return c; // nothing fits two points: perfectly explained
    const double union_weight = weight_[a] + weight_[b];
    PrimitiveMask types = options_.primitives;
    if (tier == kSuperpointTier && options_.planes_inside_superpoints &&
        (types & maskOf(PrimitiveType::Plane)))
      types = maskOf(PrimitiveType::Plane);
    // Sampled: the plane is exact from moments; the other types are fitted on the sample.
    double plane_cost = -1;
    if (sampled_ && (types & maskOf(PrimitiveType::Plane))) {
      plane_cost = momentsOf(a).merged(momentsOf(b)).planeResidual(options_.normal_weight);
      types &= static_cast<PrimitiveMask>(~maskOf(PrimitiveType::Plane));
      // Within the floor the union costs 0 whatever the curved types fit: they are not
      // fitted, and the plane stands as its type (a tie at cost 0 goes to the plane).
      if (plane_cost <= floor2_ * union_weight)
        types = 0;
    }
    int best = -1;
    double best_cost = 0;
    if (types != 0) {
      std::vector<PointIndex>& buffer = scratch.points;
      if (sampled_) {
        mergeSamples(samples_[slot_[a]], samples_[slot_[b]], rank_, capacity_, buffer);
      } else {
        buffer.clear();
        buffer.insert(buffer.end(), members_[a].begin(), members_[a].end());
        buffer.insert(buffer.end(), members_[b].begin(), members_[b].end());
      }
      const PointSubset subset = PointSubset::of(data_, buffer.data(), buffer.size());
      const double weight_scale = buffer.size() < count_[a] + count_[b]
                                      ? union_weight / weightSum(subset)
                                      : 1.0; // a sample stands for the union
      PrimitiveFits fits;                    // types not fitted stay Degenerate
      std::array<double, kPrimitiveTypeCount> plain_residual{};
      for (int t = 0; t < kPrimitiveTypeCount; ++t) {
        if (!(types & maskOf(static_cast<PrimitiveType>(t))))
          continue;
        PrimitiveFit& f = fits[t] = fitWithResidual(static_cast<PrimitiveType>(t), subset);
        plain_residual[t] = f.residual;
        if (f.ok() && options_.normal_weight > 0)
          f.residual += options_.normal_weight * weightedNormalResidual(f.primitive, subset);
        // Within the floor the union costs 0 whatever the richer types fit: as for the plane
        // above, they are not fitted and the simplest type within the floor stands.
        if (f.ok() && f.residual * weight_scale <= floor2_ * union_weight)
          break;
      }
      best = lowestResidual(fits);
      best_cost = best >= 0 ? fits[best].residual * weight_scale : 0;
      if (curved_fit && best >= 0 && best != static_cast<int>(PrimitiveType::Plane)) {
        *curved_fit = fits[best];
        curved_fit->residual = plain_residual[best];
      }
    }
    if (plane_cost >= 0 && (best < 0 || plane_cost <= best_cost)) {
      best = static_cast<int>(PrimitiveType::Plane);
      best_cost = plane_cost;
      if (curved_fit)
        *curved_fit = PrimitiveFit{};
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
  push(ArcQueue& queue, std::uint8_t tier, double cost, NodeId a, NodeId b, PrimitiveType type,
       bool has_fit, bool fresh) const
  {
    queue.push({ tier, cost, bend(a, b), std::max(anchor_[a], anchor_[b]),
                 std::min(anchor_[a], anchor_[b]), a, b, type, has_fit, fresh });
  }

  /// 1 - cos of the angle between the clusters' mean normals, rounded to 1e-3 so that
  /// round-off (of the sums, of float input moved far from the origin) cannot decide a tie;
  /// near-parallel normals then tie, and the anchors decide (1 without normals).
  float
  bend(NodeId a, NodeId b) const
  {
    const Eigen::Vector3d &na = normal_sum_[slot_[a]], &nb = normal_sum_[slot_[b]];
    const double la = na.norm(), lb = nb.norm();
    if (!(la > 0) || !(lb > 0))
      return 1.0f;
    const double d = 1.0 - na.dot(nb) / (la * lb);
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

  const PlaneMoments&
  momentsOf(NodeId node) const
  {
    return moments_[slot_[node]];
  }

  /// The union's primitive for the tree, fitted on all points or on the sample.
  PrimitiveFit
  nodeFit(NodeId self, PrimitiveType type) const
  {
    if (sampled_) {
      const std::vector<PointIndex>& s = samples_[slot_[self]];
      if (type == PrimitiveType::Plane) {
        Eigen::Vector3d hint = Eigen::Vector3d::Zero();
        if (!data_.normals.empty())
          for (PointIndex p : s)
            hint += data_.normals[p];
        PrimitiveFit fit;
        fit.status = FitStatus::Ok;
        fit.primitive = momentsOf(self).plane(hint);
        fit.residual = momentsOf(self).planeResidual();
        return fit;
      }
      return fitWithResidual(type, PointSubset::of(data_, s.data(), s.size()));
    }
    const std::vector<PointIndex>& m = members_[self];
    return fitWithResidual(type, PointSubset::of(data_, m.data(), m.size()));
  }

  /// Merges the arc's two ends into node `self`, re-keying its arcs into `queue`.
  /// \param parallel whether the arcs of an eager update may be priced on several threads
  ///        (not from inside the first phase's parallel loop).
  MergeRecord
  contract(const QueuedArc& arc, NodeId self, ArcQueue& queue, Scratch& scratch, bool parallel)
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
    inner_cost_[self] = std::max({ arc.cost, inner_cost_[arc.low], inner_cost_[arc.high] });
    anchor_[self] = std::min(anchor_[arc.low], anchor_[arc.high]);
    record.weight_sum = weight_[self];

    // Both children die: the new node keeps the slot of one for its statistics.
    const PointIndex keep = slot_[arc.low], gone = slot_[arc.high];
    slot_[self] = keep;
    normal_sum_[keep] += normal_sum_[gone];
    if (sampled_) {
      std::vector<PointIndex> sample;
      mergeSamples(samples_[keep], samples_[gone], rank_, capacity_, sample);
      samples_[keep] = std::move(sample);
      std::vector<PointIndex>().swap(samples_[gone]);
      const bool low_first = anchor_[arc.low] <= anchor_[arc.high];
      moments_[keep] = low_first ? moments_[keep].merged(moments_[gone])
                                 : moments_[gone].merged(moments_[keep]);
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
    if (arc.has_fit) {
      // The union's sample is the one its cost was priced on (a node's sample changes only by
      // a merge, which ends it), so a fit priced just now is the node's fit.
      const PrimitiveFit& priced = scratch.fitted;
      // (priced holds curved fits only, so a matching type is never the plane.)
      if (sampled_ && priced.ok() && priced.type() == arc.type &&
          scratch.fitted_high == arc.high && scratch.fitted_low == arc.low)
        record.fit = priced;
      else
        record.fit = nodeFit(self, arc.type);
    }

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
        push(queue, nb.tier, nb.known, self, nb.node, PrimitiveType::Plane, false, false);
      return record;
    }
    // Eager: re-key every arc at the new node now (Algorithm 1, line 9). The unions are
    // independent, so they are evaluated in parallel when there is enough work.
    std::vector<ArcCost> costs(merged.size());
    std::size_t work = 0;
    for (const Neighbour& nb : merged)
      work += std::min(count_[nb.node] + count_[self],
                       sampled_ ? capacity_ * 2 : count_[nb.node] + count_[self]);
    if (parallel && threads_ > 1 && merged.size() > 1 && work > 20000) {
#pragma omp parallel for schedule(dynamic) num_threads(threads_)
      for (std::size_t k = 0; k < merged.size(); ++k)
        costs[k] = evaluate(self, merged[k].node, merged[k].tier,
                            scratch_[static_cast<std::size_t>(omp_get_thread_num())]);
    } else {
      for (std::size_t k = 0; k < merged.size(); ++k)
        costs[k] = evaluate(self, merged[k].node, merged[k].tier, scratch);
    }
    for (std::size_t k = 0; k < merged.size(); ++k) {
      merged[k].known = costs[k].cost;
      setKnown(merged[k].node, self, costs[k].cost);
      push(queue, merged[k].tier, costs[k].cost, self, merged[k].node, costs[k].type,
           costs[k].has_fit, true);
    }
    return record;
  }

  const PointData& data_;
  const NeighbourGraph& graph_;
  const ClusteringOptions& options_;
  std::size_t n_;
  bool sampled_;
  std::size_t capacity_;
  int threads_ = 1;
  double floor2_ = 0;
  std::vector<std::vector<PointIndex>> members_; ///< every point (exact fits)
  std::vector<std::vector<PointIndex>> samples_; ///< bottom-k samples (sampled fits), by slot
  /// Statistics only live clusters need are kept in N slots rather than one per node of the
  /// tree (moments are 200 bytes): a new node takes a dead child's slot; slot_ says where
  /// each node's are. Sampled fits: the exact plane's moments.
  std::vector<PlaneMoments> moments_;
  std::vector<PointIndex> slot_;
  std::vector<std::size_t> count_;
  std::vector<double> weight_;
  std::vector<double> own_cost_;            ///< each node's merge cost
  std::vector<double> inner_cost_;          ///< the largest merge cost in each node's subtree
  std::vector<Eigen::Vector3d> normal_sum_; ///< sum of w n over each cluster's points, by slot
  std::vector<std::uint64_t> anchor_;       ///< each node's least place key (placeKeys)
  std::vector<std::uint64_t> rank_;         ///< each point's sample rank
  Groups groups_;                           ///< the first phase's groups (superpoint pieces)
  std::vector<std::vector<Neighbour>> adjacency_;
  std::vector<char> alive_; ///< char, not bool: the first phase writes it from two threads
  std::vector<Scratch> scratch_;
  ArcQueue queue_;                  ///< the second phase's queue
  std::vector<MergeRecord> merges_; ///< merge m made node N + m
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
