#include <pcl_hierarchical_seg/generator/trimmed_patch.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <type_traits>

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

/// The checks every curved band shares: its azimuth range and orientation.
template <typename Band>
void
requireAzimuthAndOrientation(const Band& b)
{
  require(b.angle_span > 0 && b.angle_span <= kTwoPi * (1 + 1e-12),
          "azimuth span must be in (0, 2 pi]");
  require(b.orientation == 1 || b.orientation == -1, "orientation must be +1 or -1");
}

/// The azimuth test of a band for a point in its frame, `tolerance` a length.
template <typename Band>
bool
azimuthInRange(const Band& b, const Eigen::Vector3d& local, double tolerance)
{
  const double rho = std::hypot(local.x(), local.y());
  if (rho <= tolerance)
    return true; // on the axis every azimuth is within the tolerance
  return angleInRange(std::atan2(local.y(), local.x()), b.angle_start, b.angle_span,
                      tolerance / rho);
}

template <typename Band>
double
azimuthOf(const Band& b, double s)
{
  return b.angle_start + s * b.angle_span;
}

// Each curved band has a chart (s, t) in [0, 1]^2 -> point, oriented normal and curvatures:
// s runs over the azimuth range, t over the other parameter. The sampler draws (s, t) with
// the density of the area element; the bounds scan a grid of it.

SurfaceSample
chart(const CylinderBand& b, double s, double t)
{
  const Eigen::Vector3d radial = radialDirection(b.frame, azimuthOf(b, s));
  const double z = b.z_min + t * (b.z_max - b.z_min);
  return { b.frame.origin + z * b.frame.z() + b.radius * radial, b.orientation * radial,
           orientedCurvatures(0, 1 / b.radius, b.orientation) };
}

SurfaceSample
chart(const ConeBand& b, double s, double t)
{
  // t runs along the ruling. Away from the axis the normal is (radial - slope z) /
  // sqrt(1 + slope^2), which is the core's Cone::normalAt; the non-zero principal curvature
  // is cos(half angle) / rho.
  const Eigen::Vector3d radial = radialDirection(b.frame, azimuthOf(b, s));
  const double rho = b.radius_at_min + t * (b.radius_at_max - b.radius_at_min);
  const double z = b.z_min + t * (b.z_max - b.z_min);
  const double slope = (b.radius_at_max - b.radius_at_min) / (b.z_max - b.z_min);
  const double inv_len = 1 / std::sqrt(1 + slope * slope);
  return { b.frame.origin + z * b.frame.z() + rho * radial,
           b.orientation * inv_len * (radial - slope * b.frame.z()),
           orientedCurvatures(0, inv_len / rho, b.orientation) };
}

SurfaceSample
chart(const SphereZone& b, double s, double t)
{
  const double z = b.z_min + t * (b.z_max - b.z_min);
  const double rho = std::sqrt(std::max(0.0, b.radius * b.radius - z * z));
  const Eigen::Vector3d outward =
      (rho * radialDirection(b.frame, azimuthOf(b, s)) + z * b.frame.z()) / b.radius;
  return { b.frame.origin + b.radius * outward, b.orientation * outward,
           orientedCurvatures(1 / b.radius, 1 / b.radius, b.orientation) };
}

SurfaceSample
chart(const TorusBand& b, double s, double t)
{
  const double v = b.tube_start + t * (b.tube_end - b.tube_start);
  const Eigen::Vector3d radial = radialDirection(b.frame, azimuthOf(b, s));
  const Eigen::Vector3d outward = std::cos(v) * radial + std::sin(v) * b.frame.z();
  const double rho = b.major_radius + b.minor_radius * std::cos(v);
  // Principal curvatures: 1/r around the tube, cos(v) / rho along the parallel.
  return { b.frame.origin + rho * radial + b.minor_radius * std::sin(v) * b.frame.z(),
           b.orientation * outward,
           orientedCurvatures(1 / b.minor_radius, std::cos(v) / rho, b.orientation) };
}

/// t of an area-uniform point (s is always uniform: the area element does not depend on the
/// azimuth).
double
drawT(const CylinderBand&, Random& random)
{
  return random.uniform(); // area element r dphi dz
}

double
drawT(const ConeBand& b, Random& random)
{
  // The area element is proportional to the radius, which is linear in t, so rho^2 is
  // uniform between the end radii: inverse-CDF sampling, exact.
  const double r0 = b.radius_at_min, r1 = b.radius_at_max;
  const double rho = std::sqrt(r0 * r0 + random.uniform() * (r1 * r1 - r0 * r0));
  return (rho - r0) / (r1 - r0);
}

double
drawT(const SphereZone&, Random& random)
{
  return random.uniform(); // Archimedes: uniform in height is uniform in area
}

double
drawT(const TorusBand& b, Random& random)
{
  // By rejection against the area element (R + r cos v) / (R + r); the acceptance rate is at
  // least (R - r) / (R + r) > 0 for a ring torus.
  const double r = b.minor_radius, big = b.major_radius;
  for (;;) {
    const double t = random.uniform();
    const double v = b.tube_start + t * (b.tube_end - b.tube_start);
    if (random.uniform() * (big + r) <= big + r * std::cos(v))
      return t;
  }
}

/// Grid steps of the bounds scan along t: the cylinder and cone bands are ruled along t, so
/// their extremes lie on the two boundary arcs.
int
boundsStepsAlongT(const CylinderBand&)
{
  return 2;
}
int
boundsStepsAlongT(const ConeBand&)
{
  return 2;
}
int
boundsStepsAlongT(const SphereZone&)
{
  return 257;
}
int
boundsStepsAlongT(const TorusBand&)
{
  return 257;
}

// --- areas

double
area(const PlanarFace& f)
{
  return f.region.area();
}
double
area(const CylinderBand& b)
{
  return b.radius * b.angle_span * (b.z_max - b.z_min);
}
double
area(const ConeBand& b)
{
  const double slant = std::hypot(b.radius_at_max - b.radius_at_min, b.z_max - b.z_min);
  return b.angle_span * 0.5 * (b.radius_at_min + b.radius_at_max) * slant;
}
double
area(const SphereZone& b)
{
  return b.angle_span * b.radius * (b.z_max - b.z_min); // Archimedes: only the height counts
}
double
area(const TorusBand& b)
{
  // The integral of the area element r (R + r cos v) du dv.
  const double r = b.minor_radius;
  return b.angle_span * r *
         (b.major_radius * (b.tube_end - b.tube_start) +
          r * (std::sin(b.tube_end) - std::sin(b.tube_start)));
}

// --- carriers

Primitive
carrier(const PlanarFace& f)
{
  return Plane{ f.frame.z(), -f.frame.z().dot(f.frame.origin) };
}
Primitive
carrier(const CylinderBand& b)
{
  return Cylinder{ b.frame.origin, b.frame.z(), b.radius };
}
Primitive
carrier(const ConeBand& b)
{
  const double slope = (b.radius_at_max - b.radius_at_min) / (b.z_max - b.z_min);
  const Eigen::Vector3d apex =
      b.frame.origin + (b.z_min - b.radius_at_min / slope) * b.frame.z();
  return Cone{ apex, slope > 0 ? b.frame.z() : Eigen::Vector3d(-b.frame.z()),
               std::atan(std::abs(slope)) };
}
Primitive
carrier(const SphereZone& b)
{
  return Sphere{ b.frame.origin, b.radius };
}
Primitive
carrier(const TorusBand& b)
{
  return Torus{ b.frame.origin, b.frame.z(), b.major_radius, b.minor_radius };
}

// --- trim tests: p within `tolerance` of the trimmed patch

bool
contains(const PlanarFace& f, const Eigen::Vector3d& p, double tolerance)
{
  const Eigen::Vector3d q = f.frame.toLocal(p);
  return std::abs(q.z()) <= tolerance && f.region.contains(q.head<2>(), tolerance);
}
bool
contains(const CylinderBand& b, const Eigen::Vector3d& p, double tolerance)
{
  const Eigen::Vector3d q = b.frame.toLocal(p);
  return std::abs(std::hypot(q.x(), q.y()) - b.radius) <= tolerance &&
         q.z() >= b.z_min - tolerance && q.z() <= b.z_max + tolerance &&
         azimuthInRange(b, q, tolerance);
}
bool
contains(const ConeBand& b, const Eigen::Vector3d& p, double tolerance)
{
  // The distance in the meridian half-plane to the segment the band sweeps.
  const Eigen::Vector3d q = b.frame.toLocal(p);
  const Eigen::Vector2d m(std::hypot(q.x(), q.y()), q.z());
  const Eigen::Vector2d a(b.radius_at_min, b.z_min), e(b.radius_at_max, b.z_max);
  const double t = std::clamp((m - a).dot(e - a) / (e - a).squaredNorm(), 0.0, 1.0);
  return (m - (a + t * (e - a))).norm() <= tolerance && azimuthInRange(b, q, tolerance);
}
bool
contains(const SphereZone& b, const Eigen::Vector3d& p, double tolerance)
{
  const Eigen::Vector3d q = b.frame.toLocal(p);
  return std::abs(q.norm() - b.radius) <= tolerance && q.z() >= b.z_min - tolerance &&
         q.z() <= b.z_max + tolerance && azimuthInRange(b, q, tolerance);
}
bool
contains(const TorusBand& b, const Eigen::Vector3d& p, double tolerance)
{
  const Eigen::Vector3d q = b.frame.toLocal(p);
  const Eigen::Vector2d m(std::hypot(q.x(), q.y()) - b.major_radius, q.z()); // meridian plane
  return std::abs(m.norm() - b.minor_radius) <= tolerance &&
         angleInRange(std::atan2(m.y(), m.x()), b.tube_start, b.tube_end - b.tube_start,
                      tolerance / b.minor_radius) &&
         azimuthInRange(b, q, tolerance);
}

// --- validation

void
validate(const PlanarFace& f)
{
  require(f.region.area() > 0, "planar face with no area");
}
void
validate(const CylinderBand& b)
{
  require(b.radius > 0, "cylinder radius must be positive");
  require(b.z_max > b.z_min, "cylinder band needs z_min < z_max");
  requireAzimuthAndOrientation(b);
}
void
validate(const ConeBand& b)
{
  require(b.z_max > b.z_min, "cone band needs z_min < z_max");
  require(b.radius_at_min >= 0 && b.radius_at_max >= 0, "cone radii must not be negative");
  require(b.radius_at_min != b.radius_at_max, "cone band with equal radii is a cylinder");
  requireAzimuthAndOrientation(b);
}
void
validate(const SphereZone& b)
{
  require(b.radius > 0, "sphere radius must be positive");
  require(-b.radius <= b.z_min && b.z_min < b.z_max && b.z_max <= b.radius,
          "sphere zone needs -radius <= z_min < z_max <= radius");
  requireAzimuthAndOrientation(b);
}
void
validate(const TorusBand& b)
{
  require(b.minor_radius > 0 && b.major_radius > b.minor_radius,
          "torus needs major_radius > minor_radius > 0 (a ring torus)");
  require(b.tube_end > b.tube_start && b.tube_end - b.tube_start <= kTwoPi * (1 + 1e-12),
          "torus tube range must be in (0, 2 pi]");
  requireAzimuthAndOrientation(b);
}

// --- sampling and bounds: the planar face by its region, the bands through their charts

SurfaceSample
sample(const PlanarFace& f, Random& random)
{
  const Eigen::Vector2d q = f.region.sample(random);
  return { f.frame.toWorld(Eigen::Vector3d(q.x(), q.y(), 0)), f.frame.z(),
           Eigen::Vector2d::Zero() };
}
template <typename Band>
SurfaceSample
sample(const Band& b, Random& random)
{
  const double t = drawT(b, random);
  const double s = random.uniform();
  return chart(b, s, t);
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

Eigen::AlignedBox3d
bounds(const PlanarFace& f)
{
  // Holes never reach beyond the outer shape, so its bounds are the face's.
  const auto world = [&](const Eigen::Vector2d& q) {
    return f.frame.toWorld(Eigen::Vector3d(q.x(), q.y(), 0));
  };
  Eigen::AlignedBox3d box;
  if (const auto* poly = std::get_if<Polygon2d>(&f.region.outer)) {
    for (const Eigen::Vector2d& v : poly->vertices)
      box.extend(world(v));
  } else if (const auto* c = std::get_if<Circle2d>(&f.region.outer)) {
    box = circleBounds(world(c->center), f.frame.z(), c->radius);
  } else {
    const auto& slot = std::get<Stadium2d>(f.region.outer);
    box = circleBounds(world(slot.end_a), f.frame.z(), slot.radius);
    box.extend(circleBounds(world(slot.end_b), f.frame.z(), slot.radius));
  }
  return box;
}
template <typename Band>
Eigen::AlignedBox3d
bounds(const Band& b)
{
  constexpr int kAzimuthSteps = 257;
  const int t_steps = boundsStepsAlongT(b);
  Eigen::AlignedBox3d box;
  for (int i = 0; i < kAzimuthSteps; ++i)
    for (int j = 0; j < t_steps; ++j)
      box.extend(chart(b, i / double(kAzimuthSteps - 1), j / double(t_steps - 1)).position);
  return box;
}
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

double
patchArea(const PatchGeometry& patch)
{
  return std::visit([](const auto& p) { return area(p); }, patch);
}

SurfaceSample
samplePatch(const PatchGeometry& patch, Random& random)
{
  return std::visit([&](const auto& p) { return sample(p, random); }, patch);
}

Primitive
carrierPrimitive(const PatchGeometry& patch)
{
  return std::visit([](const auto& p) { return carrier(p); }, patch);
}

int
orientationSign(const PatchGeometry& patch)
{
  return std::visit(
      [](const auto& p) {
        if constexpr (std::is_same_v<std::decay_t<decltype(p)>, PlanarFace>)
          return 1; // the frame's z is the outward normal and the plane's normal
        else
          return p.orientation;
      },
      patch);
}

bool
patchContains(const PatchGeometry& patch, const Eigen::Vector3d& p, double tolerance)
{
  return std::visit([&](const auto& g) { return contains(g, p, tolerance); }, patch);
}

void
validatePatch(const PatchGeometry& patch)
{
  std::visit([](const auto& p) { validate(p); }, patch);
}

PrimitiveType
patchType(const PatchGeometry& patch)
{
  return typeOf(carrierPrimitive(patch));
}

PatchGeometry
posedPatch(const PatchGeometry& patch, const Eigen::Isometry3d& pose)
{
  return std::visit(
      [&](auto p) {
        p.frame.origin = pose * p.frame.origin;
        p.frame.axes = pose.linear() * p.frame.axes;
        return PatchGeometry(std::move(p));
      },
      patch);
}

Eigen::AlignedBox3d
patchBounds(const PatchGeometry& patch, const Eigen::Isometry3d& pose)
{
  return std::visit([](const auto& p) { return bounds(p); }, posedPatch(patch, pose));
}

} // namespace hps::generator
