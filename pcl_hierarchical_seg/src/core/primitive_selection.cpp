#include <pcl_hierarchical_seg/core/primitive_selection.h>

#include <algorithm>
#include <cmath>

namespace hps {

void
fitAllPrimitives(const PointSubset& points, PrimitiveMask enabled, PrimitiveFits& fits)
{
  for (int t = 0; t < kPrimitiveTypeCount; ++t) {
    const auto type = static_cast<PrimitiveType>(t);
    if (enabled & maskOf(type))
      fits[t] = fitWithResidual(type, points);
    else
      fits[t] = PrimitiveFit{};
  }
}

int
lowestResidual(const PrimitiveFits& fits)
{
  int best = -1;
  for (int t = 0; t < kPrimitiveTypeCount; ++t)
    if (fits[t].ok() && (best < 0 || fits[t].residual < fits[best].residual))
      best = t;
  return best;
}

int
selectPrimitive(const PrimitiveFits& fits, double weight_sum, std::size_t count,
                const PrimitiveSelectionOptions& options)
{
  const int lowest = lowestResidual(fits);
  if (lowest < 0 || !(weight_sum > 0))
    return lowest;
  const double floor2 = options.residual_floor * options.residual_floor * weight_sum;
  auto floored = [&](double r) { return std::max(r, floor2); };
  const double noise_variance = floored(fits[lowest].residual) / weight_sum;
  const double log_n = std::log(std::max<std::size_t>(count, 2));
  int chosen = -1;
  // Types in order of parameter count; a richer one replaces the current choice only when
  // it explains clearly more.
  for (int t = 0; t < kPrimitiveTypeCount; ++t) {
    if (!fits[t].ok())
      continue;
    if (chosen < 0) {
      chosen = t;
      continue;
    }
    const double simple = floored(fits[chosen].residual);
    const double rich = floored(fits[t].residual);
    const int extra = parameterCount(static_cast<PrimitiveType>(t)) -
                      parameterCount(static_cast<PrimitiveType>(chosen));
    const double penalty = options.penalty_per_parameter * extra * log_n * noise_variance;
    if (rich < options.max_residual_ratio * simple && rich < simple - penalty)
      chosen = t;
  }
  return chosen;
}

} // namespace hps
