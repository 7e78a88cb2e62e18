#pragma once
/// \file cluster_tree.h
/// \brief The binary tree of clusters that Algorithm 1 builds (paper section 3): leaves are
/// points, the root is the whole cloud, each inner node the merge of its two children.
///
/// Node ids encode the merge order: leaves are 0 .. N-1 (leaf id = point index), and the
/// inner node made by the m-th merge has id N + m, so a child's id is always smaller than
/// its parent's and "the tree after m merges" is the set of nodes with id < N + m. Every
/// node's points are one contiguous range of a single permutation of the points (the order
/// of a depth-first walk), so points(node) costs nothing and copies nothing.

#include <pcl_hierarchical_seg/core/primitive.h>

#include <array>
#include <cstdint>
#include <vector>

namespace hps {

using NodeId = std::uint32_t;
constexpr NodeId kNoNode = 0xFFFFFFFFu;

/// A contiguous, non-owning run of point indices.
struct PointSpan
{
  const PointIndex* first = nullptr;
  std::size_t count = 0;
  const PointIndex*
  begin() const
  {
    return first;
  }
  const PointIndex*
  end() const
  {
    return first + count;
  }
  std::size_t
  size() const
  {
    return count;
  }
  PointIndex
  operator[](std::size_t i) const
  {
    return first[i];
  }
};

/// What the clustering knows of one inner node when it creates it.
struct MergeRecord
{
  NodeId left = kNoNode, right = kNoNode;
  double cost = 0;       ///< Cost(e): the union's lowest weighted squared residual (>= 0)
  double weight_sum = 0; ///< sum of the weights of its points
  bool bridge = false;   ///< contracted a bridge arc between components of U (section 5)
  PrimitiveFit fit;      ///< the union's lowest-residual primitive (status Ok unless none fits)
};

class ClusterTree
{
public:
  ClusterTree() = default;

  /// Builds the tree from the N - 1 merges, in merge order. Throws std::invalid_argument
  /// unless they form one binary tree over the N points (each node merged exactly once,
  /// children created before parents).
  /// \param leaf_weights the N point weights (empty: every weight is 1), for weightSum().
  /// \param bbox_diagonal the input's bounding-box diagonal, for relativeRms().
  ClusterTree(std::size_t point_count, std::vector<MergeRecord> merges,
              std::vector<double> leaf_weights, double bbox_diagonal);

  std::size_t
  pointCount() const
  {
    return point_count_;
  }
  std::size_t
  nodeCount() const
  {
    return parent_.size();
  }
  bool
  empty() const
  {
    return point_count_ == 0;
  }
  NodeId
  root() const
  {
    return empty() ? kNoNode : static_cast<NodeId>(nodeCount() - 1);
  }
  bool
  isLeaf(NodeId node) const
  {
    return node < point_count_;
  }
  NodeId
  leafOf(PointIndex point) const
  {
    return point;
  }
  NodeId
  parent(NodeId node) const
  {
    return parent_[node];
  }
  /// The two children of an inner node ({kNoNode, kNoNode} for a leaf). Which is left is the
  /// clustering's choice (buildClusterTree: the one holding the lexicographically first point).
  std::array<NodeId, 2>
  children(NodeId node) const;
  /// node, its parent, ..., the root.
  std::vector<NodeId>
  pathToRoot(NodeId node) const;
  /// The node's points, contiguous, without copying.
  PointSpan
  points(NodeId node) const;
  std::size_t
  size(NodeId node) const
  {
    return size_[node];
  }
  /// Cost(e) of the merge that made the node (0 for a leaf): its dendrogram height.
  double
  mergeCost(NodeId node) const;
  /// Sum of the weights of the node's points (a leaf: its point's weight).
  double
  weightSum(NodeId node) const;
  /// Whether the node's lowest-residual primitive is known (inner nodes with >= 3 points).
  bool
  hasPrimitive(NodeId node) const;
  /// The node's lowest-residual primitive and its type (requires hasPrimitive()); with the
  /// fast default's sampled fits, a node some type fits within the cost floor has the
  /// simplest such type.
  const Primitive&
  primitive(NodeId node) const;
  PrimitiveType
  type(NodeId node) const
  {
    return typeOf(primitive(node));
  }
  /// sqrt(mergeCost / weightSum) / bbox diagonal: the paper's sqrt(d^2) / l_bb (section 3.2).
  double
  relativeRms(NodeId node) const;
  /// Whether the node joined two components of U through a bridge arc.
  bool
  isBridge(NodeId node) const;
  double
  bboxDiagonal() const
  {
    return bbox_diagonal_;
  }
  /// Inner node created by merge m (0-based), i.e. pointCount() + m.
  NodeId
  nodeOfMerge(std::size_t m) const
  {
    return static_cast<NodeId>(point_count_ + m);
  }
  /// The depth-first permutation of the points that points() slices.
  const std::vector<PointIndex>&
  pointOrder() const
  {
    return order_;
  }

private:
  const MergeRecord&
  record(NodeId node) const
  {
    return merges_[node - point_count_];
  }

  std::size_t point_count_ = 0;
  double bbox_diagonal_ = 1;
  std::vector<MergeRecord> merges_;  ///< inner node N + m is merges_[m]
  std::vector<double> leaf_weights_; ///< empty: every weight is 1
  std::vector<NodeId> parent_;       ///< 2N - 1 entries; the root's is kNoNode
  std::vector<std::uint32_t> size_;  ///< points under each node
  std::vector<std::uint32_t> first_; ///< start of each node's range in order_
  std::vector<PointIndex> order_;    ///< depth-first leaf order
};

} // namespace hps
