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

std::vector<SplitComparison>
compareAlternatives(const PointData& data, const PointIndex* points, std::size_t count,
                    const std::vector<std::vector<std::size_t>>& alternatives,
                    const DescriptionLengthOptions& options)
{
  std::vector<SplitComparison> out(alternatives.size());
  for (SplitComparison& c : out)
    c.parts = std::numeric_limits<double>::infinity();
  // One strided sample for the whole and every alternative's parts, so that their residuals
  // compare point for point, and the whole is fitted once.
  std::vector<PointIndex> all;
  std::vector<std::size_t> sampled_at;
  const std::size_t take = std::min(count, options.fit_points);
  const double step =
      static_cast<double>(count) / static_cast<double>(std::max<std::size_t>(take, 1));
  for (std::size_t i = 0; i < take; ++i) {
    sampled_at.push_back(static_cast<std::size_t>(i * step));
    all.push_back(points[sampled_at.back()]);
  }
  const PointSubset base = PointSubset::of(data, all.data(), all.size());
  const PrimitiveFit whole = fitSegment(base, options.fit);
  if (!whole.ok())
    return out; // nothing fits the whole: its DL is infinite too, but then do not split
  const double whole_dl = descriptionLength(whole.residual, all.size(), whole.type(), options);
  SegmentFitOptions part_fit = options.fit;
  part_fit.primitives &= options.part_primitives;
  // No part can cost less than its segment price and the parameters of the simplest
  // enabled type (its residual is at least 0). A whole that costs no more than that floor
  // cannot lose, so the parts need no fits: on a noise-free face, where the residuals are
  // round-off, nearly every comparison ends here.
  int fewest = parameterCount(PrimitiveType::Torus);
  for (int t = kPrimitiveTypeCount - 1; t >= 0; --t)
    if (part_fit.primitives & maskOf(static_cast<PrimitiveType>(t)))
      fewest = parameterCount(static_cast<PrimitiveType>(t));
  for (std::size_t a = 0; a < alternatives.size(); ++a) {
    SplitComparison& c = out[a];
    c.whole = whole_dl;
    if (part_fit.primitives == 0)
      continue;
    const std::vector<std::size_t>& breaks = alternatives[a];
    std::vector<std::vector<PointIndex>> parts(breaks.size() + 1);
    for (std::size_t i = 0; i < all.size(); ++i) {
      const std::size_t part = static_cast<std::size_t>(
          std::upper_bound(breaks.begin(), breaks.end(), sampled_at[i]) - breaks.begin());
      parts[part].push_back(all[i]);
    }
    // Parts of a face's worth each: the extra parts' segment cost discounted (the sizes are
    // of the points compared, not of the sample).
    std::size_t smallest = count, from = 0;
    for (std::size_t i = 0; i <= breaks.size(); ++i) {
      const std::size_t to = i < breaks.size() ? breaks[i] : count;
      smallest = std::min(smallest, to - from);
      from = to;
    }
    const double discount = smallest >= options.face_part_points
                                ? static_cast<double>(breaks.size()) *
                                      (1.0 - options.face_part_cost) * options.segment_cost
                                : 0.0;
    double parts_floor = -discount;
    for (const std::vector<PointIndex>& part : parts)
      parts_floor += 0.5 * (fewest + 1) *
                         std::log(static_cast<double>(std::max<std::size_t>(part.size(), 2))) +
                     options.segment_cost;
    if (c.whole <= parts_floor) {
      c.parts = parts_floor;
      continue;
    }
    double sum = -discount;
    for (const std::vector<PointIndex>& part : parts) {
      PrimitiveFit f = fitSegment(base.withIndices(part.data(), part.size()), part_fit);
      if (!f.ok()) {
        c.part_fits.clear();
        break;
      }
      sum += descriptionLength(f.residual, part.size(), f.type(), options);
      c.part_fits.push_back(std::move(f));
    }
    if (c.part_fits.size() == parts.size())
      c.parts = sum;
  }
  return out;
}

SplitComparison
compareParts(const PointData& data, const PointIndex* points, std::size_t count,
             const std::vector<std::size_t>& breaks, const DescriptionLengthOptions& options)
{
  return compareAlternatives(data, points, count, { breaks }, options).front();
}

SplitComparison
compareSplit(const PointData& data, const PointIndex* points, std::size_t count,
             std::size_t split, const DescriptionLengthOptions& options)
{
  return compareParts(data, points, count, { split }, options);
}

} // namespace hps
