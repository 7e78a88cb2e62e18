#include <pcl_hierarchical_seg/core/linear_algebra.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <cmath>

namespace hps {

SymmetricEigen3
symmetricEigen3(const Eigen::Matrix3d& m)
{
  // The iterative solver: computeDirect() (closed form) loses digits on the nearly
  // degenerate spectra that noise-free planes and cylinders produce.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(m);
  SymmetricEigen3 out;
  out.values = solver.eigenvalues();
  out.vectors = solver.eigenvectors();
  if (out.vectors.determinant() < 0)
    out.vectors.col(2) = -out.vectors.col(2);
  return out;
}

Eigen::Vector3d
anyPerpendicular(const Eigen::Vector3d& v)
{
  // Cross with the coordinate axis least aligned with v (ties: the lowest index).
  Eigen::Index least = 0;
  v.cwiseAbs().minCoeff(&least);
  return v.cross(Eigen::Vector3d::Unit(least)).normalized();
}

void
CircleFit2::add(const Eigen::Vector2d& q, double w)
{
  const double z = q.squaredNorm();
  sw_ += w;
  sx_ += w * q.x();
  sy_ += w * q.y();
  sxx_ += w * q.x() * q.x();
  sxy_ += w * q.x() * q.y();
  syy_ += w * q.y() * q.y();
  sxz_ += w * q.x() * z;
  syz_ += w * q.y() * z;
  sz_ += w * z;
  szz_ += w * z * z;
  ++count_;
}

bool
CircleFit2::solve(Eigen::Vector2d& center, double& radius) const
{
  if (count_ < 3 || !(sw_ > 0))
    return false;
  // Work in units of the spread s so that the conditioning test is scale-free:
  // x' = x / s scales a moment of order k by s^-k.
  const double s2 = (sxx_ + syy_) / sw_;
  if (!(s2 > 0))
    return false;
  const double s = std::sqrt(s2);
  const double sx = sx_ / s, sy = sy_ / s;
  const double sxx = sxx_ / s2, sxy = sxy_ / s2, syy = syy_ / s2;
  const double sxz = sxz_ / (s2 * s), syz = syz_ / (s2 * s), sz = sz_ / s2;
  // Unknowns (cx, cy, e) with e = r^2 - |c|^2; the residual of a point is
  // z - 2 cx x - 2 cy y - e, so the normal equations are N u = b with rows [2x, 2y, 1].
  Eigen::Matrix3d n;
  n << 4 * sxx, 4 * sxy, 2 * sx, 4 * sxy, 4 * syy, 2 * sy, 2 * sx, 2 * sy, sw_;
  const Eigen::Vector3d b(2 * sxz, 2 * syz, sz);
  const SymmetricEigen3 eig = symmetricEigen3(n);
  if (!(eig.values(0) > 1e-13 * eig.values(2)))
    return false; // collinear points: no circle
  const Eigen::Vector3d u =
      eig.vectors * ((eig.vectors.transpose() * b).cwiseQuotient(eig.values));
  const double r2 = u(2) + u.head<2>().squaredNorm();
  if (!(r2 > 0) || !std::isfinite(r2))
    return false;
  center = u.head<2>() * s;
  radius = std::sqrt(r2) * s;
  return std::isfinite(center.x()) && std::isfinite(center.y()) && std::isfinite(radius);
}

} // namespace hps
