#pragma once
/// \file plane.h
/// \brief The plane primitive (paper section 4.1): fit, distance, projection, normal.

#include <pcl_hierarchical_seg/core/fit_status.h>
#include <pcl_hierarchical_seg/core/point_subset.h>

#include <Eigen/Core>

namespace hps {

/// The plane {x : normal . x + d = 0}, |normal| = 1.
struct Plane
{
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double d = 0.0;

  double
  signedDistance(const Eigen::Vector3d& p) const
  {
    return normal.dot(p) + d;
  }
  /// Euclidean distance from p to the plane.
  double
  distance(const Eigen::Vector3d& p) const;
  /// The point of the plane closest to p.
  Eigen::Vector3d
  project(const Eigen::Vector3d& p) const;
  /// The plane's unit normal (the same everywhere).
  Eigen::Vector3d
  normalAt(const Eigen::Vector3d& p) const;
};

/// Weighted least-squares plane: through the weighted centroid, normal = eigenvector of the
/// weighted covariance with the smallest eigenvalue (paper section 4.1). When the subset
/// has normals, the plane normal is oriented to agree with their weighted mean.
/// Fails (Degenerate) on coincident or collinear points.
FitStatus
fitPlane(const PointSubset& points, Plane& plane);

} // namespace hps
