#include <pcl_hierarchical_seg/core/tree_cut.h>

#include <algorithm>
#include <stdexcept>

namespace hps {

namespace {
/// The cut after the first `merges` merges: nodes made before, whose parent was made after.
std::vector<NodeId>
cutAfterMerges(const ClusterTree& tree, std::size_t merges)
{
  std::vector<NodeId> cut;
  if (tree.empty())
    return cut;
  const NodeId limit = static_cast<NodeId>(tree.pointCount() + merges);
  for (NodeId n = 0; n < limit; ++n)
    if (tree.parent(n) == kNoNode || tree.parent(n) >= limit)
      cut.push_back(n);
  return cut;
}
} // namespace

std::vector<NodeId>
cutAtRelativeError(const ClusterTree& tree, double epsilon, RelativeErrorCut rule)
{
  if (!(epsilon >= 0))
    throw std::invalid_argument("cutAtRelativeError: epsilon must be >= 0");
  const std::size_t n = tree.pointCount();
  if (n == 0)
    return {};
  if (rule == RelativeErrorCut::StopAtFirstViolation) {
    std::size_t m = 0;
    while (m + 1 < n && tree.relativeRms(tree.nodeOfMerge(m)) <= epsilon)
      ++m;
    return cutAfterMerges(tree, m);
  }
  // Intact: every merge below was kept. Children are older, so one pass in id order works.
  std::vector<bool> intact(tree.nodeCount(), true);
  for (NodeId node = static_cast<NodeId>(n); node < tree.nodeCount(); ++node) {
    const auto kids = tree.children(node);
    intact[node] = intact[kids[0]] && intact[kids[1]] && tree.relativeRms(node) <= epsilon;
  }
  return cutTopDown(tree, [&](NodeId node) { return intact[node]; });
}

std::vector<NodeId>
cutBySegmentCount(const ClusterTree& tree, std::size_t count)
{
  const std::size_t n = tree.pointCount();
  if (n == 0)
    return {};
  count = std::clamp<std::size_t>(count, 1, n);
  return cutAfterMerges(tree, n - count);
}

std::vector<std::uint32_t>
labelsOfCut(const ClusterTree& tree, const std::vector<NodeId>& cut)
{
  constexpr std::uint32_t kUnset = 0xFFFFFFFFu;
  std::vector<std::uint32_t> labels(tree.pointCount(), kUnset);
  for (std::size_t s = 0; s < cut.size(); ++s)
    for (PointIndex p : tree.points(cut[s])) {
      if (labels[p] != kUnset)
        throw std::invalid_argument("labelsOfCut: the nodes overlap");
      labels[p] = static_cast<std::uint32_t>(s);
    }
  if (std::find(labels.begin(), labels.end(), kUnset) != labels.end())
    throw std::invalid_argument("labelsOfCut: the nodes do not cover every point");
  return labels;
}

} // namespace hps
