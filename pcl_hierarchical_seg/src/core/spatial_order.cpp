#include <pcl_hierarchical_seg/core/spatial_order.h>

#include <algorithm>
#include <utility>

namespace hps {

std::uint64_t
mortonCode(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, double cell)
{
  // Spreads the low 21 bits of v to every third bit.
  const auto spread = [](std::uint64_t v) {
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffULL;
    v = (v | v << 16) & 0x1f0000ff0000ffULL;
    v = (v | v << 8) & 0x100f00f00f00f00fULL;
    v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
  };
  const auto q = [&](int axis) {
    const double c = (p[axis] - lo[axis]) / cell;
    return static_cast<std::uint64_t>(std::clamp(c, 0.0, double((1 << 21) - 1)));
  };
  return spread(q(0)) | spread(q(1)) << 1 | spread(q(2)) << 2;
}

std::vector<PointIndex>
mortonOrder(const std::vector<Eigen::Vector3d>& positions)
{
  std::vector<PointIndex> order;
  if (positions.empty())
    return order;
  Eigen::Vector3d lo = positions[0], hi = positions[0];
  for (const Eigen::Vector3d& p : positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double cell = std::max((hi - lo).maxCoeff(), 1e-300) / double((1 << 21) - 1);
  std::vector<std::pair<std::uint64_t, PointIndex>> keys(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i)
    keys[i] = { mortonCode(positions[i], lo, cell), static_cast<PointIndex>(i) };
  std::sort(keys.begin(), keys.end());
  order.resize(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i)
    order[i] = keys[i].second;
  return order;
}

std::vector<PointIndex>
zOrderStride(const std::vector<Eigen::Vector3d>& positions, std::size_t stride)
{
  const std::vector<PointIndex> order = mortonOrder(positions);
  std::vector<PointIndex> chosen;
  chosen.reserve(order.size() / std::max<std::size_t>(stride, 1) + 1);
  for (std::size_t j = 0; j < order.size(); j += std::max<std::size_t>(stride, 1))
    chosen.push_back(order[j]);
  return chosen;
}

} // namespace hps
