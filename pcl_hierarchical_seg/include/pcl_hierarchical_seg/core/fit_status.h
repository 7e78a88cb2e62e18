#pragma once
/// \file fit_status.h
/// \brief Why a fit did or did not produce a primitive.

namespace hps {

/// Outcome of a primitive fit. Anything but Ok means the output primitive was not
/// written and must not be used (a failed fit never returns NaN parameters).
enum class FitStatus
{
  Ok,
  TooFewPoints,      ///< fewer points than the primitive's degrees of freedom need
  Degenerate,        ///< the points (or normals) do not determine the primitive
  MissingNormals,    ///< cylinder, cone and torus fits need point normals
  MissingCurvatures, ///< the torus fit needs signed principal curvatures
};

/// A short English name for the status ("degenerate", ...), for messages.
const char*
toString(FitStatus status);

} // namespace hps
