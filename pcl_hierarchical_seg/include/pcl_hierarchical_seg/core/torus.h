#pragma once
/// \file torus.h
/// \brief The torus primitive (paper section 4.4, with the residual and sign errata fixed).

#include <pcl_hierarchical_seg/core/fit_status.h>
#include <pcl_hierarchical_seg/core/linear_algebra.h>
#include <pcl_hierarchical_seg/core/point_subset.h>

#include <Eigen/Core>

namespace hps {

/// The torus swept by a circle of radius minor_radius whose centre runs along the circle of
/// radius major_radius around axis_dir through center (the circular axis).
struct Torus
{
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_dir = Eigen::Vector3d::UnitZ(); ///< unit
  double major_radius = 2.0;                           ///< radius of the circular axis
  double minor_radius = 1.0;                           ///< radius of the generating circle

  /// Distance to the surface, positive on the side normalAt() points to.
  double
  signedDistance(const Eigen::Vector3d& p) const;
  double
  distance(const Eigen::Vector3d& p) const;
  Eigen::Vector3d
  project(const Eigen::Vector3d& p) const;
  /// Unit normal at the projection of p, pointing away from the circular axis.
  Eigen::Vector3d
  normalAt(const Eigen::Vector3d& p) const;
};

/// Which point of the circular axis a point's distance to the surface is measured from. The
/// point's meridian half-plane meets the circular axis at +R along `radial` (side 1) and,
/// reflected, at -R (side -1); the second can be the nearer on the surface only for a
/// spindle torus (R < r): otherwise near + far >= 2R >= 2r (the triangle inequality) and
/// far >= near, so |near - r| <= |far - r| always, and far is not computed.
struct CircularAxisFoot
{
  double side;     ///< 1 or -1
  double distance; ///< from the point to that circle point
};
/// \param m the point's meridian about t.center and t.axis_dir
CircularAxisFoot
circularAxisFoot(const Torus& t, const Meridian& m);

/// Torus fit: two estimates, the one with the lower geometric residual returned.
/// - The paper's (section 4.4), from normals and signed principal curvatures: the minor
///   radius is the reciprocal of the principal curvature that varies least; moving every
///   point by that signed radius against its normal lands on the circular axis, whose best
///   plane gives the axis and whose best circle gives the centre and the major radius.
///   Curvatures are positive where the surface bends away from the normal, so the offset is
///   p - n / kappa (PAPER_NOTES: sections 2.1 and 4.4 disagree in sign; this convention makes
///   4.4 right). Used when the subset has curvatures.
/// - Beyond the paper, from normals alone: the axis of the surface of revolution whose
///   normal lines it meets (a linear line complex, Pottmann and Randrup 1998), then a
///   circle fitted to the meridian profile. Curvatures are second derivatives and noise
///   spoils them first; on thin fillet bands this estimate is the better one.
/// Fails (MissingNormals) without normals, and (Degenerate) when neither estimate is
/// defined: zero curvature, offset points or normals not spanning a circle, no unique axis
/// (a sphere, a cylinder), or a spindle torus (major <= minor radius: a doubled sphere that
/// fits noise).
FitStatus
fitTorus(const PointSubset& points, Torus& torus);

/// The paper's torus fit with the minor radius known instead of taken from curvatures: each
/// point moved by `signed_minor_radius` against its normal lands on the circular axis
/// (positive when the normals point away from it, a convex tube). Beyond the paper: a
/// cylinder fitted to a bend gives the radius far more reliably than noisy curvatures do.
FitStatus
fitTorusWithMinorRadius(const PointSubset& points, double signed_minor_radius, Torus& torus);

} // namespace hps
