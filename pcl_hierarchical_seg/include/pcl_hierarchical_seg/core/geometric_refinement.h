#pragma once
/// \file geometric_refinement.h
/// \brief Levenberg-Marquardt polish of a fitted primitive on the true geometric residual.
///
/// The paper's fits (section 4) are closed-form and fast, as Algorithm 1 needs, but the
/// cylinder, cone and torus fits take their axes from the point normals, and estimated
/// normals are noisy. For the primitives a user gets back (one per segment), a few
/// Gauss-Newton steps on sum w d(p)^2 remove that bias: this is the "exact" answer the
/// closed forms approximate.

#include <pcl_hierarchical_seg/core/primitive.h>

namespace hps {

struct GeometricRefinementOptions
{
  int max_iterations = 30;
  /// Stop once an accepted step lowers the residual by less than this fraction.
  double relative_tolerance = 1e-10;
  /// At most this many points (an even stride over the subset) drive the iterations; the
  /// residual returned is always over every point.
  std::size_t max_points = 20000;
};

/// The primitive moved by a small parameter update, the steps refineGeometrically takes:
/// sphere (centre 3, radius); cylinder (axis point 2 across the axis, axis turn 2, radius);
/// cone (apex 3, axis turn 2, half-angle); torus (centre 3, axis turn 2, major, minor radius).
/// An axis turn (a, b) tilts the axis to (axis + a e1 + b e2) normalised, with e1 =
/// anyPerpendicular(axis) and e2 = axis x e1. Only the first parameterCount(type) entries
/// are read; planes are returned unchanged.
Primitive
applyParameterUpdate(const Primitive& primitive, const Eigen::Matrix<double, 7, 1>& delta);

/// The signed distance of points to one primitive and its gradient with respect to the
/// update of applyParameterUpdate at zero: the Jacobian row of the Levenberg-Marquardt
/// polish. The distance is the primitive's own signedDistance (the torus's nearer circle
/// point, the cone's apex behind it).
class DistanceGradient
{
public:
  explicit DistanceGradient(const Primitive& primitive);
  /// The signed distance of p; `gradient` gets d(distance)/d(update), zero past the type's
  /// parameter count (and for planes).
  double
  operator()(const Eigen::Vector3d& p, Eigen::Matrix<double, 7, 1>& gradient) const;

private:
  const Primitive& primitive_;
  PrimitiveType type_;
  Eigen::Vector3d e1_, e2_;  ///< the axis turn's directions
  double sin_ = 0, cos_ = 1; ///< a cone's half-angle
};

/// Refines `primitive` in place (same type) to lower sum_i w_i d(p_i, primitive)^2 and
/// returns that residual over all points. The primitive only changes when the residual
/// drops. Planes are returned as they are: the weighted PCA plane is already the geometric
/// optimum.
double
refineGeometrically(Primitive& primitive, const PointSubset& points,
                    const GeometricRefinementOptions& options = {});

} // namespace hps
