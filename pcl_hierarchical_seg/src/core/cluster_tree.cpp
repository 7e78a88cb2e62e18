#include <pcl_hierarchical_seg/core/cluster_tree.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace hps {

ClusterTree::ClusterTree(std::size_t point_count, std::vector<MergeRecord> merges,
                         std::vector<double> leaf_weights, double bbox_diagonal) :
  point_count_(point_count),
  bbox_diagonal_(bbox_diagonal), merges_(std::move(merges)),
  leaf_weights_(std::move(leaf_weights))
{
  if (!leaf_weights_.empty() && leaf_weights_.size() != point_count)
    throw std::invalid_argument("ClusterTree: leaf weights do not match the point count");
  if (point_count == 0) {
    if (!merges_.empty())
      throw std::invalid_argument("ClusterTree: merges given for an empty cloud");
    return;
  }
  if (merges_.size() != point_count - 1)
    throw std::invalid_argument("ClusterTree: " + std::to_string(point_count) +
                                " points need " + std::to_string(point_count - 1) +
                                " merges, got " + std::to_string(merges_.size()));
  const std::size_t nodes = 2 * point_count - 1;
  parent_.assign(nodes, kNoNode);
  size_.assign(nodes, 1);
  for (std::size_t m = 0; m < merges_.size(); ++m) {
    const NodeId self = static_cast<NodeId>(point_count + m);
    for (NodeId child : { merges_[m].left, merges_[m].right }) {
      if (child >= self || parent_[child] != kNoNode || merges_[m].left == merges_[m].right)
        throw std::invalid_argument("ClusterTree: merge " + std::to_string(m) +
                                    " does not join two parentless older nodes");
      parent_[child] = self;
    }
    size_[self] = size_[merges_[m].left] + size_[merges_[m].right];
  }
  // Depth-first ranges, top-down: a node's range is split between its children, left first.
  first_.assign(nodes, 0);
  order_.assign(point_count, 0);
  for (std::size_t n = nodes; n-- > point_count;) {
    const MergeRecord& m = merges_[n - point_count];
    first_[m.left] = first_[n];
    first_[m.right] = first_[n] + size_[m.left];
  }
  for (std::size_t p = 0; p < point_count; ++p)
    order_[first_[p]] = static_cast<PointIndex>(p);
}

std::array<NodeId, 2>
ClusterTree::children(NodeId node) const
{
  if (isLeaf(node))
    return { kNoNode, kNoNode };
  return { record(node).left, record(node).right };
}

std::vector<NodeId>
ClusterTree::pathToRoot(NodeId node) const
{
  std::vector<NodeId> path;
  for (NodeId n = node; n != kNoNode; n = parent_[n])
    path.push_back(n);
  return path;
}

PointSpan
ClusterTree::points(NodeId node) const
{
  return { order_.data() + first_[node], size_[node] };
}

double
ClusterTree::mergeCost(NodeId node) const
{
  return isLeaf(node) ? 0.0 : record(node).cost;
}

double
ClusterTree::weightSum(NodeId node) const
{
  if (isLeaf(node))
    return leaf_weights_.empty() ? 1.0 : leaf_weights_[node];
  return record(node).weight_sum;
}

bool
ClusterTree::hasPrimitive(NodeId node) const
{
  return !isLeaf(node) && record(node).fit.ok();
}

const Primitive&
ClusterTree::primitive(NodeId node) const
{
  if (!hasPrimitive(node))
    throw std::out_of_range("ClusterTree::primitive: node " + std::to_string(node) +
                            " has no fitted primitive");
  return record(node).fit.primitive;
}

double
ClusterTree::relativeRms(NodeId node) const
{
  if (isLeaf(node) || !(record(node).weight_sum > 0))
    return 0.0;
  return std::sqrt(record(node).cost / record(node).weight_sum) / bbox_diagonal_;
}

bool
ClusterTree::isBridge(NodeId node) const
{
  return !isLeaf(node) && record(node).bridge;
}

} // namespace hps
