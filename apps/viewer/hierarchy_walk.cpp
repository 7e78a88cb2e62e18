#include "hierarchy_walk.h"

namespace hps_viewer {

std::vector<hps::NodeId>
selectionSteps(const hps::ClusterTree& tree, hps::NodeId leaf, const StepRule& rule)
{
  std::vector<hps::NodeId> steps;
  if (tree.empty() || leaf == hps::kNoNode || !tree.isLeaf(leaf))
    return steps;
  for (const hps::NodeId node : tree.pathToRoot(leaf)) {
    if (tree.isLeaf(node) || tree.size(node) < 3)
      continue;
    const hps::NodeId parent = tree.parent(node);
    if (parent == hps::kNoNode) {
      steps.push_back(node);
      continue;
    }
    const bool grows = static_cast<double>(tree.size(parent)) >=
                       rule.growth * static_cast<double>(tree.size(node));
    const double rms = tree.relativeRms(parent);
    const bool worsens =
        rms > rule.rms_floor && rms >= rule.rms_growth * tree.relativeRms(node);
    if (grows || worsens)
      steps.push_back(node);
  }
  return steps;
}

std::size_t
startingStep(const hps::ClusterTree& tree, const std::vector<hps::NodeId>& steps,
             const pcl::Indices& rows, const std::vector<std::uint32_t>& labels,
             std::uint32_t label, double share)
{
  std::size_t start = 0;
  for (std::size_t s = 0; s < steps.size(); ++s) {
    const hps::PointSpan points = tree.points(steps[s]);
    std::size_t inside = 0;
    for (const hps::PointIndex p : points) {
      const auto input = static_cast<std::size_t>(rows[p]);
      inside += input < labels.size() && labels[input] == label;
    }
    if (static_cast<double>(inside) >= share * static_cast<double>(points.size()))
      start = s;
  }
  return start;
}

} // namespace hps_viewer
