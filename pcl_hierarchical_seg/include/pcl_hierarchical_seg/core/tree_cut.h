#pragma once
/// \file tree_cut.h
/// \brief Cutting the cluster tree into a segmentation (paper section 3.2).
///
/// A cut is a set of tree nodes that covers every point exactly once. The paper stops the
/// aggregation "when the next aggregation would make sqrt(d^2) / l_bb exceed epsilon"; as
/// PAPER_NOTES explains, the queue is ordered by the sum of residuals, not by the mean, and
/// the mean is not monotone up the tree, so "stop at the first violation" and "skip the
/// violating merges and keep going" are different cuts. Both are here; the comparison on
/// labelled data is in docs/SEGMENTATION.md.

#include <pcl_hierarchical_seg/core/cluster_tree.h>

#include <algorithm>
#include <vector>

namespace hps {

enum class RelativeErrorCut
{
  /// Replay the merges in order and stop before the first whose relative RMS exceeds
  /// epsilon: a horizontal cut of the dendrogram (the paper's literal reading).
  StopAtFirstViolation,
  /// Replay every merge; one whose relative RMS exceeds epsilon, or that joins a cluster
  /// broken by an earlier skipped merge, is skipped. Segments are the largest nodes all of
  /// whose merges were kept.
  SkipViolatingMerges,
};

/// The nodes of a cut by relative error (sqrt(mergeCost / weightSum) / bbox diagonal,
/// ClusterTree::relativeRms()) against epsilon (the paper uses 0.01). Sorted by node id.
std::vector<NodeId>
cutAtRelativeError(const ClusterTree& tree, double epsilon,
                   RelativeErrorCut rule = RelativeErrorCut::StopAtFirstViolation);

/// The nodes left after the first N - count merges (the paper's "stop when the desired
/// number of clusters is reached"); count is clamped to [1, N]. Sorted by node id.
std::vector<NodeId>
cutBySegmentCount(const ClusterTree& tree, std::size_t count);

/// The largest nodes that `accept` keeps, top-down: a node is a segment when accept(node) is
/// true, else its children are tried; leaves are always kept. Sorted by node id. This is the
/// shape of every per-node test cut (e.g. cutByInlierTest in segmentation_criteria.h).
template <typename Accept>
std::vector<NodeId>
cutTopDown(const ClusterTree& tree, Accept&& accept)
{
  std::vector<NodeId> cut, stack;
  if (tree.empty())
    return cut;
  stack.push_back(tree.root());
  while (!stack.empty()) {
    const NodeId n = stack.back();
    stack.pop_back();
    if (tree.isLeaf(n) || accept(n)) {
      cut.push_back(n);
      continue;
    }
    const auto kids = tree.children(n);
    stack.push_back(kids[1]);
    stack.push_back(kids[0]);
  }
  std::sort(cut.begin(), cut.end());
  return cut;
}

/// Per-point labels 0 .. cut.size()-1 of a cut (label = position in `cut`).
std::vector<std::uint32_t>
labelsOfCut(const ClusterTree& tree, const std::vector<NodeId>& cut);

} // namespace hps
