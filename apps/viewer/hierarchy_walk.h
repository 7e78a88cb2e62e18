#pragma once
/// \file hierarchy_walk.h
/// \brief The walk of hps_viewer's selection along a leaf-to-root path of the cluster tree
/// (paper section 6.1): which nodes of the path a wheel step visits, and where a click starts.
/// No VTK here.

#include <pcl_hierarchical_seg/core/cluster_tree.h>

#include <pcl/types.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace hps_viewer {

/// When a cluster is a step of the walk (see selectionSteps()): its parent is `growth` times
/// as large, or its parent's relative RMS is `rms_growth` times its own and above
/// `rms_floor` (a fraction of the bounding-box diagonal, above round-off on exact data).
struct StepRule
{
  double growth = 1.25;
  double rms_growth = 2.0;
  double rms_floor = 1e-4;
};

/// The nodes a selection walks through, smallest first: the inner nodes of
/// tree.pathToRoot(leaf) with at least 3 points after which the cluster changes much (see
/// StepRule), then the root.
///
/// A path holds one node per merge, and most merges add a few points to a large cluster, so a
/// walk over every node would need hundreds of wheel steps that change nothing visible. A
/// node just before a jump in size, or in error, is a complete feature (a hole's cylinder
/// before it joins the plate, a face before its first hole), so those are the steps. Empty
/// for a leaf that is not in the tree.
std::vector<hps::NodeId>
selectionSteps(const hps::ClusterTree& tree, hps::NodeId leaf, const StepRule& rule = {});

/// The step a click starts at: the largest step (an index into `steps`) whose points lie at
/// least `share` in the segment `label` of the current cut, so the first highlight is about
/// the clicked point's segment rather than the invisible leaf; 0 when none does.
/// \param rows the input index of every tree point (getTreePointIndices()).
/// \param labels the segment label of every input point (getPointLabels()).
std::size_t
startingStep(const hps::ClusterTree& tree, const std::vector<hps::NodeId>& steps,
             const pcl::Indices& rows, const std::vector<std::uint32_t>& labels,
             std::uint32_t label, double share = 0.9);

} // namespace hps_viewer
