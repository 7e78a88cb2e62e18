#pragma once
/// \file trimmed_patch.h
/// \brief The trimmed patches parts are made of: a primitive surface cut to a CAD face.
///
/// One plain struct per primitive type, laid out in a Frame (the curved ones around the
/// frame's z axis, azimuths measured from its x axis towards its y axis), and one set of
/// functions over all of them: exact area, an area-uniform sampler (a point, the solid's
/// outward normal there and the principal curvatures), the untrimmed carrier primitive, the
/// bounds, and a membership test used by the watertightness tests. Aggregates: a patch can be
/// written CylinderBand{ frame, radius, z_min, z_max } with the defaults for the rest.

#include <pcl_hierarchical_seg/core/primitive.h>
#include <pcl_hierarchical_seg/generator/frame.h>
#include <pcl_hierarchical_seg/generator/random.h>
#include <pcl_hierarchical_seg/generator/region2d.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <variant>

namespace hps::generator {

/// A point of a patch, the outward unit normal of the solid there, and the signed principal
/// curvatures (k1 <= k2) in the core's convention: positive where the surface bends away from
/// that normal (a convex sphere (1/R, 1/R), a hole wall (-1/r, 0)).
struct SurfaceSample
{
  Eigen::Vector3d position;
  Eigen::Vector3d normal;
  Eigen::Vector2d curvatures;
};

/// The plane z = 0 of `frame` trimmed to `region` (in the frame's x, y). The frame's z axis is
/// the solid's outward normal, and the carrier Plane's normal.
struct PlanarFace
{
  Frame frame;
  Region2d region;
};

/// The cylinder of `radius` around the frame's z axis, heights [z_min, z_max], azimuths
/// [angle_start, angle_start + angle_span] (radians, span in (0, 2 pi]). `orientation` is +1
/// when the solid's outward normal points away from the axis (a shaft), -1 when towards it (a
/// hole wall).
struct CylinderBand
{
  Frame frame;
  double radius = 1;
  double z_min = 0;
  double z_max = 1;
  double angle_start = 0;
  double angle_span = kTwoPi;
  int orientation = 1;
};

/// A cone frustum band around the frame's z axis: the radius runs linearly from
/// radius_at_min at z_min to radius_at_max at z_max (the two differ; one may be 0, a pointed
/// tip). Azimuths and orientation as for CylinderBand (+1: normals away from the axis, a
/// chamfer on a shaft; -1: towards it, a countersink). Its carrier Cone has the apex where
/// the radius would reach 0 and axis_dir towards the opening.
struct ConeBand
{
  Frame frame;
  double z_min = 0;
  double z_max = 1;
  double radius_at_min = 1;
  double radius_at_max = 0.5;
  double angle_start = 0;
  double angle_span = kTwoPi;
  int orientation = 1;
};

/// The sphere of `radius` about the frame's origin, between heights z_min and z_max along the
/// frame's z (-radius <= z_min < z_max <= radius: a cap, a zone, a hemisphere), over an azimuth
/// range. +1: normals away from the centre (a dome), -1: towards it (a spherical cup).
struct SphereZone
{
  Frame frame;
  double radius = 1;
  double z_min = -1;
  double z_max = 1;
  double angle_start = 0;
  double angle_span = kTwoPi;
  int orientation = 1;
};

/// The ring torus (major_radius > minor_radius) around the frame's z axis through its
/// origin: the point at azimuth u and tube angle v is
///   origin + (R + r cos v) (cos u x + sin u y) + r sin v z,
/// v = 0 on the outer equator, pi/2 on top, pi on the inner equator. The band covers
/// v in [tube_start, tube_end] (tube_end - tube_start in (0, 2 pi]) and an azimuth range.
/// +1: normals away from the circular axis (a convex fillet, a pipe bend); -1: towards it (a
/// concave fillet at a shoulder, a groove, the bore of a bent pipe).
struct TorusBand
{
  Frame frame;
  double major_radius = 2;
  double minor_radius = 1;
  double tube_start = -kPi;
  double tube_end = kPi;
  double angle_start = 0;
  double angle_span = kTwoPi;
  int orientation = 1;
};

/// One trimmed patch of any type (the alternatives are in PrimitiveType order, but use
/// patchType() rather than index()).
using PatchGeometry = std::variant<PlanarFace, SphereZone, CylinderBand, ConeBand, TorusBand>;

/// A face of a part: its geometry and what it is ("top face", "hole wall", "fillet").
struct SurfacePatch
{
  PatchGeometry geometry;
  std::string role;
};

double
patchArea(const PatchGeometry& patch);
/// An area-uniform sample of the patch.
SurfaceSample
samplePatch(const PatchGeometry& patch, Random& random);
/// The untrimmed primitive the patch lies on.
Primitive
carrierPrimitive(const PatchGeometry& patch);
/// +1 when the solid's outward normal is hps::normalAt(carrier, p), -1 when it is the opposite.
int
orientationSign(const PatchGeometry& patch);
/// True when p lies on the trimmed patch, within `tolerance` (a length) of it.
bool
patchContains(const PatchGeometry& patch, const Eigen::Vector3d& p, double tolerance);
/// Throws std::logic_error for a malformed patch (non-positive radius, empty range, ...).
void
validatePatch(const PatchGeometry& patch);
/// The type of the patch's carrier primitive.
PrimitiveType
patchType(const PatchGeometry& patch);
/// The same patch moved by `pose` (its frame is; the shape is not).
PatchGeometry
posedPatch(const PatchGeometry& patch, const Eigen::Isometry3d& pose);
/// Axis-aligned bounds of the patch moved by `pose`: exact for planar faces (their outer
/// shape) and within ~1e-4 of the patch size for the curved ones (a 257 x 257 grid over their
/// parameters; 257 x 2 for the ruled cylinder and cone bands, whose extremes lie on their
/// boundary arcs).
Eigen::AlignedBox3d
patchBounds(const PatchGeometry& patch, const Eigen::Isometry3d& pose);

/// True when `angle` is in [start, start + span] modulo 2 pi, allowing `tolerance` radians.
bool
angleInRange(double angle, double start, double span, double tolerance);

} // namespace hps::generator
