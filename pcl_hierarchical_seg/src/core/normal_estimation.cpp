#include <pcl_hierarchical_seg/core/linear_algebra.h>
#include <pcl_hierarchical_seg/core/normal_estimation.h>

#include <algorithm>
#include <cmath>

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

} // namespace

NormalEstimate
estimateNormals(const std::vector<Eigen::Vector3d>& positions, const KnnTable& table,
                const NormalEstimationParams& params)
{
  requireTableOf(table, positions, "estimateNormals");
  const std::size_t n = positions.size();
  const std::size_t k = n > 1 ? table.columnsFor(params.k) : 0;

  double global_h2 = 0;
  if (params.weighting == NormalWeighting::GaussianGlobal && k > 0) {
    double sum_h = 0;
    for (std::size_t i = 0; i < n; ++i)
      sum_h += std::sqrt(farthestSq(table, i, k));
    global_h2 = (sum_h / static_cast<double>(n)) * (sum_h / static_cast<double>(n));
  }

  NormalEstimate out;
  out.normals.resize(n);
  out.plane_residuals.resize(n);
  const std::size_t kw =
      n > 1 && params.k_wide > params.k ? table.columnsFor(params.k_wide) : 0;
  out.degenerate = countInParallel(n, params.threads, [&](std::size_t i) {
    const Eigen::Vector3d& p = positions[i];
    const PointIndex* row = table.row(i);
    const float* d2 = table.sqDistanceRow(i);
    struct PlaneFit
    {
      Eigen::Vector3d normal;
      double residual;
      bool degenerate;
    };
    // The weighted plane of the point and its first kk neighbours.
    const auto fitPlane = [&](std::size_t kk) -> PlaneFit {
      const double h2 = params.weighting == NormalWeighting::GaussianPerPoint
                            ? farthestSq(table, i, kk)
                        : params.weighting == NormalWeighting::GaussianGlobal ? global_h2
                                                                              : 0.0;
      // Two passes, relative to p (no cancellation): the weighted centroid, then the
      // covariance.
      double sw = 1.0; // the point itself, at t = 0
      Eigen::Vector3d sq = Eigen::Vector3d::Zero();
      for (std::size_t c = 0; c < kk; ++c) {
        const double w = gaussian(d2[c], h2);
        sw += w;
        sq += w * (positions[row[c]] - p);
      }
      const Eigen::Vector3d centroid = sq / sw;
      Eigen::Matrix3d cov = centroid * centroid.transpose(); // the point itself
      for (std::size_t c = 0; c < kk; ++c) {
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
    };
    PlaneFit f = fitPlane(k);
    if (kw > k && !f.degenerate) {
      const PlaneFit wide = fitPlane(kw);
      if (!wide.degenerate && wide.residual <= params.wide_ratio * f.residual)
        f.normal = wide.normal;
    }
    out.normals[i] = f.normal;
    out.plane_residuals[i] = f.residual;
    return f.degenerate;
  });
  return out;
}

} // namespace hps
