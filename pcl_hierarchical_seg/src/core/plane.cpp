#include <pcl_hierarchical_seg/core/linear_algebra.h>
#include <pcl_hierarchical_seg/core/plane.h>

#include <cmath>

namespace hps {

double
Plane::distance(const Eigen::Vector3d& p) const
{
  return std::abs(signedDistance(p));
}

Eigen::Vector3d
Plane::project(const Eigen::Vector3d& p) const
{
  return p - signedDistance(p) * normal;
}

Eigen::Vector3d
Plane::normalAt(const Eigen::Vector3d&) const
{
  return normal;
}

FitStatus
fitPlane(const PointSubset& points, Plane& plane)
{
  if (points.size < 3)
    return FitStatus::TooFewPoints;
  // Two passes (centroid, then covariance about it) rather than raw moments: the clustering
  // fits small clusters far from the origin, where raw moments cancel catastrophically.
  double sw = 0;
  Eigen::Vector3d sp = Eigen::Vector3d::Zero();
  Eigen::Vector3d sn = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < points.size; ++i) {
    const double w = points.weight(i);
    sw += w;
    sp += w * points.position(i);
    if (points.hasNormals())
      sn += w * points.normal(i);
  }
  if (!(sw > 0))
    return FitStatus::Degenerate;
  const Eigen::Vector3d centroid = sp / sw;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < points.size; ++i) {
    const Eigen::Vector3d q = points.position(i) - centroid;
    cov.noalias() += points.weight(i) * q * q.transpose();
  }
  const SymmetricEigen3 eig = symmetricEigen3(cov);
  // Coincident points: no spread at all. Collinear points: a one-dimensional spread.
  if (!(eig.values(2) > 0) || !(eig.values(1) > 1e-12 * eig.values(2)))
    return FitStatus::Degenerate;
  Eigen::Vector3d n = eig.vectors.col(0);
  if (points.hasNormals() && n.dot(sn) < 0)
    n = -n;
  plane.normal = n;
  plane.d = -n.dot(centroid);
  return std::isfinite(plane.d) ? FitStatus::Ok : FitStatus::Degenerate;
}

} // namespace hps
