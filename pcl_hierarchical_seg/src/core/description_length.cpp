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
compareParts(const PointData& data, const PointIndex* points, std::size_t count,
             const std::vector<std::size_t>& breaks, const DescriptionLengthOptions& options)
{
  SplitComparison c;
  c.parts = std::numeric_limits<double>::infinity();
  // The same strided sample for the whole and the parts, so that their residuals compare
  // point for point.
  std::vector<std::vector<PointIndex>> parts(breaks.size() + 1);
  std::vector<PointIndex> all;
  const std::size_t take = std::min(count, options.fit_points);
  const double step =
      static_cast<double>(count) / static_cast<double>(std::max<std::size_t>(take, 1));
  for (std::size_t i = 0; i < take; ++i) {
    const std::size_t at = static_cast<std::size_t>(i * step);
    all.push_back(points[at]);
    const std::size_t part = static_cast<std::size_t>(
        std::upper_bound(breaks.begin(), breaks.end(), at) - breaks.begin());
    parts[part].push_back(points[at]);
  }
  const PointSubset base = PointSubset::of(data, all.data(), all.size());
  const PrimitiveFit whole = fitSegment(base, options.fit);
  if (!whole.ok())
    return c; // nothing fits the whole: its DL is infinite too, but then do not split
  c.whole = descriptionLength(whole.residual, all.size(), whole.type(), options);
  SegmentFitOptions part_fit = options.fit;
  part_fit.primitives &= options.part_primitives;
  if (part_fit.primitives == 0)
    return c;
  // No part can cost less than its segment price and the parameters of the simplest
  // enabled type (its residual is at least 0). A whole that costs no more than that floor
  // cannot lose, so the parts need no fits: on a noise-free face, where the residuals are
  // round-off, nearly every comparison ends here.
  int fewest = parameterCount(PrimitiveType::Torus);
  for (int t = kPrimitiveTypeCount - 1; t >= 0; --t)
    if (part_fit.primitives & maskOf(static_cast<PrimitiveType>(t)))
      fewest = parameterCount(static_cast<PrimitiveType>(t));
  double parts_floor = 0;
  for (const std::vector<PointIndex>& part : parts)
    parts_floor += 0.5 * (fewest + 1) *
                       std::log(static_cast<double>(std::max<std::size_t>(part.size(), 2))) +
                   options.segment_cost;
  if (c.whole <= parts_floor) {
    c.parts = parts_floor;
    return c;
  }
  double sum = 0;
  for (const std::vector<PointIndex>& part : parts) {
    PrimitiveFit f = fitSegment(base.withIndices(part.data(), part.size()), part_fit);
    if (!f.ok()) {
      c.part_fits.clear();
      return c;
    }
    sum += descriptionLength(f.residual, part.size(), f.type(), options);
    c.part_fits.push_back(std::move(f));
  }
  c.parts = sum;
  return c;
}

SplitComparison
compareSplit(const PointData& data, const PointIndex* points, std::size_t count,
             std::size_t split, const DescriptionLengthOptions& options)
{
  return compareParts(data, points, count, { split }, options);
}

} // namespace hps
