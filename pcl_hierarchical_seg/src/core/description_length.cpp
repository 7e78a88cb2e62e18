#include <pcl_hierarchical_seg/core/description_length.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace hps {

double
descriptionLength(double residual, std::size_t count, PrimitiveType type,
                  const DescriptionLengthOptions& options)
{
  const double sigma = std::max(options.noise_level, options.noise_floor);
  const double n = static_cast<double>(std::max<std::size_t>(count, 2));
  return residual / (2 * sigma * sigma) + 0.5 * (parameterCount(type) + 1) * std::log(n) +
         options.segment_cost;
}

SplitComparison
compareSplit(const PointData& data, const PointIndex* points, std::size_t count,
             std::size_t split, const DescriptionLengthOptions& options)
{
  SplitComparison c;
  c.parts = std::numeric_limits<double>::infinity();
  // The same strided sample for the whole and the parts, so that their residuals compare
  // point for point.
  std::vector<PointIndex> first, second, all;
  const std::size_t take = std::min(count, options.fit_points);
  const double step =
      static_cast<double>(count) / static_cast<double>(std::max<std::size_t>(take, 1));
  for (std::size_t i = 0; i < take; ++i) {
    const std::size_t at = static_cast<std::size_t>(i * step);
    all.push_back(points[at]);
    (at < split ? first : second).push_back(points[at]);
  }
  const PointSubset base = PointSubset::of(data, all.data(), all.size());
  const PrimitiveFit whole = fitSegment(base, options.fit);
  if (!whole.ok())
    return c; // nothing fits the whole: its DL is infinite too, but then do not split
  c.whole = descriptionLength(whole.residual, all.size(), whole.type(), options);
  const PrimitiveFit a = fitSegment(base.withIndices(first.data(), first.size()), options.fit);
  const PrimitiveFit b =
      fitSegment(base.withIndices(second.data(), second.size()), options.fit);
  if (!a.ok() || !b.ok())
    return c;
  c.parts = descriptionLength(a.residual, first.size(), a.type(), options) +
            descriptionLength(b.residual, second.size(), b.type(), options);
  return c;
}

} // namespace hps
