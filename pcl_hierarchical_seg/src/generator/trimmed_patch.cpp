#include <pcl_hierarchical_seg/generator/trimmed_patch.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hps::generator {

namespace {
/// The unit vector at azimuth `angle` in the frame's xy plane.
Eigen::Vector3d
radialDirection(const Frame& f, double angle)
{
  return std::cos(angle) * f.x() + std::sin(angle) * f.y();
}

/// (k1, k2) sorted, after flipping both signs for a patch whose outward normal points towards
/// the centre of curvature.
Eigen::Vector2d
orientedCurvatures(double ka, double kb, int orientation)
{
  const double a = orientation * ka, b = orientation * kb;
  return Eigen::Vector2d(std::min(a, b), std::max(a, b));
}

void
require(bool ok, const char* what)
{
  if (!ok)
    throw std::logic_error(std::string("malformed patch: ") + what);
}

void
requireAngles(double span, int orientation)
{
  require(span > 0 && span <= kTwoPi * (1 + 1e-12), "azimuth span must be in (0, 2 pi]");
  require(orientation == 1 || orientation == -1, "orientation must be +1 or -1");
}

/// The azimuth test of a point at distance rho from the axis, with `tolerance` as a length.
bool
azimuthInRange(const Eigen::Vector3d& local, double start, double span, double tolerance)
{
  const double rho = std::hypot(local.x(), local.y());
  if (rho <= tolerance)
    return true; // on the axis every azimuth is within the tolerance
  return angleInRange(std::atan2(local.y(), local.x()), start, span, tolerance / rho);
}
/// Bounds of the posed points f(s, t) over a grid of [0, 1]^2, n_s x n_t points.
template <typename Map>
Eigen::AlignedBox3d
gridBounds(const Map& f, int n_s, int n_t, const Eigen::Isometry3d& pose)
{
  Eigen::AlignedBox3d box;
  for (int i = 0; i < n_s; ++i)
    for (int j = 0; j < n_t; ++j)
      box.extend(pose * f(i / double(n_s - 1), j / double(n_t - 1)));
  return box;
}

/// Exact bounds of a posed circle (centre c, unit normal n): along axis i it reaches
/// r sqrt(1 - n_i^2) from the centre.
Eigen::AlignedBox3d
circleBounds(const Eigen::Vector3d& c, const Eigen::Vector3d& n, double r)
{
  const Eigen::Vector3d reach =
      r * (Eigen::Vector3d::Ones() - n.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
  return Eigen::AlignedBox3d(c - reach, c + reach);
}

struct BoundsOfPatch
{
  const Eigen::Isometry3d& pose;
  static constexpr int kAzimuthSteps = 257;

  Eigen::AlignedBox3d
  operator()(const PlanarFace& f) const
  {
    // Holes never reach beyond the outer shape, so its bounds are the face's.
    const Eigen::Vector3d n = pose.linear() * f.frame.z();
    const auto world = [&](const Eigen::Vector2d& q) {
      return Eigen::Vector3d(pose * f.frame.toWorld(Eigen::Vector3d(q.x(), q.y(), 0)));
    };
    Eigen::AlignedBox3d box;
    if (const auto* poly = std::get_if<Polygon2d>(&f.region.outer)) {
      for (const Eigen::Vector2d& v : poly->vertices)
        box.extend(world(v));
    } else if (const auto* c = std::get_if<Circle2d>(&f.region.outer)) {
      box = circleBounds(world(c->center), n, c->radius);
    } else {
      const auto& s = std::get<Stadium2d>(f.region.outer);
      box = circleBounds(world(s.end_a), n, s.radius);
      box.extend(circleBounds(world(s.end_b), n, s.radius));
    }
    return box;
  }
  Eigen::AlignedBox3d
  operator()(const CylinderBand& b) const
  {
    // Ruled along z: the extremes lie on the two boundary arcs.
    return gridBounds(
        [&](double s, double t) {
          return Eigen::Vector3d(
              b.frame.origin + (b.z_min + t * (b.z_max - b.z_min)) * b.frame.z() +
              b.radius * radialDirection(b.frame, b.angle_start + s * b.angle_span));
        },
        kAzimuthSteps, 2, pose);
  }
  Eigen::AlignedBox3d
  operator()(const ConeBand& b) const
  {
    return gridBounds(
        [&](double s, double t) {
          const double rho = b.radius_at_min + t * (b.radius_at_max - b.radius_at_min);
          return Eigen::Vector3d(
              b.frame.origin + (b.z_min + t * (b.z_max - b.z_min)) * b.frame.z() +
              rho * radialDirection(b.frame, b.angle_start + s * b.angle_span));
        },
        kAzimuthSteps, 2, pose);
  }
  Eigen::AlignedBox3d
  operator()(const SphereZone& b) const
  {
    return gridBounds(
        [&](double s, double t) {
          const double z = b.z_min + t * (b.z_max - b.z_min);
          const double rho = std::sqrt(std::max(0.0, b.radius * b.radius - z * z));
          return Eigen::Vector3d(
              b.frame.origin + z * b.frame.z() +
              rho * radialDirection(b.frame, b.angle_start + s * b.angle_span));
        },
        kAzimuthSteps, kAzimuthSteps, pose);
  }
  Eigen::AlignedBox3d
  operator()(const TorusBand& b) const
  {
    return gridBounds(
        [&](double s, double t) {
          const double v = b.tube_start + t * (b.tube_end - b.tube_start);
          return Eigen::Vector3d(
              b.frame.origin + b.minor_radius * std::sin(v) * b.frame.z() +
              (b.major_radius + b.minor_radius * std::cos(v)) *
                  radialDirection(b.frame, b.angle_start + s * b.angle_span));
        },
        kAzimuthSteps, kAzimuthSteps, pose);
  }
};
} // namespace

bool
angleInRange(double angle, double start, double span, double tolerance)
{
  if (span >= kTwoPi - tolerance)
    return true;
  double d = std::fmod(angle - start, kTwoPi);
  if (d < 0)
    d += kTwoPi;
  return d <= span + tolerance || d >= kTwoPi - tolerance;
}

// --- PlanarFace --------------------------------------------------------------------------

double
PlanarFace::area() const
{
  return region.area();
}

SurfaceSample
PlanarFace::sample(Random& random) const
{
  const Eigen::Vector2d q = region.sample(random);
  return { frame.toWorld(Eigen::Vector3d(q.x(), q.y(), 0)), frame.z(),
           Eigen::Vector2d::Zero() };
}

Primitive
PlanarFace::carrier() const
{
  Plane plane;
  plane.normal = frame.z();
  plane.d = -plane.normal.dot(frame.origin);
  return plane;
}

bool
PlanarFace::contains(const Eigen::Vector3d& p, double tolerance) const
{
  const Eigen::Vector3d q = frame.toLocal(p);
  return std::abs(q.z()) <= tolerance && region.contains(q.head<2>(), tolerance);
}

void
PlanarFace::validate() const
{
  require(region.area() > 0, "planar face with no area");
}

// --- CylinderBand -------------------------------------------------------------------------

double
CylinderBand::area() const
{
  return radius * angle_span * (z_max - z_min);
}

SurfaceSample
CylinderBand::sample(Random& random) const
{
  // Area element r dphi dz: uniform in both parameters.
  const Eigen::Vector3d radial =
      radialDirection(frame, angle_start + angle_span * random.uniform());
  const double z = random.uniform(z_min, z_max);
  return { frame.origin + z * frame.z() + radius * radial, orientation * radial,
           orientedCurvatures(0, 1 / radius, orientation) };
}

Primitive
CylinderBand::carrier() const
{
  Cylinder c;
  c.axis_point = frame.origin;
  c.axis_dir = frame.z();
  c.radius = radius;
  return c;
}

bool
CylinderBand::contains(const Eigen::Vector3d& p, double tolerance) const
{
  const Eigen::Vector3d q = frame.toLocal(p);
  return std::abs(std::hypot(q.x(), q.y()) - radius) <= tolerance &&
         q.z() >= z_min - tolerance && q.z() <= z_max + tolerance &&
         azimuthInRange(q, angle_start, angle_span, tolerance);
}

void
CylinderBand::validate() const
{
  require(radius > 0, "cylinder radius must be positive");
  require(z_max > z_min, "cylinder band needs z_min < z_max");
  requireAngles(angle_span, orientation);
}

// --- ConeBand -----------------------------------------------------------------------------

double
ConeBand::area() const
{
  const double slant = std::hypot(radius_at_max - radius_at_min, z_max - z_min);
  return angle_span * 0.5 * (radius_at_min + radius_at_max) * slant;
}

SurfaceSample
ConeBand::sample(Random& random) const
{
  // The area element is proportional to the radius, and the radius is linear along the
  // ruling, so rho^2 is uniform between the end radii: inverse-CDF sampling, exact.
  const double r0 = radius_at_min, r1 = radius_at_max;
  const double rho = std::sqrt(r0 * r0 + random.uniform() * (r1 * r1 - r0 * r0));
  const double slope = (r1 - r0) / (z_max - z_min); // d radius / d z
  const double z = z_min + (rho - r0) / slope;
  const Eigen::Vector3d radial =
      radialDirection(frame, angle_start + angle_span * random.uniform());
  // Away from the axis the normal is (radial - slope z) / sqrt(1 + slope^2), which is the
  // core's Cone::normalAt; the non-zero principal curvature is cos(half angle) / rho.
  const double inv_len = 1 / std::sqrt(1 + slope * slope);
  const Eigen::Vector3d n = (radial - slope * frame.z()) * inv_len;
  return { frame.origin + z * frame.z() + rho * radial, orientation * n,
           orientedCurvatures(0, inv_len / rho, orientation) };
}

Primitive
ConeBand::carrier() const
{
  const double slope = (radius_at_max - radius_at_min) / (z_max - z_min);
  Cone c;
  c.apex = frame.origin + (z_min - radius_at_min / slope) * frame.z();
  c.axis_dir = slope > 0 ? frame.z() : Eigen::Vector3d(-frame.z());
  c.half_angle = std::atan(std::abs(slope));
  return c;
}

bool
ConeBand::contains(const Eigen::Vector3d& p, double tolerance) const
{
  // Distance in the meridian half-plane to the segment the band sweeps.
  const Eigen::Vector3d q = frame.toLocal(p);
  const Eigen::Vector2d m(std::hypot(q.x(), q.y()), q.z());
  const Eigen::Vector2d a(radius_at_min, z_min), b(radius_at_max, z_max);
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((m - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (m - (a + t * ab)).norm() <= tolerance &&
         azimuthInRange(q, angle_start, angle_span, tolerance);
}

void
ConeBand::validate() const
{
  require(z_max > z_min, "cone band needs z_min < z_max");
  require(radius_at_min >= 0 && radius_at_max >= 0, "cone radii must not be negative");
  require(radius_at_min != radius_at_max, "cone band with equal radii is a cylinder");
  requireAngles(angle_span, orientation);
}

// --- SphereZone ---------------------------------------------------------------------------

double
SphereZone::area() const
{
  // Archimedes: a zone's area depends only on its height.
  return angle_span * radius * (z_max - z_min);
}

SurfaceSample
SphereZone::sample(Random& random) const
{
  // Uniform height and azimuth give a uniform density on the sphere (Archimedes again).
  const double z = random.uniform(z_min, z_max);
  const double rho = std::sqrt(std::max(0.0, radius * radius - z * z));
  const Eigen::Vector3d radial =
      radialDirection(frame, angle_start + angle_span * random.uniform());
  const Eigen::Vector3d outward = (rho * radial + z * frame.z()) / radius;
  return { frame.origin + radius * outward, orientation * outward,
           orientedCurvatures(1 / radius, 1 / radius, orientation) };
}

Primitive
SphereZone::carrier() const
{
  Sphere s;
  s.center = frame.origin;
  s.radius = radius;
  return s;
}

bool
SphereZone::contains(const Eigen::Vector3d& p, double tolerance) const
{
  const Eigen::Vector3d q = frame.toLocal(p);
  return std::abs(q.norm() - radius) <= tolerance && q.z() >= z_min - tolerance &&
         q.z() <= z_max + tolerance && azimuthInRange(q, angle_start, angle_span, tolerance);
}

void
SphereZone::validate() const
{
  require(radius > 0, "sphere radius must be positive");
  require(-radius <= z_min && z_min < z_max && z_max <= radius,
          "sphere zone needs -radius <= z_min < z_max <= radius");
  requireAngles(angle_span, orientation);
}

// --- TorusBand ----------------------------------------------------------------------------

double
TorusBand::area() const
{
  // Integral of the area element r (R + r cos v) du dv.
  const double r = minor_radius, big = major_radius;
  return angle_span * r *
         (big * (tube_end - tube_start) + r * (std::sin(tube_end) - std::sin(tube_start)));
}

SurfaceSample
TorusBand::sample(Random& random) const
{
  // v by rejection against the area element (R + r cos v) / (R + r); the acceptance rate is
  // at least (R - r) / (R + r) > 0 for a ring torus. u is uniform.
  const double r = minor_radius, big = major_radius;
  double v = 0;
  do
    v = random.uniform(tube_start, tube_end);
  while (random.uniform() * (big + r) > big + r * std::cos(v));
  const Eigen::Vector3d radial =
      radialDirection(frame, angle_start + angle_span * random.uniform());
  const Eigen::Vector3d outward = std::cos(v) * radial + std::sin(v) * frame.z();
  const double rho = big + r * std::cos(v);
  // Principal curvatures: 1/r along the tube's circle, cos(v) / rho along the parallel.
  return { frame.origin + rho * radial + r * std::sin(v) * frame.z(), orientation * outward,
           orientedCurvatures(1 / r, std::cos(v) / rho, orientation) };
}

Primitive
TorusBand::carrier() const
{
  Torus t;
  t.center = frame.origin;
  t.axis_dir = frame.z();
  t.major_radius = major_radius;
  t.minor_radius = minor_radius;
  return t;
}

bool
TorusBand::contains(const Eigen::Vector3d& p, double tolerance) const
{
  const Eigen::Vector3d q = frame.toLocal(p);
  const double rho = std::hypot(q.x(), q.y());
  const Eigen::Vector2d m(rho - major_radius, q.z()); // from the circular axis, meridian plane
  return std::abs(m.norm() - minor_radius) <= tolerance &&
         angleInRange(std::atan2(m.y(), m.x()), tube_start, tube_end - tube_start,
                      tolerance / minor_radius) &&
         azimuthInRange(q, angle_start, angle_span, tolerance);
}

void
TorusBand::validate() const
{
  require(minor_radius > 0 && major_radius > minor_radius,
          "torus needs major_radius > minor_radius > 0 (a ring torus)");
  require(tube_end > tube_start && tube_end - tube_start <= kTwoPi * (1 + 1e-12),
          "torus tube range must be in (0, 2 pi]");
  requireAngles(angle_span, orientation);
}

// --- dispatch -----------------------------------------------------------------------------

double
patchArea(const PatchGeometry& patch)
{
  return std::visit([](const auto& p) { return p.area(); }, patch);
}

SurfaceSample
samplePatch(const PatchGeometry& patch, Random& random)
{
  return std::visit([&](const auto& p) { return p.sample(random); }, patch);
}

Primitive
carrierPrimitive(const PatchGeometry& patch)
{
  return std::visit([](const auto& p) { return p.carrier(); }, patch);
}

int
orientationSign(const PatchGeometry& patch)
{
  return std::visit([](const auto& p) { return p.orientationSign(); }, patch);
}

bool
patchContains(const PatchGeometry& patch, const Eigen::Vector3d& p, double tolerance)
{
  return std::visit([&](const auto& g) { return g.contains(p, tolerance); }, patch);
}

void
validatePatch(const PatchGeometry& patch)
{
  std::visit([](const auto& p) { p.validate(); }, patch);
}

Eigen::AlignedBox3d
patchBounds(const PatchGeometry& patch, const Eigen::Isometry3d& pose)
{
  return std::visit(BoundsOfPatch{ pose }, patch);
}

PrimitiveType
patchType(const PatchGeometry& patch)
{
  return typeOf(carrierPrimitive(patch));
}

} // namespace hps::generator
