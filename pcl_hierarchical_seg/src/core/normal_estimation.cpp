#include <pcl_hierarchical_seg/core/cluster_statistics.h>
#include <pcl_hierarchical_seg/core/linear_algebra.h>
#include <pcl_hierarchical_seg/core/normal_estimation.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hps {

namespace {

/// The Gaussian scale h^2 of point i (its farthest neighbour), 0 for a coincident
/// neighbourhood.
double
farthestSq(const KnnTable& table, std::size_t i, std::size_t k)
{
  return k == 0 ? 0.0 : static_cast<double>(table.sqDistanceRow(i)[k - 1]);
}

/// theta(t) = exp(-t^2 / h^2); uniform when h = 0 (all neighbours on the point).
double
gaussian(double t2, double h2)
{
  return h2 > 0 ? std::exp(-t2 / h2) : 1.0;
}

/// The Gaussian scale h^2 shared by every point under GaussianGlobal weighting (the mean
/// farthest-neighbour distance, squared), 0 otherwise.
double
globalScaleSq(const KnnTable& table, std::size_t n, std::size_t k, NormalWeighting weighting)
{
  if (weighting != NormalWeighting::GaussianGlobal || k == 0)
    return 0;
  double sum_h = 0;
  for (std::size_t i = 0; i < n; ++i)
    sum_h += std::sqrt(farthestSq(table, i, k));
  return (sum_h / static_cast<double>(n)) * (sum_h / static_cast<double>(n));
}

struct PlaneFit
{
  Eigen::Vector3d normal;
  double residual;
  bool degenerate;
};

/// The weighted least-squares plane of point i and its first k neighbours.
PlaneFit
fitWeightedPlane(const std::vector<Eigen::Vector3d>& positions, const KnnTable& table,
                 std::size_t i, std::size_t k, NormalWeighting weighting, double global_h2)
{
  const Eigen::Vector3d& p = positions[i];
  const PointIndex* row = table.row(i);
  const float* d2 = table.sqDistanceRow(i);
  const double h2 = weighting == NormalWeighting::GaussianPerPoint ? farthestSq(table, i, k)
                    : weighting == NormalWeighting::GaussianGlobal ? global_h2
                                                                   : 0.0;
  // Two passes, relative to p (no cancellation): the weighted centroid, then the covariance.
  double sw = 1.0; // the point itself, at t = 0
  Eigen::Vector3d sq = Eigen::Vector3d::Zero();
  for (std::size_t c = 0; c < k; ++c) {
    const double w = gaussian(d2[c], h2);
    sw += w;
    sq += w * (positions[row[c]] - p);
  }
  const Eigen::Vector3d centroid = sq / sw;
  Eigen::Matrix3d cov = centroid * centroid.transpose(); // the point itself
  for (std::size_t c = 0; c < k; ++c) {
    const Eigen::Vector3d q = positions[row[c]] - p - centroid;
    cov.noalias() += gaussian(d2[c], h2) * q * q.transpose();
  }
  const SymmetricEigen3 eig = symmetricEigen3(cov);
  // No plane: every point on one spot (trace 0) or on one line (a single non-zero spread).
  if (!(eig.values(1) > 1e-12 * eig.values(2)))
    return { eig.values(2) > 0 ? anyPerpendicular(eig.vectors.col(2))
                               : Eigen::Vector3d::UnitZ().eval(),
             0.0, true };
  return { eig.vectors.col(0), std::sqrt(std::max(eig.values(0), 0.0) / sw), false };
}

} // namespace

NormalEstimate
estimateNormals(const std::vector<Eigen::Vector3d>& positions, const KnnTable& table,
                const NormalEstimationParams& params)
{
  requireTableOf(table, positions, "estimateNormals");
  const std::size_t n = positions.size();
  const std::size_t k = n > 1 ? table.columnsFor(params.k) : 0;
  const double global_h2 = globalScaleSq(table, n, k, params.weighting);
  NormalEstimate out;
  out.normals.resize(n);
  out.plane_residuals.resize(n);
  out.degenerate = countInParallel(n, params.threads, [&](std::size_t i) {
    const PlaneFit f = fitWeightedPlane(positions, table, i, k, params.weighting, global_h2);
    out.normals[i] = f.normal;
    out.plane_residuals[i] = f.residual;
    return f.degenerate;
  });
  return out;
}

std::size_t
widenNormals(const std::vector<Eigen::Vector3d>& positions, const KnnTable& wide_table,
             const NormalEstimationParams& params, NormalEstimate& estimate)
{
  requireTableOf(wide_table, positions, "widenNormals");
  const std::size_t n = positions.size();
  if (estimate.normals.size() != n || estimate.plane_residuals.size() != n)
    throw std::invalid_argument("widenNormals: the estimate is not of these points");
  if (n <= 1 || params.k_wide <= params.k)
    return 0;
  const std::size_t k = wide_table.columnsFor(params.k);
  const std::size_t kw = wide_table.columnsFor(params.k_wide);
  // The same weights as the k-neighbourhood's fit (GaussianGlobal's scale is that of k).
  const double global_h2 = globalScaleSq(wide_table, n, k, params.weighting);
  return countInParallel(n, params.threads, [&](std::size_t i) {
    // A residual of 0: no plane (degenerate) or an exact one, whose normal is already exact.
    const double own = estimate.plane_residuals[i];
    if (!(own > 0))
      return false;
    const PlaneFit wide =
        fitWeightedPlane(positions, wide_table, i, kw, params.weighting, global_h2);
    if (wide.degenerate || wide.residual > params.wide_ratio * own)
      return false;
    estimate.normals[i] = wide.normal;
    return true;
  });
}

std::size_t
spreadNormals(const std::vector<Eigen::Vector3d>& positions, const KnnTable& table,
              const NormalEstimationParams& params, int rounds, NormalEstimate& estimate)
{
  requireTableOf(table, positions, "spreadNormals");
  const std::size_t n = positions.size();
  if (estimate.normals.size() != n)
    throw std::invalid_argument("spreadNormals: the estimate is not of these points");
  if (n <= 1 || rounds < 1)
    return 0;
  const std::size_t k = table.columnsFor(params.k);
  // Algorithm 1's plane moments (cluster_statistics.h): each point's about itself, so the
  // bump's covariance does not lose its small spread to cancellation against the position.
  std::vector<PlaneMoments> current(n), next(n);
  for (std::size_t i = 0; i < n; ++i)
    current[i] = PlaneMoments::ofPoint(positions[i], 1.0);
  for (int round = 0; round < rounds; ++round) {
    countInParallel(n, params.threads, [&](std::size_t i) {
      PlaneMoments& m = next[i];
      m = current[i];
      const PointIndex* row = table.row(i);
      for (std::size_t c = 0; c < k; ++c)
        m.absorb(current[row[c]]);
      return false;
    });
    current.swap(next);
  }
  return countInParallel(n, params.threads, [&](std::size_t i) {
    const SymmetricEigen3 eig = symmetricEigen3(current[i].scatter());
    if (!(eig.values(1) > 1e-12 * eig.values(2)))
      return false; // no plane: the point keeps its own normal
    estimate.normals[i] = eig.vectors.col(0);
    return true;
  });
}

} // namespace hps
