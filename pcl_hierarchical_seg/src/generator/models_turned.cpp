// Turned parts: solids of revolution about the local z axis, built from discs, annuli,
// cylinder, cone, sphere and torus bands, with fillets, chamfers, grooves and bores.

#include <pcl_hierarchical_seg/generator/model_catalog.h>
#include <pcl_hierarchical_seg/generator/part_builder.h>

#include <cmath>

namespace hps::generator {

namespace {
using Eigen::Vector3d;

/// The frame on the axis at height z (centres of spheres and tori).
Frame
onAxis(double z)
{
  return Frame::at(Vector3d(0, 0, z));
}

ModelDefinition
steppedShaft()
{
  // Three journals (40, 28, 20 mm across); a convex 2 mm edge fillet at the large end, a
  // concave 3 mm fillet at the first shoulder, a sharp second shoulder and a 1.5 mm x 45-degree
  // chamfer at the small end.
  const Frame axis;
  ModelDefinition def;
  def.patches = {
    ringFace(axis, 0, 0, 18, false, "end face (large end)"),
    torusBand(onAxis(2), 18, 2, -kPi / 2, 0, 1, "edge fillet (convex)"),
    cylinderBand(axis, 20, 2, 40, 1, "large journal"),
    ringFace(axis, 40, 17, 20, true, "shoulder face"),
    torusBand(onAxis(43), 17, 3, kPi, 1.5 * kPi, -1, "shoulder fillet (concave)"),
    cylinderBand(axis, 14, 43, 90, 1, "middle journal"),
    ringFace(axis, 90, 10, 14, true, "second shoulder face"),
    cylinderBand(axis, 10, 90, 118.5, 1, "small journal"),
    coneBand(axis, 118.5, 10, 120, 8.5, 1, "end chamfer"),
    ringFace(axis, 120, 0, 8.5, true, "end face (small end)"),
  };
  def.inside = [](const Vector3d& p) {
    const double rho = axialRadius(p), z = p.z();
    if (z < 0 || z > 120)
      return false;
    if (z <= 40) {
      if (rho > 20)
        return false;
      return z >= 2 || rho <= 18 || std::hypot(rho - 18, z - 2) <= 2; // rounded edge
    }
    if (z <= 90) {
      if (rho <= 14)
        return true;
      return z < 43 && rho <= 17 && std::hypot(rho - 17, z - 43) >= 3; // fillet material
    }
    return rho <= (z <= 118.5 ? 10 : 10 - (z - 118.5));
  };
  return def;
}

ModelDefinition
flange()
{
  // A 120 mm flange with a hub, a chamfered bore and six bolt holes on a 90 mm pitch circle.
  constexpr double disc_r = 60, disc_t = 12, hub_r = 25, top = 42, bore = 12, chamfer = 1.5;
  constexpr double pitch = 45, bolt_r = 4.5;
  const Frame axis;
  ModelDefinition def;
  def.patches = {
    ringFace(axis, 0, bore, disc_r, false, "flange back face"),
    cylinderBand(axis, disc_r, 0, disc_t, 1, "flange rim"),
    ringFace(axis, disc_t, hub_r, disc_r, true, "flange front face"),
    cylinderBand(axis, hub_r, disc_t, top, 1, "hub"),
    ringFace(axis, top, bore + chamfer, hub_r, true, "hub end face"),
    coneBand(axis, top - chamfer, bore, top, bore + chamfer, -1, "bore chamfer"),
    cylinderBand(axis, bore, 0, top - chamfer, -1, "bore"),
  };
  std::vector<Vector3d> bolts;
  for (int k = 0; k < 6; ++k) {
    const double a = degrees(15 + 60 * k);
    bolts.emplace_back(pitch * std::cos(a), pitch * std::sin(a), 0);
    cutCircularHole(def.patches[0], bolts.back(), Vector3d::UnitZ(), bolt_r);
    cutCircularHole(def.patches[2], bolts.back(), Vector3d::UnitZ(), bolt_r);
    def.patches.push_back(
        cylinderBand(Frame::at(bolts.back()), bolt_r, 0, disc_t, -1, "bolt hole wall"));
  }
  def.inside = [=](const Vector3d& p) {
    const double rho = axialRadius(p), z = p.z();
    if (z < 0 || z > top || rho < bore + std::max(0.0, z - (top - chamfer)))
      return false;
    if (rho > (z <= disc_t ? disc_r : hub_r))
      return false;
    for (const Vector3d& b : bolts)
      if (std::hypot(p.x() - b.x(), p.y() - b.y()) < bolt_r)
        return false;
    return true;
  };
  return def;
}

ModelDefinition
knob()
{
  // A 30 mm knob: a domed spherical cap meeting the grip cylinder at a crease, a concave
  // semicircular grip groove (a torus between two bands of one cylinder) and a blind bore.
  constexpr double r = 15, height = 30, dome_r = 20, groove_z = 15, groove_r = 2;
  constexpr double hole_r = 4, hole_depth = 12;
  const double dome_z = height - std::sqrt(dome_r * dome_r - r * r);
  const Frame axis;
  ModelDefinition def;
  def.patches = {
    ringFace(axis, 0, hole_r, r, false, "base face"),
    cylinderBand(axis, hole_r, 0, hole_depth, -1, "blind hole wall"),
    ringFace(axis, hole_depth, 0, hole_r, false, "blind hole floor"),
    cylinderBand(axis, r, 0, groove_z - groove_r, 1, "grip cylinder (below the groove)"),
    torusBand(onAxis(groove_z), r, groove_r, kPi / 2, 1.5 * kPi, -1, "grip groove"),
    cylinderBand(axis, r, groove_z + groove_r, height, 1, "grip cylinder (above the groove)"),
    sphereZone(onAxis(dome_z), dome_r, height - dome_z, dome_r, 1, "domed cap"),
  };
  def.inside = [=](const Vector3d& p) {
    const double rho = axialRadius(p), z = p.z();
    if (z < 0 || (rho < hole_r && z < hole_depth))
      return false;
    if (z <= height)
      return rho <= r && std::hypot(rho - r, z - groove_z) >= groove_r;
    return (p - Vector3d(0, 0, dome_z)).norm() <= dome_r;
  };
  return def;
}

ModelDefinition
capsulePin()
{
  // A 20 mm pin: a hemispherical end tangent to the shank (no crease, only a curvature step),
  // a retaining-ring groove and a chamfered flat end.
  constexpr double r = 10, length = 50, groove_lo = 12, groove_hi = 14, groove_r = 8.5;
  const Frame axis;
  ModelDefinition def;
  def.patches = {
    ringFace(axis, 0, 0, r - 1, false, "flat end face"),
    coneBand(axis, 0, r - 1, 1, r, 1, "end chamfer"),
    cylinderBand(axis, r, 1, groove_lo, 1, "shank (below the groove)"),
    ringFace(axis, groove_lo, groove_r, r, true, "groove wall (lower)"),
    cylinderBand(axis, groove_r, groove_lo, groove_hi, 1, "groove bottom"),
    ringFace(axis, groove_hi, groove_r, r, false, "groove wall (upper)"),
    cylinderBand(axis, r, groove_hi, length, 1, "shank"),
    sphereZone(onAxis(length), r, 0, r, 1, "hemispherical end"),
  };
  def.inside = [=](const Vector3d& p) {
    const double rho = axialRadius(p), z = p.z();
    if (z < 0)
      return false;
    if (z > length)
      return (p - Vector3d(0, 0, length)).norm() <= r;
    if (z < 1)
      return rho <= r - 1 + z;
    return rho <= (z > groove_lo && z < groove_hi ? groove_r : r);
  };
  return def;
}

ModelDefinition
nozzle()
{
  // A hollow nozzle: outer and inner tapers are coaxial cones with different apexes and
  // half-angles (21.8 and 19.8 degrees), so one cone cannot explain both.
  const Frame axis;
  ModelDefinition def;
  def.patches = {
    ringFace(axis, 0, 14, 20, false, "inlet end face"),
    cylinderBand(axis, 20, 0, 20, 1, "body"),
    coneBand(axis, 20, 20, 50, 8, 1, "outer taper"),
    cylinderBand(axis, 8, 50, 70, 1, "tip"),
    ringFace(axis, 70, 5, 8, true, "outlet end face"),
    cylinderBand(axis, 5, 47, 70, -1, "outlet bore"),
    coneBand(axis, 22, 14, 47, 5, -1, "inner taper"),
    cylinderBand(axis, 14, 0, 22, -1, "inlet bore"),
  };
  def.inside = [](const Vector3d& p) {
    const double rho = axialRadius(p), z = p.z();
    if (z < 0 || z > 70)
      return false;
    const double outer = z <= 20 ? 20 : (z <= 50 ? 20 - 12 * (z - 20) / 30 : 8);
    const double inner = z <= 22 ? 14 : (z <= 47 ? 14 - 9 * (z - 22) / 25 : 5);
    return rho <= outer && rho >= inner;
  };
  return def;
}

ModelDefinition
ballStud()
{
  // A ball stud: a 24 mm ball with a flat, on a neck that meets it at a crease, a collar with
  // a shoulder and a chamfer.
  constexpr double ball = 12, flat = 9, neck = 6, collar = 10;
  const double neck_top = -std::sqrt(ball * ball - neck * neck);
  const Frame axis;
  ModelDefinition def;
  def.patches = {
    ringFace(axis, flat, 0, std::sqrt(ball * ball - flat * flat), true, "ball flat"),
    sphereZone(Frame(), ball, neck_top, flat, 1, "ball"),
    cylinderBand(axis, neck, -25, neck_top, 1, "neck"),
    ringFace(axis, -25, neck, collar, true, "collar shoulder"),
    cylinderBand(axis, collar, -33, -25, 1, "collar"),
    coneBand(axis, -34, collar - 1, -33, collar, 1, "collar chamfer"),
    ringFace(axis, -34, 0, collar - 1, false, "base face"),
  };
  def.inside = [=](const Vector3d& p) {
    const double rho = axialRadius(p), z = p.z();
    if (z < -34 || z > flat)
      return false;
    if (p.norm() <= ball || (rho <= neck && z >= -25 && z <= 0))
      return true;
    return z <= -25 && rho <= (z < -33 ? collar - 1 + (z + 34) : collar);
  };
  return def;
}

ModelDefinition
cupSocket()
{
  // A socket: a concave spherical cup (normals towards the sphere's centre) in the top face,
  // a convex rim fillet tangent to the top face and the body, a chamfered base.
  constexpr double r = 20, height = 25, fillet = 3, cup_r = 12, cup_z = 29;
  const double cup_rim = std::sqrt(cup_r * cup_r - (cup_z - height) * (cup_z - height));
  const Frame axis;
  ModelDefinition def;
  def.patches = {
    ringFace(axis, 0, 0, r - 1.5, false, "base face"),
    coneBand(axis, 0, r - 1.5, 1.5, r, 1, "base chamfer"),
    cylinderBand(axis, r, 1.5, height - fillet, 1, "body"),
    torusBand(onAxis(height - fillet), r - fillet, fillet, 0, kPi / 2, 1,
              "rim fillet (convex)"),
    ringFace(axis, height, cup_rim, r - fillet, true, "top face"),
    sphereZone(onAxis(cup_z), cup_r, -cup_r, height - cup_z, -1, "spherical cup"),
  };
  def.inside = [=](const Vector3d& p) {
    const double rho = axialRadius(p), z = p.z();
    if (z < 0 || z > height || (p - Vector3d(0, 0, cup_z)).norm() < cup_r)
      return false;
    if (z < 1.5)
      return rho <= r - 1.5 + z;
    if (z <= height - fillet)
      return rho <= r;
    const double dz = z - (height - fillet);
    return rho <= r - fillet + std::sqrt(std::max(0.0, fillet * fillet - dz * dz));
  };
  return def;
}
} // namespace

void
detail::addTurnedParts(std::vector<CatalogEntry>& catalog)
{
  catalog.push_back({ "stepped_shaft",
                      "120 mm shaft, 3 coaxial journals, convex and concave torus fillets, a "
                      "chamfer: coaxial cylinders of close radii",
                      steppedShaft });
  catalog.push_back(
      { "flange",
        "120 mm flange with hub, chamfered bore and 6 bolt holes: identical parallel "
        "cylinders, wide annuli",
        flange });
  catalog.push_back(
      { "knob",
        "30 mm knob: spherical cap at a crease, concave torus groove splitting one "
        "cylinder in two faces, blind bore",
        knob });
  catalog.push_back({ "capsule_pin",
                      "20 mm pin with a tangent hemispherical end and a ring groove: sphere-"
                      "cylinder join with no crease",
                      capsulePin });
  catalog.push_back(
      { "nozzle",
        "hollow nozzle, outer and inner tapers of different angles: coaxial cones "
        "and cylinders, inward normals",
        nozzle });
  catalog.push_back({ "ball_stud",
                      "ball stud: sphere zone with a flat, neck, collar, chamfer: a sphere "
                      "between planes and cylinders",
                      ballStud });
  catalog.push_back({ "cup_socket",
                      "socket with a concave spherical cup and a convex rim fillet: concave "
                      "sphere, tangent torus-plane-cylinder",
                      cupSocket });
}

} // namespace hps::generator
