#include <pcl_hierarchical_seg/core/cylinder.h>
#include <pcl_hierarchical_seg/core/linear_algebra.h>

#include <cmath>

namespace hps {

namespace {
/// The component of p - axis_point orthogonal to the axis.
Eigen::Vector3d
radialPart(const Cylinder& c, const Eigen::Vector3d& p)
{
  const Eigen::Vector3d v = p - c.axis_point;
  return v - v.dot(c.axis_dir) * c.axis_dir;
}
} // namespace

double
Cylinder::signedDistance(const Eigen::Vector3d& p) const
{
  return radialPart(*this, p).norm() - radius;
}

double
Cylinder::distance(const Eigen::Vector3d& p) const
{
  return std::abs(signedDistance(p));
}

Eigen::Vector3d
Cylinder::project(const Eigen::Vector3d& p) const
{
  return p + (radius - radialPart(*this, p).norm()) * normalAt(p);
}

Eigen::Vector3d
Cylinder::normalAt(const Eigen::Vector3d& p) const
{
  const Eigen::Vector3d r = radialPart(*this, p);
  const double len = r.norm();
  return len > 0 ? Eigen::Vector3d(r / len) : anyPerpendicular(axis_dir);
}

FitStatus
fitCylinder(const PointSubset& points, Cylinder& cylinder)
{
  if (!points.hasNormals())
    return FitStatus::MissingNormals;
  if (points.size < 5)
    return FitStatus::TooFewPoints;
  double sw = 0;
  Eigen::Vector3d sp = Eigen::Vector3d::Zero();
  Eigen::Matrix3d nn = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < points.size; ++i) {
    const double w = points.weight(i);
    const Eigen::Vector3d& n = points.normal(i);
    sw += w;
    sp += w * points.position(i);
    nn.noalias() += w * n * n.transpose();
  }
  if (!(sw > 0))
    return FitStatus::Degenerate;
  // The axis is the direction most orthogonal to every normal.
  const SymmetricEigen3 eig = symmetricEigen3(nn);
  if (!(eig.values(1) > 1e-10 * eig.values(2)))
    return FitStatus::Degenerate; // parallel normals: a plane, the axis is not determined
  const Eigen::Vector3d axis = eig.vectors.col(0);
  const Eigen::Vector3d dx = eig.vectors.col(1);
  const Eigen::Vector3d dy = eig.vectors.col(2);
  const Eigen::Vector3d centroid = sp / sw;
  CircleFit2 circle;
  for (std::size_t i = 0; i < points.size; ++i) {
    const Eigen::Vector3d q = points.position(i) - centroid;
    circle.add(Eigen::Vector2d(q.dot(dx), q.dot(dy)), points.weight(i));
  }
  Eigen::Vector2d c2;
  double r = 0;
  if (!circle.solve(c2, r))
    return FitStatus::Degenerate;
  cylinder.axis_dir = axis;
  cylinder.axis_point = centroid + c2.x() * dx + c2.y() * dy;
  cylinder.radius = r;
  return cylinder.axis_point.allFinite() ? FitStatus::Ok : FitStatus::Degenerate;
}

} // namespace hps
