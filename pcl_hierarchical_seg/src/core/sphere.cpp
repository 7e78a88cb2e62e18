#include <pcl_hierarchical_seg/core/linear_algebra.h>
#include <pcl_hierarchical_seg/core/regular_solve.h>
#include <pcl_hierarchical_seg/core/sphere.h>

#include <cmath>

namespace hps {

double
Sphere::signedDistance(const Eigen::Vector3d& p) const
{
  return (p - center).norm() - radius;
}

double
Sphere::distance(const Eigen::Vector3d& p) const
{
  return std::abs(signedDistance(p));
}

Eigen::Vector3d
Sphere::project(const Eigen::Vector3d& p) const
{
  return center + radius * normalAt(p);
}

Eigen::Vector3d
Sphere::normalAt(const Eigen::Vector3d& p) const
{
  const Eigen::Vector3d v = p - center;
  const double len = v.norm();
  return len > 0 ? Eigen::Vector3d(v / len) : Eigen::Vector3d::UnitZ();
}

FitStatus
fitSphere(const PointSubset& points, Sphere& sphere)
{
  if (points.size < 4)
    return FitStatus::TooFewPoints;
  double sw = 0;
  Eigen::Vector3d sp = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < points.size; ++i) {
    const double w = points.weight(i);
    sw += w;
    sp += w * points.position(i);
  }
  if (!(sw > 0))
    return FitStatus::Degenerate;
  const Eigen::Vector3d centroid = sp / sw;
  // Spread, for scale-free conditioning.
  double spread2 = 0;
  for (std::size_t i = 0; i < points.size; ++i)
    spread2 += points.weight(i) * (points.position(i) - centroid).squaredNorm();
  spread2 /= sw;
  if (!(spread2 > 0))
    return FitStatus::Degenerate;
  const double s = std::sqrt(spread2);
  // Eq. (1) in u = (p - centroid) / s: rows [2u, 1] against |u|^2, unknowns
  // [c, r^2 - |c|^2]. Each row is weighted by sqrt(w), so the normal matrix is sum w r r^T.
  Eigen::Matrix4d n = Eigen::Matrix4d::Zero();
  Eigen::Vector4d b = Eigen::Vector4d::Zero();
  for (std::size_t i = 0; i < points.size; ++i) {
    const double w = points.weight(i);
    const Eigen::Vector3d u = (points.position(i) - centroid) / s;
    const Eigen::Vector4d r(2 * u.x(), 2 * u.y(), 2 * u.z(), 1.0);
    n.noalias() += w * r * r.transpose();
    b.noalias() += w * u.squaredNorm() * r;
  }
  // Coplanar points leave one direction of (c, e) free: every sphere through their circle.
  Eigen::Vector4d x;
  if (!solveIfRegular<4>(n, b, 1e-13, x))
    return FitStatus::Degenerate;
  const double r2 = x(3) + x.head<3>().squaredNorm();
  if (!(r2 > 0))
    return FitStatus::Degenerate;
  sphere.center = centroid + s * x.head<3>();
  sphere.radius = s * std::sqrt(r2);
  return sphere.center.allFinite() && std::isfinite(sphere.radius) ? FitStatus::Ok
                                                                   : FitStatus::Degenerate;
}

} // namespace hps
