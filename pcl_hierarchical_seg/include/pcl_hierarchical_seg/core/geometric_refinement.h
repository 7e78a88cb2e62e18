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

/// Refines `primitive` in place (same type) to lower sum_i w_i d(p_i, primitive)^2 and
/// returns that residual over all points. The primitive only changes when the residual
/// drops. Planes are returned as they are: the weighted PCA plane is already the geometric
/// optimum.
double
refineGeometrically(Primitive& primitive, const PointSubset& points,
                    const GeometricRefinementOptions& options = {});

} // namespace hps
