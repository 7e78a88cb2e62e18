#pragma once
/// \file cone.h
/// \brief The cone primitive (paper section 4.3, with the residual erratum fixed).

#include <pcl_hierarchical_seg/core/fit_status.h>
#include <pcl_hierarchical_seg/core/point_subset.h>

#include <Eigen/Core>

namespace hps {

/// One nappe of a circular cone: points x with <x - apex, axis_dir> >= 0 at angle half_angle
/// from the axis. axis_dir points from the apex into the cone (towards the opening), as in
/// PCL's SACMODEL_CONE. half_angle is in radians, in (0, pi/2).
struct Cone
{
  Eigen::Vector3d apex = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_dir = Eigen::Vector3d::UnitZ(); ///< unit, apex towards the opening
  double half_angle = 0.5;                             ///< radians

  /// Exact distance to the nappe; a point whose foot point would fall behind the apex is
  /// nearest to the apex itself.
  /// Distance to the surface, positive on the side normalAt() points to.
  double
  signedDistance(const Eigen::Vector3d& p) const;
  double
  distance(const Eigen::Vector3d& p) const;
  Eigen::Vector3d
  project(const Eigen::Vector3d& p) const;
  /// Unit normal at the projection of p, pointing away from the axis.
  Eigen::Vector3d
  normalAt(const Eigen::Vector3d& p) const;
  /// The same two with sin(half_angle) and cos(half_angle) given, for loops over many
  /// points (the same values: the sine and cosine are all that is computed differently).
  double
  signedDistance(const Eigen::Vector3d& p, double sin_half, double cos_half) const;
  Eigen::Vector3d
  normalAt(const Eigen::Vector3d& p, double sin_half, double cos_half) const;
};

/// Cone fit from normals (paper section 4.3): the axis is the normal of the plane that best
/// fits the Gauss map, the apex the least-squares intersection of the rulings
/// d_i = c - (n_i . c) n_i, and the half-angle the exact minimiser of the geometric residual
/// (smallest eigenvector of a 2x2 matrix, PAPER_NOTES) instead of the paper's approximate
/// tan(theta). Needs normals; fails (Degenerate) when the normals do not span a circle of
/// the Gauss map (a plane), when the rulings are parallel (a cylinder: no apex), or when
/// the angle is not strictly between 0 and pi/2.
FitStatus
fitCone(const PointSubset& points, Cone& cone);

} // namespace hps
