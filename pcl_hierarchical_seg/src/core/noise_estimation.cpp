#include <pcl_hierarchical_seg/core/linear_algebra.h>
#include <pcl_hierarchical_seg/core/noise_estimation.h>
#include <pcl_hierarchical_seg/core/spatial_order.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <omp.h>
#include <stdexcept>

namespace hps {

std::vector<double>
quadricResiduals(const std::vector<Eigen::Vector3d>& positions,
                 const std::vector<Eigen::Vector3d>& normals, const KnnTable& table,
                 std::size_t k, int threads)
{
  requireTableOf(table, positions, "quadricResiduals");
  requireNormals(normals, positions.size(), "quadricResiduals");
  const std::size_t cols = table.columnsFor(k);
  const std::size_t n = positions.size();
  std::vector<double> out(n, std::numeric_limits<double>::quiet_NaN());
  if (cols + 1 < 7)
    return out; // six parameters need at least seven points
  const int nthreads = threads > 0 ? threads : omp_get_max_threads();
  using Vector6d = Eigen::Matrix<double, 6, 1>;
  using Matrix6d = Eigen::Matrix<double, 6, 6>;
#pragma omp parallel for schedule(static) num_threads(nthreads)
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& p = positions[i];
    const Eigen::Vector3d nz = normals[i].normalized();
    const Eigen::Vector3d ex = anyPerpendicular(nz), ey = nz.cross(ex);
    const PointIndex* row = table.row(i);
    // Scale the tangent coordinates by the neighbourhood radius for conditioning.
    const double radius = std::sqrt(static_cast<double>(table.sqDistanceRow(i)[cols - 1]));
    if (!(radius > 0))
      continue;
    Matrix6d ata = Matrix6d::Zero();
    Vector6d atb = Vector6d::Zero();
    double btb = 0;
    auto add = [&](const Eigen::Vector3d& q) {
      const Eigen::Vector3d v = q - p;
      const double x = v.dot(ex) / radius, y = v.dot(ey) / radius, z = v.dot(nz);
      const Vector6d a(x * x, x * y, y * y, x, y, 1.0);
      ata.noalias() += a * a.transpose();
      atb.noalias() += a * z;
      btb += z * z;
    };
    add(p);
    for (std::size_t j = 0; j < cols; ++j)
      add(positions[row[j]]);
    const Eigen::LDLT<Matrix6d> ldlt(ata);
    if (ldlt.info() != Eigen::Success ||
        !(ldlt.vectorD().minCoeff() > 1e-9 * ldlt.vectorD().maxCoeff()))
      continue;
    const Vector6d coef = ldlt.solve(atb);
    const double sse = std::max(0.0, btb - coef.dot(atb));
    const double dof = static_cast<double>(cols + 1) - 6.0;
    out[i] = std::sqrt(sse / dof);
  }
  return out;
}

double
noiseLevel(const std::vector<double>& quadric_residuals)
{
  std::vector<double> v;
  v.reserve(quadric_residuals.size());
  for (double r : quadric_residuals)
    if (std::isfinite(r))
      v.push_back(r);
  if (v.empty())
    return 0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

double
denseNoiseLevel(const std::vector<Eigen::Vector3d>& positions,
                const std::vector<Eigen::Vector3d>& normals, double noise, double spacing,
                std::size_t k, std::size_t k_spacing, int threads)
{
  requireNormals(normals, positions.size(), "denseNoiseLevel");
  // A few rounds: the level measured on the subsample is higher (less of the noise is
  // fitted), so the subsample may need to be sparser again.
  constexpr int kRounds = 3;
  constexpr std::size_t kMinPoints = 2000;
  const double measured = noise;
  double stride = 1;
  for (int round = 0; round < kRounds; ++round) {
    const double ratio = spacing > 0 ? noise / spacing : 0;
    if (!(ratio > kDenseNoiseRatio))
      break;
    // The spacing of a surface grows as the square root of the stride.
    stride = std::ceil(stride * (ratio / kDenseNoiseRatio) * (ratio / kDenseNoiseRatio));
    if (positions.size() / static_cast<std::size_t>(stride) < kMinPoints)
      break;
    const std::vector<PointIndex> chosen =
        zOrderStride(positions, static_cast<std::size_t>(stride));
    const std::vector<Eigen::Vector3d> sub_positions = gatherInOrder(positions, chosen);
    const std::vector<Eigen::Vector3d> sub_normals = gatherInOrder(normals, chosen);
    const KnnTable table = computeKnnTable(sub_positions, std::max(k, k_spacing), threads);
    spacing = medianNeighbourDistance(table, k_spacing);
    noise = noiseLevel(quadricResiduals(sub_positions, sub_normals, table, k, threads));
  }
  return std::max(noise, measured);
}

} // namespace hps
