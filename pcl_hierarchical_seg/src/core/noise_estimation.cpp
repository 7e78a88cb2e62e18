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

namespace {

/// The residual of point i's quadratic height field (see quadricResiduals), NaN when its
/// neighbourhood does not determine the fit. Flipping the normal flips the signs of the
/// tangent frame's first axis and of the heights exactly (anyPerpendicular(-n) is
/// -anyPerpendicular(n)), so the residual is the same to the last bit either way.
double
quadricResidualAt(std::size_t i, const std::vector<Eigen::Vector3d>& positions,
                  const std::vector<Eigen::Vector3d>& normals, const KnnTable& table,
                  std::size_t cols)
{
  using Vector6d = Eigen::Matrix<double, 6, 1>;
  using Matrix6d = Eigen::Matrix<double, 6, 6>;
  const Eigen::Vector3d& p = positions[i];
  const Eigen::Vector3d nz = normals[i].normalized();
  const Eigen::Vector3d ex = anyPerpendicular(nz), ey = nz.cross(ex);
  const PointIndex* row = table.row(i);
  // Scale the tangent coordinates by the neighbourhood radius for conditioning.
  const double radius = std::sqrt(static_cast<double>(table.sqDistanceRow(i)[cols - 1]));
  if (!(radius > 0))
    return std::numeric_limits<double>::quiet_NaN();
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
    return std::numeric_limits<double>::quiet_NaN();
  const Vector6d coef = ldlt.solve(atb);
  const double sse = std::max(0.0, btb - coef.dot(atb));
  const double dof = static_cast<double>(cols + 1) - 6.0;
  return std::sqrt(sse / dof);
}

std::vector<double>
quadricResidualsWhere(const std::vector<Eigen::Vector3d>& positions,
                      const std::vector<Eigen::Vector3d>& normals, const KnnTable& table,
                      std::size_t k, int threads, std::vector<double> out,
                      const std::vector<char>* only)
{
  requireTableOf(table, positions, "quadricResiduals");
  requireNormals(normals, positions.size(), "quadricResiduals");
  const std::size_t cols = table.columnsFor(k);
  const std::size_t n = positions.size();
  if (cols + 1 < 7) // six parameters need at least seven points
    return std::vector<double>(n, std::numeric_limits<double>::quiet_NaN());
  const int nthreads = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for schedule(static) num_threads(nthreads)
  for (std::size_t i = 0; i < n; ++i)
    if (!only || (*only)[i])
      out[i] = quadricResidualAt(i, positions, normals, table, cols);
  return out;
}

} // namespace

std::vector<double>
quadricResiduals(const std::vector<Eigen::Vector3d>& positions,
                 const std::vector<Eigen::Vector3d>& normals, const KnnTable& table,
                 std::size_t k, int threads)
{
  return quadricResidualsWhere(positions, normals, table, k, threads,
                               std::vector<double>(positions.size()), nullptr);
}

std::vector<double>
updateQuadricResiduals(const std::vector<Eigen::Vector3d>& positions,
                       const std::vector<Eigen::Vector3d>& normals, const KnnTable& table,
                       std::size_t k, std::vector<double> previous,
                       const std::vector<char>& changed, int threads)
{
  if (previous.size() != positions.size() || changed.size() != positions.size())
    throw std::invalid_argument(
        "updateQuadricResiduals: one previous residual and one flag per point are needed");
  return quadricResidualsWhere(positions, normals, table, k, threads, std::move(previous),
                               &changed);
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
