#include <pcl_hierarchical_seg/core/geometric_refinement.h>
#include <pcl_hierarchical_seg/core/segmentation.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <omp.h>

namespace hps {

PrimitiveFit
fitSegment(const PointSubset& points, const SegmentFitOptions& options)
{
  PrimitiveFits fits;
  fitAllPrimitives(points, options.primitives, fits);
  const int chosen = selectPrimitive(fits, weightSum(points), points.size, options.selection);
  if (chosen < 0)
    return PrimitiveFit{};
  PrimitiveFit fit = fits[chosen];
  if (options.geometric_refinement)
    fit.residual = refineGeometrically(fit.primitive, points);
  return fit;
}

Segmentation
makeSegmentation(const PointData& data, const std::vector<std::uint32_t>& labels,
                 const SegmentFitOptions& options, double bbox_diagonal,
                 const std::vector<NodeId>& node_of_label, int threads)
{
  std::uint32_t label_count = 0;
  for (std::uint32_t l : labels)
    if (l != kUnlabelled)
      label_count = std::max(label_count, l + 1);
  std::vector<std::vector<PointIndex>> groups(label_count);
  for (std::size_t p = 0; p < labels.size(); ++p)
    if (labels[p] != kUnlabelled)
      groups[labels[p]].push_back(static_cast<PointIndex>(p));

  // Largest first; empty labels are dropped.
  std::vector<std::uint32_t> order;
  for (std::uint32_t l = 0; l < label_count; ++l)
    if (!groups[l].empty())
      order.push_back(l);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    if (groups[a].size() != groups[b].size())
      return groups[a].size() > groups[b].size();
    return groups[a].front() < groups[b].front();
  });

  Segmentation out;
  out.labels.assign(labels.size(), kUnlabelled);
  out.segments.resize(order.size());
  for (std::size_t s = 0; s < order.size(); ++s) {
    Segment& seg = out.segments[s];
    seg.points = std::move(groups[order[s]]);
    if (order[s] < node_of_label.size())
      seg.node = node_of_label[order[s]];
    for (PointIndex p : seg.points)
      out.labels[p] = static_cast<std::uint32_t>(s);
  }
  const int nthreads = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic) num_threads(nthreads)
  for (std::size_t s = 0; s < out.segments.size(); ++s) {
    Segment& seg = out.segments[s];
    const PointSubset subset = PointSubset::of(data, seg.points.data(), seg.points.size());
    seg.weight_sum = weightSum(subset);
    seg.fit = fitSegment(subset, options);
    if (seg.fit.ok() && seg.weight_sum > 0 && bbox_diagonal > 0)
      seg.relative_rms = std::sqrt(seg.fit.residual / seg.weight_sum) / bbox_diagonal;
  }
  return out;
}

} // namespace hps
