#include <pcl_hierarchical_seg/core/superpoints.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <numeric>
#include <stdexcept>

namespace hps {

std::vector<std::uint32_t>
growSuperpoints(const std::vector<Eigen::Vector3d>& positions,
                const std::vector<Eigen::Vector3d>& normals, const NeighbourGraph& graph,
                const std::vector<double>& flatness, const SuperpointOptions& options)
{
  const std::size_t n = positions.size();
  if (normals.size() != n || graph.size() != n || flatness.size() != n)
    throw std::invalid_argument("growSuperpoints: positions, normals, graph and flatness must "
                                "have one entry per point");
  constexpr std::uint32_t kFree = 0xFFFFFFFFu;
  std::vector<std::uint32_t> label(n, kFree);
  std::vector<PointIndex> seeds(n);
  std::iota(seeds.begin(), seeds.end(), 0);
  std::stable_sort(seeds.begin(), seeds.end(),
                   [&](PointIndex a, PointIndex b) { return flatness[a] < flatness[b]; });
  const double step_cos = std::cos(options.max_normal_step);
  const double seed_cos =
      std::cos(std::min(2 * options.max_normal_step, 3.14159265358979323846 / 2));
  const double r2 = options.max_radius * options.max_radius;
  std::uint32_t next = 0;
  std::deque<PointIndex> frontier;
  for (PointIndex seed : seeds) {
    if (label[seed] != kFree)
      continue;
    const std::uint32_t id = next++;
    label[seed] = id;
    std::size_t size = 1;
    frontier.assign(1, seed);
    while (!frontier.empty() && size < options.max_size) {
      const PointIndex p = frontier.front();
      frontier.pop_front();
      for (const PointIndex* q = graph.begin(p); q != graph.end(p) && size < options.max_size;
           ++q) {
        if (label[*q] != kFree)
          continue;
        const Eigen::Vector3d& x = positions[*q];
        if ((x - positions[seed]).squaredNorm() > r2)
          continue;
        if (normals[*q].dot(normals[p]) < step_cos || normals[*q].dot(normals[seed]) < seed_cos)
          continue;
        if (std::abs(normals[p].dot(x - positions[p])) > options.plane_tolerance)
          continue;
        label[*q] = id;
        ++size;
        frontier.push_back(*q);
      }
    }
  }
  return label;
}

} // namespace hps
