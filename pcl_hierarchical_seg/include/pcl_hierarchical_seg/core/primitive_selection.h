#pragma once
/// \file primitive_selection.h
/// \brief Fitting every enabled type to a subset, and choosing which type explains it.
///
/// Two different questions. Algorithm 1 orders merges by the lowest residual over the types
/// (Cost(e), paper section 3.1): lowestResidual(). A user asking "what is this segment?"
/// wants the simplest type that explains it: the types are nested (a plane is a sphere or a
/// cylinder of infinite radius, a cylinder a cone of zero angle, a sphere a torus of zero
/// major radius), so the type with the lowest residual is almost never the plane even on a
/// plane. selectPrimitive() prefers fewer parameters unless more of them buy a real drop of
/// the residual.

#include <pcl_hierarchical_seg/core/primitive.h>

#include <array>

namespace hps {

/// One fit per type, indexed by PrimitiveType; types not enabled or not defined have a
/// status other than Ok.
using PrimitiveFits = std::array<PrimitiveFit, kPrimitiveTypeCount>;

/// Fits each type in `enabled` to the subset, with residuals.
void
fitAllPrimitives(const PointSubset& points, PrimitiveMask enabled, PrimitiveFits& fits);

/// Replaces the torus fit by one whose minor radius is the cylinder fit's (torus.h,
/// fitTorusWithMinorRadius) when that one has the lower residual; needs both types enabled
/// and fitted. For the segments' fits, not Algorithm 1's costs (docs/SEGMENTATION.md).
void
addTorusFromCylinder(const PointSubset& points, PrimitiveMask enabled, PrimitiveFits& fits);

/// The type with the lowest residual among the successful fits (ties: the simpler type);
/// -1 when every fit failed.
int
lowestResidual(const PrimitiveFits& fits);

/// How selectPrimitive() trades residual against parameters.
struct PrimitiveSelectionOptions
{
  /// RMS residual (length units) below which residuals are indistinguishable: float
  /// quantisation of the input and the fits' round-off; e.g. 1e-6 of the bounding-box
  /// diagonal. 0: no floor (noise-free double data only).
  double residual_floor = 0;
  /// A type with more parameters must lower the residual below this fraction of the simpler
  /// type's (0.8: by at least 20 %) ...
  double max_residual_ratio = 0.8;
  /// ... and by more than this many noise variances per extra parameter, times ln(n) (the
  /// BIC's penalty), with the noise variance estimated as the best fit's mean squared
  /// residual (floored by residual_floor).
  double penalty_per_parameter = 1.0;
};

/// The simplest type that explains the subset (see the file comment); -1 when every fit
/// failed. `weight_sum` is sum w over the subset, `count` its number of points.
int
selectPrimitive(const PrimitiveFits& fits, double weight_sum, std::size_t count,
                const PrimitiveSelectionOptions& options = {});

} // namespace hps
