#include <pcl_hierarchical_seg/core/normal_sharpening.h>

#include <cmath>
#include <omp.h>
#include <stdexcept>

namespace hps {

std::size_t
sharpenNormals(const std::vector<Eigen::Vector3d>& positions,
               std::vector<Eigen::Vector3d>& normals,
               const std::vector<double>& plane_residuals, const KnnTable& table, std::size_t k,
               double tolerance, int threads, std::vector<char>* changed_points)
{
  requireTableOf(table, positions, "sharpenNormals");
  requireNormals(normals, positions.size(), "sharpenNormals");
  if (plane_residuals.size() != positions.size())
    throw std::invalid_argument("sharpenNormals: one plane residual per point is needed");
  const std::size_t cols = table.columnsFor(k);
  const std::vector<Eigen::Vector3d> before = normals;
  if (changed_points)
    changed_points->assign(positions.size(), 0);
  const int nthreads = threads > 0 ? threads : omp_get_max_threads();
  std::size_t changed = 0;
#pragma omp parallel for schedule(static) num_threads(nthreads) reduction(+ : changed)
  for (std::size_t i = 0; i < positions.size(); ++i) {
    std::size_t best = i;
    const PointIndex* row = table.row(i);
    for (std::size_t c = 0; c < cols; ++c) {
      const std::size_t j = row[c];
      // Plane through p_j with normal n_j: it must pass within the tolerance of p_i.
      // Clearly better only: residuals that differ by round-off (noise-free faces, float
      // input far from the origin) must not flip the choice, or the output would depend on
      // the input's position.
      if (plane_residuals[j] < 0.5 * plane_residuals[best] - 0.01 * tolerance &&
          std::abs(before[j].dot(positions[i] - positions[j])) <= tolerance)
        best = j;
    }
    if (best != i) {
      normals[i] =
          before[best].dot(before[i]) >= 0 ? before[best] : Eigen::Vector3d(-before[best]);
      ++changed;
      if (changed_points)
        (*changed_points)[i] = 1;
    }
  }
  return changed;
}

} // namespace hps
