#include <pcl_hierarchical_seg/core/linear_algebra.h>
#include <pcl_hierarchical_seg/core/primitive.h>
#include <pcl_hierarchical_seg/core/torus.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>

namespace hps {

CircularAxisFoot
circularAxisFoot(const Torus& t, const Meridian& m)
{
  const double near =
      std::sqrt((m.rho - t.major_radius) * (m.rho - t.major_radius) + m.h * m.h);
  if (t.minor_radius >= 0 && t.major_radius >= t.minor_radius)
    return { 1, near };
  const double far = std::sqrt((m.rho + t.major_radius) * (m.rho + t.major_radius) + m.h * m.h);
  if (std::abs(near - t.minor_radius) <= std::abs(far - t.minor_radius))
    return { 1, near };
  return { -1, far };
}

namespace {
/// The nearest point of the circular axis to p (circularAxisFoot), and p's distance to it.
struct NearestOnAxis
{
  Eigen::Vector3d point;
  double dist;
};

NearestOnAxis
nearestOnCircularAxis(const Torus& t, const Eigen::Vector3d& p)
{
  const Meridian m = meridianOf(p - t.center, t.axis_dir);
  const CircularAxisFoot foot = circularAxisFoot(t, m);
  return { t.center + foot.side * t.major_radius * m.radial, foot.distance };
}

/// Torus through the points given the signed minor radius r_d (= 1 / kappa): each point
/// moved by -r_d along its normal lands on the circular axis (paper section 4.4).
FitStatus
fitTorusWithOffset(const PointSubset& points, double offset, double extent, Torus& torus)
{
  double sw = 0;
  Eigen::Vector3d sq = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < points.size; ++i) {
    const double w = points.weight(i);
    sw += w;
    sq += w * (points.position(i) - offset * points.normal(i));
  }
  const Eigen::Vector3d bary = sq / sw;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < points.size; ++i) {
    const Eigen::Vector3d q = points.position(i) - offset * points.normal(i) - bary;
    cov.noalias() += points.weight(i) * q * q.transpose();
  }
  const SymmetricEigen3 eig = symmetricEigen3(cov);
  // The offset points must spread along a circle: a point (a sphere patch) or a segment (a
  // cylinder, or too short an arc) does not fix the plane of the circular axis.
  constexpr double kMinRelativeSpread = 1e-6;
  const double min_spread2 = kMinRelativeSpread * kMinRelativeSpread * extent * extent * sw;
  if (!(eig.values(2) > min_spread2) || !(eig.values(1) > 1e-10 * eig.values(2)))
    return FitStatus::Degenerate;
  const Eigen::Vector3d axis = eig.vectors.col(0);
  const Eigen::Vector3d dx = eig.vectors.col(1), dy = eig.vectors.col(2);
  CircleFit2 circle;
  for (std::size_t i = 0; i < points.size; ++i) {
    const Eigen::Vector3d q = points.position(i) - offset * points.normal(i) - bary;
    circle.add(Eigen::Vector2d(q.dot(dx), q.dot(dy)), points.weight(i));
  }
  Eigen::Vector2d c2;
  double major = 0;
  if (!circle.solve(c2, major))
    return FitStatus::Degenerate;
  // Only ring tori (R > r). A spindle torus (R < r) is a sphere doubled into two nested
  // surfaces, and on a noisy sphere patch it wins by letting each point pick the nearer one:
  // fitting noise, not shape. CAD fillets and rings are ring tori.
  if (!(major > std::abs(offset)))
    return FitStatus::Degenerate;
  // The paper maps the circle centre back without the plane's offset along the axis; the
  // centre must lie in the plane of the circular axis, through the barycentre.
  torus.center = bary + c2.x() * dx + c2.y() * dy;
  torus.axis_dir = axis;
  torus.major_radius = major;
  torus.minor_radius = std::abs(offset);
  return torus.center.allFinite() ? FitStatus::Ok : FitStatus::Degenerate;
}

/// Torus as a surface of revolution, from normals alone (beyond the paper): the normal line
/// of every point of a surface of revolution meets the axis, which in Pluecker coordinates
/// is the linear condition n . c_bar + ((p - o) x n) . c = 0 on the axis (c, c_bar)
/// (Pottmann and Randrup 1998). The least-squares axis is the smallest eigenvector of a
/// 3x3 Schur complement; the meridian profile (distance from the axis, height along it) of a
/// torus is a circle, whose centre gives R and the centre's height and whose radius gives r.
/// First-order only: no curvatures, which noise degrades far more than normals.
FitStatus
fitTorusAsRevolution(const PointSubset& points, Torus& torus)
{
  double sw = 0;
  Eigen::Vector3d sp = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < points.size; ++i) {
    sw += points.weight(i);
    sp += points.weight(i) * points.position(i);
  }
  if (!(sw > 0))
    return FitStatus::Degenerate;
  const Eigen::Vector3d origin = sp / sw;
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero(), b = Eigen::Matrix3d::Zero(),
                  c = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < points.size; ++i) {
    const double w = points.weight(i);
    const Eigen::Vector3d& n = points.normal(i);
    const Eigen::Vector3d m = (points.position(i) - origin).cross(n);
    a.noalias() += w * m * m.transpose();
    b.noalias() += w * m * n.transpose();
    c.noalias() += w * n * n.transpose();
  }
  const SymmetricEigen3 ce = symmetricEigen3(c);
  if (!(ce.values(0) > 1e-8 * ce.values(2)))
    return FitStatus::Degenerate; // normals in one plane (a cylinder, a plane): no unique axis
  const Eigen::Matrix3d c_inv =
      ce.vectors * ce.values.cwiseInverse().asDiagonal() * ce.vectors.transpose();
  const Eigen::Matrix3d schur = a - b * c_inv * b.transpose();
  const SymmetricEigen3 se = symmetricEigen3(0.5 * (schur + schur.transpose()));
  // A unique axis: one clearly least eigenvalue (a sphere leaves every direction through
  // its centre equally good).
  if (!(se.values(1) > 2.0 * std::max(se.values(0), 0.0)) || !(se.values(1) > 0))
    return FitStatus::Degenerate;
  const Eigen::Vector3d axis = se.vectors.col(0);
  const Eigen::Vector3d moment = -c_inv * b.transpose() * axis;
  const Eigen::Vector3d on_axis = origin + axis.cross(moment);
  CircleFit2 profile;
  for (std::size_t i = 0; i < points.size; ++i) {
    const Eigen::Vector3d v = points.position(i) - on_axis;
    const double h = v.dot(axis);
    profile.add(Eigen::Vector2d((v - h * axis).norm(), h), points.weight(i));
  }
  Eigen::Vector2d centre;
  double minor = 0;
  if (!profile.solve(centre, minor))
    return FitStatus::Degenerate;
  if (!(centre.x() > minor)) // ring tori only (see fitTorusWithOffset)
    return FitStatus::Degenerate;
  torus.center = on_axis + centre.y() * axis;
  torus.axis_dir = axis;
  torus.major_radius = centre.x();
  torus.minor_radius = minor;
  return torus.center.allFinite() ? FitStatus::Ok : FitStatus::Degenerate;
}

double
torusResidual(const Torus& t, const PointSubset& points)
{
  double sum = 0;
  for (std::size_t i = 0; i < points.size; ++i) {
    const double d = t.distance(points.position(i));
    sum += points.weight(i) * d * d;
  }
  return sum;
}
} // namespace

double
Torus::signedDistance(const Eigen::Vector3d& p) const
{
  return nearestOnCircularAxis(*this, p).dist - minor_radius;
}

double
Torus::distance(const Eigen::Vector3d& p) const
{
  return std::abs(signedDistance(p));
}

Eigen::Vector3d
Torus::project(const Eigen::Vector3d& p) const
{
  const NearestOnAxis a = nearestOnCircularAxis(*this, p);
  return a.point + minor_radius * normalAt(p);
}

Eigen::Vector3d
Torus::normalAt(const Eigen::Vector3d& p) const
{
  const NearestOnAxis a = nearestOnCircularAxis(*this, p);
  const Eigen::Vector3d v = p - a.point;
  const double len = v.norm();
  if (len > 0)
    return v / len;
  // On the circular axis itself: any direction in the meridian plane will do.
  return axis_dir;
}

FitStatus
fitTorus(const PointSubset& points, Torus& torus)
{
  constexpr double kMaxRadiusOverExtent = 100.0;
  if (!points.hasNormals())
    return FitStatus::MissingNormals;
  if (points.size < 7)
    return FitStatus::TooFewPoints;
  // Two estimates, the lower residual wins: the axis as that of a surface of revolution
  // (normals only), and the paper's offset by the constant principal curvature (when
  // curvatures are known).
  FitStatus status = FitStatus::Degenerate;
  double best = std::numeric_limits<double>::infinity();
  {
    Torus candidate;
    if (fitTorusAsRevolution(points, candidate) == FitStatus::Ok) {
      best = torusResidual(candidate, points);
      torus = candidate;
      status = FitStatus::Ok;
    }
  }
  if (!points.hasCurvatures())
    return status;
  // Weighted mean and variance of each principal curvature.
  double sw = 0, spp = 0;
  Eigen::Vector2d sk = Eigen::Vector2d::Zero(), skk = Eigen::Vector2d::Zero();
  Eigen::Vector3d sp = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < points.size; ++i) {
    const double w = points.weight(i);
    const Eigen::Vector2d& k = points.curvature(i);
    sw += w;
    sk += w * k;
    skk += w * k.cwiseProduct(k);
    sp += w * points.position(i);
    spp += w * points.position(i).squaredNorm();
  }
  if (!(sw > 0))
    return status;
  const Eigen::Vector2d mean = sk / sw;
  // RMS distance of the points from their centroid: the patch's size.
  const double extent = std::sqrt(std::max(0.0, spp / sw - (sp / sw).squaredNorm()));
  // The paper ranks the two curvatures by Var(k) := N var(k) / |mean(k)| (PAPER_NOTES: a
  // variance scaled by the mean). With estimated curvatures the ranking can pick the wrong
  // one on a narrow band, where both are nearly constant, so both candidates are fitted
  // when both are usable and the lower geometric residual wins; the paper's choice is tried
  // first and wins ties.
  Eigen::Vector2d relative_spread;
  for (int j = 0; j < 2; ++j) {
    const double var = std::max(0.0, skk(j) / sw - mean(j) * mean(j));
    relative_spread(j) = std::abs(mean(j)) > 0 ? var / std::abs(mean(j))
                                               : std::numeric_limits<double>::infinity();
  }
  const int first = relative_spread(0) <= relative_spread(1) ? 0 : 1;
  for (int j : { first, 1 - first }) {
    // A curvature of ~0 is no generating circle. "~0" is judged against the size of the
    // patch: a generating circle a hundred times larger than the patch is a flat direction.
    if (!std::isfinite(relative_spread(j)) ||
        !(std::abs(mean(j)) * kMaxRadiusOverExtent > 1.0 / extent))
      continue;
    Torus candidate;
    if (fitTorusWithOffset(points, 1.0 / mean(j), extent, candidate) != FitStatus::Ok)
      continue;
    const double residual = torusResidual(candidate, points);
    if (residual < best) {
      best = residual;
      torus = candidate;
      status = FitStatus::Ok;
    }
  }
  return status;
}

FitStatus
fitTorusWithMinorRadius(const PointSubset& points, double signed_minor_radius, Torus& torus)
{
  if (!points.hasNormals())
    return FitStatus::MissingNormals;
  if (points.size < minimumPoints(PrimitiveType::Torus))
    return FitStatus::TooFewPoints;
  const double extent = rmsExtent(points);
  if (!std::isfinite(signed_minor_radius) || signed_minor_radius == 0 || !(extent > 0))
    return FitStatus::Degenerate;
  return fitTorusWithOffset(points, signed_minor_radius, extent, torus);
}

} // namespace hps
