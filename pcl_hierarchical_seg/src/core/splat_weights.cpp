#include <pcl_hierarchical_seg/core/splat_weights.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace hps {

std::vector<double>
splatWeights(const KnnTable& table, std::size_t k, double min_relative_area)
{
  if (!(min_relative_area >= 0 && min_relative_area <= 1))
    throw std::invalid_argument(
        "[hps::splatWeights] min_relative_area must be in [0, 1], not " +
        std::to_string(min_relative_area));
  const std::size_t n = table.size();
  std::vector<double> weights(n, 1.0);
  if (n < 2)
    return weights;
  const std::size_t column = table.columnsFor(k) - 1;
  // pi r^2 up to the constant pi, which the normalisation removes.
  double mean = 0;
  for (std::size_t i = 0; i < n; ++i) {
    weights[i] = table.sqDistanceRow(i)[column];
    mean += weights[i] / static_cast<double>(n);
  }
  if (!(mean > 0))
    return std::vector<double>(n, 1.0);
  const double floor = min_relative_area * mean;
  double floored_mean = 0;
  for (double& w : weights) {
    w = std::max(w, floor);
    floored_mean += w / static_cast<double>(n);
  }
  for (double& w : weights)
    w /= floored_mean;
  return weights;
}

} // namespace hps
