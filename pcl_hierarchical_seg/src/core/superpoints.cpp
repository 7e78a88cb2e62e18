#include <pcl_hierarchical_seg/core/cluster_statistics.h>
#include <pcl_hierarchical_seg/core/parallel_sort.h>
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
  // Seeds flattest first; flatness equal to round-off (1e-9 of the diagonal) counts as a tie,
  // and ties, like the order in which a point's neighbours are tried, go by the points'
  // places (cluster_statistics.h), not their indices: shuffled, moved or scaled input grows
  // the same superpoints.
  const std::vector<std::uint64_t> place = placeKeys(positions);
  std::vector<std::int64_t> level(n);
  for (std::size_t i = 0; i < n; ++i)
    level[i] = std::llround(std::min(flatness[i], 1e9) * 1e9);
  std::vector<PointIndex> seeds(n);
  std::iota(seeds.begin(), seeds.end(), 0);
  sortInParallel(
      seeds.begin(), seeds.end(),
      [&](PointIndex a, PointIndex b) {
        if (level[a] != level[b])
          return level[a] < level[b];
        return place[a] != place[b] ? place[a] < place[b] : a < b;
      },
      options.threads);
  const double step_cos = std::cos(options.max_normal_step);
  const double seed_cos =
      std::cos(std::min(2 * options.max_normal_step, 3.14159265358979323846 / 2));
  const double r2 = options.max_radius * options.max_radius;
  std::uint32_t next = 0;
  std::deque<PointIndex> frontier;
  std::vector<PointIndex> around;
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
      around.assign(graph.begin(p), graph.end(p));
      std::sort(around.begin(), around.end(), [&](PointIndex a, PointIndex b) {
        return place[a] != place[b] ? place[a] < place[b] : a < b;
      });
      for (const PointIndex* q = around.data();
           q != around.data() + around.size() && size < options.max_size; ++q) {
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
