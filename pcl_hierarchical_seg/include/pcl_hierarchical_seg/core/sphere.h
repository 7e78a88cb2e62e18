#pragma once
/// \file sphere.h
/// \brief The sphere primitive (paper section 4.1, eq. 1 with the weighting erratum fixed).

#include <pcl_hierarchical_seg/core/fit_status.h>
#include <pcl_hierarchical_seg/core/point_subset.h>

#include <Eigen/Core>

namespace hps {

/// The sphere {x : |x - center| = radius}.
struct Sphere
{
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 1.0;

  /// Distance to the surface, positive on the side normalAt() points to.
  double
  signedDistance(const Eigen::Vector3d& p) const;
  double
  distance(const Eigen::Vector3d& p) const;
  Eigen::Vector3d
  project(const Eigen::Vector3d& p) const;
  /// Outward unit normal at the projection of p.
  Eigen::Vector3d
  normalAt(const Eigen::Vector3d& p) const;
};

/// Weighted algebraic sphere fit (paper eq. 1). The paper's A := W[...] weights the squared
/// residuals by w^2; here each row is scaled by sqrt(w) so that weights act linearly
/// (PAPER_NOTES). Computed around the subset's centroid and in units of its spread, so the
/// conditioning test does not depend on scale. Fails (Degenerate) on coplanar points, for
/// which every sphere through their circle fits equally well.
FitStatus
fitSphere(const PointSubset& points, Sphere& sphere);

} // namespace hps
