#include <pcl_hierarchical_seg/core/primitive_selection.h>

#include <algorithm>
#include <cmath>

namespace hps {

namespace {

/// A torus whose generating circle has the radius of the cylinder fitted to the same points,
/// signed by which side of the cylinder's axis the normals face (torus.h); Degenerate when
/// it cannot be built.
PrimitiveFit
torusFromCylinder(const PointSubset& points, const Cylinder& cylinder)
{
  double side = 0;
  for (std::size_t i = 0; i < points.size; ++i) {
    const Eigen::Vector3d d = points.position(i) - cylinder.axis_point;
    side += points.weight(i) *
            (d - d.dot(cylinder.axis_dir) * cylinder.axis_dir).dot(points.normal(i));
  }
  PrimitiveFit fit;
  Torus torus;
  fit.status =
      fitTorusWithMinorRadius(points, side >= 0 ? cylinder.radius : -cylinder.radius, torus);
  if (fit.ok()) {
    fit.primitive = torus;
    fit.residual = weightedSquaredResidual(fit.primitive, points);
  }
  return fit;
}

} // namespace

void
fitAllPrimitives(const PointSubset& points, PrimitiveMask enabled, PrimitiveFits& fits)
{
  for (int t = 0; t < kPrimitiveTypeCount; ++t) {
    const auto type = static_cast<PrimitiveType>(t);
    if (enabled & maskOf(type))
      fits[t] = fitWithResidual(type, points);
    else
      fits[t] = PrimitiveFit{};
  }
}

void
addTorusFromCylinder(const PointSubset& points, PrimitiveMask enabled, PrimitiveFits& fits)
{
  // A pipe bend's curvatures are too noisy for the torus's own closed form (its minor
  // radius is 1 / curvature), but the cylinder through the same points has nearly the
  // bend's tube radius: under 0.2 % noise, on pipe_elbow's bend, RMS 0.040 of the diagonal
  // from the closed form, 0.008 from the cylinder's radius, which the polish takes to the
  // noise, 0.002 (TorusFromCylinder.FitsANoisyPipeBendAtTheNoise).
  const int cyl = static_cast<int>(PrimitiveType::Cylinder);
  const int tor = static_cast<int>(PrimitiveType::Torus);
  if ((enabled & maskOf(PrimitiveType::Torus)) && fits[cyl].ok()) {
    const PrimitiveFit bent =
        torusFromCylinder(points, std::get<Cylinder>(fits[cyl].primitive));
    if (bent.ok() && (!fits[tor].ok() || bent.residual < fits[tor].residual))
      fits[tor] = bent;
  }
}

int
lowestResidual(const PrimitiveFits& fits)
{
  int best = -1;
  for (int t = 0; t < kPrimitiveTypeCount; ++t)
    if (fits[t].ok() && (best < 0 || fits[t].residual < fits[best].residual))
      best = t;
  return best;
}

int
selectPrimitive(const PrimitiveFits& fits, double weight_sum, std::size_t count,
                const PrimitiveSelectionOptions& options)
{
  const int lowest = lowestResidual(fits);
  if (lowest < 0 || !(weight_sum > 0))
    return lowest;
  const double floor2 = options.residual_floor * options.residual_floor * weight_sum;
  auto floored = [&](double r) { return std::max(r, floor2); };
  const double noise_variance = floored(fits[lowest].residual) / weight_sum;
  const double log_n = std::log(std::max<std::size_t>(count, 2));
  int chosen = -1;
  // Types in order of parameter count; a richer one replaces the current choice only when
  // it explains clearly more.
  for (int t = 0; t < kPrimitiveTypeCount; ++t) {
    if (!fits[t].ok())
      continue;
    if (chosen < 0) {
      chosen = t;
      continue;
    }
    const double simple = floored(fits[chosen].residual);
    const double rich = floored(fits[t].residual);
    const int extra = parameterCount(static_cast<PrimitiveType>(t)) -
                      parameterCount(static_cast<PrimitiveType>(chosen));
    const double penalty = options.penalty_per_parameter * extra * log_n * noise_variance;
    if (rich < options.max_residual_ratio * simple && rich < simple - penalty)
      chosen = t;
  }
  return chosen;
}

} // namespace hps
