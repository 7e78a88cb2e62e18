#include <pcl_hierarchical_seg/core/cone.h>
#include <pcl_hierarchical_seg/core/linear_algebra.h>

#include <Eigen/Eigenvalues>

#include <cmath>

namespace hps {

namespace {
/// Coordinates of p in the cone's meridian half-plane.
Meridian
meridianOf(const Cone& c, const Eigen::Vector3d& p)
{
  return hps::meridianOf(p - c.apex, c.axis_dir);
}
} // namespace

double
Cone::signedDistance(const Eigen::Vector3d& p) const
{
  return signedDistance(p, std::sin(half_angle), std::cos(half_angle));
}

double
Cone::signedDistance(const Eigen::Vector3d& p, double sn, double cs) const
{
  const Meridian m = meridianOf(*this, p);
  // Position of the foot point along the ruling (apex at 0); behind the apex the apex itself
  // is the nearest point of the nappe, and such points are outside.
  const double along = m.rho * sn + m.h * cs;
  if (along <= 0)
    return std::sqrt(m.rho * m.rho + m.h * m.h);
  return m.rho * cs - m.h * sn;
}

double
Cone::distance(const Eigen::Vector3d& p) const
{
  return std::abs(signedDistance(p));
}

Eigen::Vector3d
Cone::project(const Eigen::Vector3d& p) const
{
  const Meridian m = meridianOf(*this, p);
  const double sn = std::sin(half_angle), cs = std::cos(half_angle);
  const double along = m.rho * sn + m.h * cs;
  if (along <= 0)
    return apex;
  return apex + along * (sn * m.radial + cs * axis_dir);
}

Eigen::Vector3d
Cone::normalAt(const Eigen::Vector3d& p) const
{
  return normalAt(p, std::sin(half_angle), std::cos(half_angle));
}

Eigen::Vector3d
Cone::normalAt(const Eigen::Vector3d& p, double sn, double cs) const
{
  const Meridian m = meridianOf(*this, p);
  return cs * m.radial - sn * axis_dir;
}

FitStatus
fitCone(const PointSubset& points, Cone& cone)
{
  if (!points.hasNormals())
    return FitStatus::MissingNormals;
  if (points.size < 6)
    return FitStatus::TooFewPoints;
  // 1. Axis: the normal of the plane that best fits the Gauss map (the normals as points).
  double sw = 0;
  Eigen::Vector3d sn = Eigen::Vector3d::Zero(), sp = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < points.size; ++i) {
    const double w = points.weight(i);
    sw += w;
    sn += w * points.normal(i);
    sp += w * points.position(i);
  }
  if (!(sw > 0))
    return FitStatus::Degenerate;
  const Eigen::Vector3d mean_normal = sn / sw;
  const Eigen::Vector3d centroid = sp / sw;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < points.size; ++i) {
    const Eigen::Vector3d q = points.normal(i) - mean_normal;
    cov.noalias() += points.weight(i) * q * q.transpose();
  }
  const SymmetricEigen3 gauss = symmetricEigen3(cov);
  // The normals must span a circle of the Gauss map: a plane has a single normal, and an
  // arc too short to be told from a segment does not fix the plane of its circle.
  if (!(gauss.values(2) > 1e-12 * sw) || !(gauss.values(1) > 1e-10 * gauss.values(2)))
    return FitStatus::Degenerate;
  Eigen::Vector3d axis = gauss.vectors.col(0);

  // 2. Apex: the least-squares intersection of the rulings through each point, whose
  // direction is the axis projected on the tangent plane, d = c - (n . c) n.
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < points.size; ++i) {
    const Eigen::Vector3d& n = points.normal(i);
    Eigen::Vector3d d = axis - n.dot(axis) * n;
    const double len = d.norm();
    if (!(len > 1e-9))
      continue; // the normal is along the axis: this point fixes no ruling
    d /= len;
    const Eigen::Matrix3d mi = Eigen::Matrix3d::Identity() - d * d.transpose();
    const double w = points.weight(i);
    m.noalias() += w * mi;
    rhs.noalias() += w * mi * (points.position(i) - centroid);
  }
  const SymmetricEigen3 lines = symmetricEigen3(m);
  if (!(lines.values(0) > 1e-9 * lines.values(2)))
    return FitStatus::Degenerate; // parallel rulings: a cylinder, the apex is at infinity
  const Eigen::Vector3d apex =
      centroid +
      lines.vectors * ((lines.vectors.transpose() * rhs).cwiseQuotient(lines.values));

  // The axis points from the apex into the cone: the points lie at h > 0.
  if (axis.dot(centroid - apex) < 0)
    axis = -axis;

  // 3. Half-angle: minimise sum w (rho cos t - |h| sin t)^2 = u^T S u over the unit
  // u = (cos t, -sin t): the eigenvector of S with the smallest eigenvalue (PAPER_NOTES;
  // the paper's tan t = sum w rho / sum w |h| is only an approximation).
  Eigen::Matrix2d s = Eigen::Matrix2d::Zero();
  for (std::size_t i = 0; i < points.size; ++i) {
    const Eigen::Vector3d v = points.position(i) - apex;
    const double h = std::abs(v.dot(axis));
    const double rho = (v - v.dot(axis) * axis).norm();
    const Eigen::Vector2d x(rho, h);
    s.noalias() += points.weight(i) * x * x.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig2(s);
  Eigen::Vector2d u = eig2.eigenvectors().col(0);
  if (u(0) < 0)
    u = -u;
  const double angle = std::atan2(-u(1), u(0));
  constexpr double kMinAngle = 1e-6;
  if (!(angle > kMinAngle && angle < EIGEN_PI / 2 - kMinAngle))
    return FitStatus::Degenerate;
  cone.apex = apex;
  cone.axis_dir = axis;
  cone.half_angle = angle;
  return apex.allFinite() ? FitStatus::Ok : FitStatus::Degenerate;
}

} // namespace hps
