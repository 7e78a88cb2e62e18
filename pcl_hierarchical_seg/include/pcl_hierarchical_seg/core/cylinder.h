#pragma once
/// \file cylinder.h
/// \brief The cylinder primitive (paper section 4.2).

#include <pcl_hierarchical_seg/core/fit_status.h>
#include <pcl_hierarchical_seg/core/point_subset.h>

#include <Eigen/Core>

namespace hps {

/// The infinite cylinder of the given radius around the line axis_point + t * axis_dir.
struct Cylinder
{
  Eigen::Vector3d axis_point = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_dir = Eigen::Vector3d::UnitZ(); ///< unit
  double radius = 1.0;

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
};

/// Cylinder fit from normals (paper section 4.2): the axis is the direction most orthogonal
/// to the normals (smallest eigenvector of sum w n n^T), then a weighted algebraic circle fit
/// of the points projected on the plane orthogonal to it. The axis point returned is the
/// projection of the weighted centroid on the axis (the paper's point in the plane through
/// the origin is equally valid but far from the data). Needs normals; fails (Degenerate)
/// when the normals are all parallel (a plane) or the projected points are collinear.
FitStatus
fitCylinder(const PointSubset& points, Cylinder& cylinder);

} // namespace hps
