#include <pcl_hierarchical_seg/core/normal_orientation.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace hps {

namespace {

void
requireInputs(const std::vector<Eigen::Vector3d>& positions, const NeighbourGraph& graph,
              const std::vector<Eigen::Vector3d>& normals, const std::vector<double>& weights)
{
  const std::string where = "[hps::orientNormals] ";
  if (graph.size() != positions.size())
    throw std::invalid_argument(where + "the graph has " + std::to_string(graph.size()) +
                                " vertices for " + std::to_string(positions.size()) +
                                " points");
  for (const Eigen::Vector3d& p : positions)
    if (!p.allFinite())
      throw std::invalid_argument(where + "a position is not finite");
  requireNormals(normals, positions.size(), "orientNormals");
  if (!weights.empty() && weights.size() != positions.size())
    throw std::invalid_argument(where + std::to_string(weights.size()) + " weights for " +
                                std::to_string(positions.size()) + " points");
  for (double w : weights)
    if (!(w >= 0) || !std::isfinite(w))
      throw std::invalid_argument(where + "a weight is negative or not finite");
}

/// The spanning forest as a CSR adjacency (both directions).
NeighbourGraph
forestAdjacency(std::size_t n, const std::vector<std::pair<PointIndex, PointIndex>>& edges)
{
  NeighbourGraph tree;
  tree.offsets.assign(n + 1, 0);
  for (const auto& e : edges) {
    ++tree.offsets[e.first + 1];
    ++tree.offsets[e.second + 1];
  }
  for (std::size_t i = 0; i < n; ++i)
    tree.offsets[i + 1] += tree.offsets[i];
  tree.targets.resize(tree.offsets[n]);
  std::vector<std::size_t> fill(tree.offsets.begin(), tree.offsets.end() - 1);
  for (const auto& e : edges) {
    tree.targets[fill[e.first]++] = e.second;
    tree.targets[fill[e.second]++] = e.first;
  }
  return tree;
}

} // namespace

OrientationSummary
orientNormals(const std::vector<Eigen::Vector3d>& positions, const NeighbourGraph& graph,
              std::vector<Eigen::Vector3d>& normals, const std::vector<double>& weights,
              const NormalOrientationParams& params)
{
  requireInputs(positions, graph, normals, weights);
  const std::size_t n = positions.size();
  OrientationSummary summary;
  if (n == 0)
    return summary;
  const std::vector<Eigen::Vector3d> original = normals;
  for (Eigen::Vector3d& nrm : normals)
    nrm.normalize();

  // 1. Riemannian graph costs and the minimum spanning forest.
  double mean_length = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (const PointIndex* j = graph.begin(i); j != graph.end(i); ++j)
      mean_length += (positions[*j] - positions[i]).norm();
  mean_length = graph.arcCount() > 0 ? mean_length / static_cast<double>(graph.arcCount()) : 1;
  const double length_scale = mean_length > 0 ? params.distance_weight / mean_length : 0;
  std::vector<double> cost(graph.arcCount());
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t a = graph.offsets[i]; a < graph.offsets[i + 1]; ++a) {
      const std::size_t j = graph.targets[a];
      cost[a] = 1 - std::abs(normals[i].dot(normals[j])) +
                length_scale * (positions[j] - positions[i]).norm();
    }
  const NeighbourGraph tree =
      forestAdjacency(n, minimumSpanningForest(graph, cost, params.threads));

  // 2. Propagation, breadth first from the smallest index of each component (the trees of the
  // forest span the graph's components); `order` lists the points component by component.
  std::vector<char> seen(n, 0);
  std::vector<PointIndex> order;
  order.reserve(n);
  std::vector<std::size_t> component_start;
  for (std::size_t root = 0; root < n; ++root) {
    if (seen[root])
      continue;
    component_start.push_back(order.size());
    seen[root] = 1;
    order.push_back(static_cast<PointIndex>(root));
    for (std::size_t head = component_start.back(); head < order.size(); ++head) {
      const PointIndex i = order[head];
      for (const PointIndex* j = tree.begin(i); j != tree.end(i); ++j) {
        if (seen[*j])
          continue;
        seen[*j] = 1;
        if (normals[i].dot(normals[*j]) < 0)
          normals[*j] = -normals[*j];
        order.push_back(*j);
      }
    }
  }
  summary.components = component_start.size();
  component_start.push_back(n);

  // 3. One sign per component from the divergence vote.
  for (std::size_t c = 0; c + 1 < component_start.size(); ++c) {
    const PointIndex* first = order.data() + component_start[c];
    const PointIndex* last = order.data() + component_start[c + 1];
    double sw = 0;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const PointIndex* i = first; i != last; ++i) {
      const double w = weights.empty() ? 1.0 : weights[*i];
      sw += w;
      centroid += w * positions[*i];
    }
    if (sw > 0)
      centroid /= sw;
    double vote = 0, spread = 0;
    Eigen::Vector3d mean_normal = Eigen::Vector3d::Zero();
    for (const PointIndex* i = first; i != last; ++i) {
      const double w = weights.empty() ? 1.0 : weights[*i];
      vote += w * normals[*i].dot(positions[*i] - centroid);
      spread += w * (positions[*i] - centroid).norm();
      mean_normal += w * normals[*i];
    }
    bool flip = vote < 0;
    if (!(std::abs(vote) > params.flat_vote_fraction * spread)) {
      ++summary.flat_components;
      Eigen::Index axis = 0;
      mean_normal.cwiseAbs().maxCoeff(&axis);
      flip = mean_normal(axis) < 0;
    }
    if (flip)
      for (const PointIndex* i = first; i != last; ++i)
        normals[*i] = -normals[*i];
  }

  for (std::size_t i = 0; i < n; ++i) {
    const bool flipped = normals[i].dot(original[i]) < 0;
    summary.flipped += flipped ? 1 : 0;
    // Keep the caller's length (only the sign changes).
    normals[i] = flipped ? Eigen::Vector3d(-original[i]) : original[i];
  }
  return summary;
}

} // namespace hps
