#include <pcl_hierarchical_seg/core/component_bridges.h>
#include <pcl_hierarchical_seg/core/hierarchical_clustering.h>
#include <pcl_hierarchical_seg/core/primitive_selection.h>

#include <algorithm>
#include <omp.h>
#include <queue>
#include <stdexcept>
#include <tuple>

namespace hps {

namespace {
/// An arc of the current graph, as queued.
struct QueuedArc
{
  bool bridge;
  double cost;
  NodeId high, low; ///< the two end nodes, high > low
  PrimitiveType type;
  bool has_fit;
};

/// Priority order: ordinary arcs before bridges, then cost, then the older pair.
struct Later
{
  bool
  operator()(const QueuedArc& a, const QueuedArc& b) const
  {
    return std::tie(a.bridge, a.cost, a.high, a.low) >
           std::tie(b.bridge, b.cost, b.high, b.low);
  }
};

struct Neighbour
{
  NodeId node;
  bool bridge; ///< the only arcs between the two clusters are bridge arcs
};

/// Cost(e) of the union of two clusters, with the type that achieves it.
struct ArcCost
{
  double cost = 0;
  PrimitiveType type = PrimitiveType::Plane;
  bool has_fit = false;
};

class Engine
{
public:
  Engine(const PointData& data, const NeighbourGraph& graph, const ClusteringOptions& options) :
    data_(data), options_(options), n_(data.size())
  {
    const std::size_t nodes = 2 * n_ - 1;
    members_.resize(nodes);
    adjacency_.resize(nodes);
    alive_.assign(nodes, false);
    for (std::size_t i = 0; i < n_; ++i) {
      members_[i] = { static_cast<PointIndex>(i) };
      alive_[i] = true;
      for (const PointIndex* j = graph.begin(i); j != graph.end(i); ++j)
        adjacency_[i].push_back({ *j, false });
    }
    std::vector<PointIndex> component;
    const std::size_t count = connectedComponents(graph, component);
    for (const auto& [i, j] : componentBridges(data.positions, component, count)) {
      adjacency_[i].push_back({ j, true });
      adjacency_[j].push_back({ i, true });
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
    // The initial arcs: every edge of U (and the bridges) once.
    for (std::size_t i = 0; i < n_; ++i)
      for (const Neighbour& nb : adjacency_[i])
        if (nb.node > i)
          push(nb.node, static_cast<NodeId>(i), nb.bridge,
               evaluate(nb.node, static_cast<NodeId>(i), 0));
    std::vector<MergeRecord> merges;
    merges.reserve(n_ - 1);
    const std::size_t report_every = std::max<std::size_t>(1, (n_ - 1) / 100);
    while (!queue_.empty() && merges.size() + 1 < n_) {
      const QueuedArc arc = queue_.top();
      queue_.pop();
      if (!alive_[arc.high] || !alive_[arc.low])
        continue; // an end was merged since: the arc now lives on at the new node
      merges.push_back(contract(arc, static_cast<NodeId>(n_ + merges.size())));
      if (options_.progress && merges.size() % report_every == 0)
        options_.progress(merges.size(), n_ - 1);
    }
    if (merges.size() + 1 != n_)
      throw std::logic_error("buildClusterTree: the graph with bridges is not connected");
    return merges;
  }

private:
  void
  push(NodeId a, NodeId b, bool bridge, const ArcCost& c)
  {
    queue_.push({ bridge, c.cost, std::max(a, b), std::min(a, b), c.type, c.has_fit });
  }

  /// Cost(e) for the union of clusters a and b, using thread slot `slot`'s buffer.
  ArcCost
  evaluate(NodeId a, NodeId b, int slot)
  {
    std::vector<PointIndex>& buffer = scratch_[static_cast<std::size_t>(slot)];
    buffer.clear();
    buffer.insert(buffer.end(), members_[a].begin(), members_[a].end());
    buffer.insert(buffer.end(), members_[b].begin(), members_[b].end());
    const PointSubset subset = PointSubset::of(data_, buffer.data(), buffer.size());
    PrimitiveFits fits;
    fitAllPrimitives(subset, options_.primitives, fits);
    ArcCost c;
    const int best = lowestResidual(fits);
    if (best < 0)
      return c; // nothing fits (under 3 points, or degenerate such as collinear): explained
    c.type = static_cast<PrimitiveType>(best);
    c.has_fit = true;
    c.cost = fits[best].residual;
    if (c.cost <= floor2_ * weightSum(subset))
      c.cost = 0;
    return c;
  }

  MergeRecord
  contract(const QueuedArc& arc, NodeId self)
  {
    MergeRecord record;
    record.left = arc.low;
    record.right = arc.high;
    record.cost = arc.cost;
    record.bridge = arc.bridge;

    // Members: the larger list absorbs the smaller (each point is copied O(log N) times).
    NodeId big = arc.low, small = arc.high;
    if (members_[big].size() < members_[small].size())
      std::swap(big, small);
    members_[self] = std::move(members_[big]);
    members_[self].insert(members_[self].end(), members_[small].begin(), members_[small].end());
    std::vector<PointIndex>().swap(members_[small]);
    const PointSubset subset =
        PointSubset::of(data_, members_[self].data(), members_[self].size());
    record.weight_sum = weightSum(subset);
    if (arc.has_fit)
      record.fit = fitWithResidual(arc.type, subset);

    // Adjacency: the union of both lists without the two ends; an arc stays a bridge only if
    // it was a bridge from both sides. Every neighbour swaps the two dead ids for the new one
    // (appended: ids grow, so lists stay sorted).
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
        next = { la[ia].node, la[ia].bridge && lb[ib].bridge };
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
    for (const Neighbour& nb : merged) {
      auto& list = adjacency_[nb.node];
      list.erase(std::remove_if(list.begin(), list.end(),
                                [&](const Neighbour& x) {
                                  return x.node == arc.low || x.node == arc.high;
                                }),
                 list.end());
      list.push_back({ self, nb.bridge });
    }

    // Re-key every arc at the new node (Algorithm 1, line 9). The unions are independent,
    // so they are evaluated in parallel when there is enough work to pay for the threads.
    std::vector<ArcCost> costs(merged.size());
    std::size_t work = 0;
    for (const Neighbour& nb : merged)
      work += members_[nb.node].size() + members_[self].size();
    const bool parallel = threads_ > 1 && merged.size() > 1 && work > 20000;
#pragma omp parallel for schedule(dynamic) num_threads(threads_) if (parallel)
    for (std::size_t k = 0; k < merged.size(); ++k)
      costs[k] = evaluate(self, merged[k].node, omp_get_thread_num());
    for (std::size_t k = 0; k < merged.size(); ++k)
      push(self, merged[k].node, merged[k].bridge, costs[k]);
    return record;
  }

  const PointData& data_;
  const ClusteringOptions& options_;
  std::size_t n_;
  int threads_ = 1;
  double floor2_ = 0;
  std::vector<std::vector<PointIndex>> members_;
  std::vector<std::vector<Neighbour>> adjacency_;
  std::vector<bool> alive_;
  std::vector<std::vector<PointIndex>> scratch_;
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
  if (graph.size() != data.size())
    throw std::invalid_argument("buildClusterTree: the graph has " +
                                std::to_string(graph.size()) + " vertices for " +
                                std::to_string(data.size()) + " points");
  const double diagonal =
      options.bbox_diagonal > 0 ? options.bbox_diagonal : boundingBoxDiagonal(data.positions);
  std::vector<MergeRecord> merges;
  if (data.size() > 1)
    merges = Engine(data, graph, options).run();
  return ClusterTree(data.size(), std::move(merges), data.weights,
                     diagonal > 0 ? diagonal : 1.0);
}

} // namespace hps
