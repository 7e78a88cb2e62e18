// Prismatic parts: plates, blocks and brackets whose faces are mostly planes, with holes,
// countersinks, counterbores and slots cut through them.

#include <pcl_hierarchical_seg/generator/model_catalog.h>
#include <pcl_hierarchical_seg/generator/part_builder.h>

#include <cmath>

namespace hps::generator {

namespace {
using Eigen::Vector2d;
using Eigen::Vector3d;

const std::vector<std::string> kRectangleSides = { "front face (-y)", "right face (+x)",
                                                   "back face (+y)", "left face (-x)" };
// addPrism appends the sides first, then the bottom and the top cap.
constexpr std::size_t kBottom = 4, kTop = 5;

ModelDefinition
box()
{
  ModelDefinition def;
  addPrism(def.patches, Frame(), rectangle(-40, -25, 40, 25), -15, 15, kRectangleSides,
           "bottom face", "top face");
  def.inside = [=](const Vector3d& p) {
    return insideAlignedBox(p, Vector3d(-40, -25, -15), Vector3d(40, 25, 15));
  };
  return def;
}

struct Hole
{
  double x, y, radius;
};

ModelDefinition
plateWithHoles()
{
  // Four through holes from 8 mm to 30 mm across, one close to an edge; the 8 mm one keeps
  // about 0.6 % of the points.
  static const Hole holes[] = {
    { -60, -30, 4 }, { -55, 30, 6 }, { 10, 15, 10 }, { 55, -20, 15 }
  };
  constexpr double thickness = 12;
  ModelDefinition def;
  const std::size_t first = addPrism(def.patches, Frame(), rectangle(-90, -60, 90, 60), 0,
                                     thickness, kRectangleSides, "bottom face", "top face");
  for (const Hole& h : holes) {
    const Vector3d centre(h.x, h.y, 0);
    cutCircularHole(def.patches[first + kBottom], centre, Vector3d::UnitZ(), h.radius);
    cutCircularHole(def.patches[first + kTop], centre, Vector3d::UnitZ(), h.radius);
    def.patches.push_back(
        cylinderBand(Frame::at(centre), h.radius, 0, thickness, -1,
                     "hole wall (d " + std::to_string(int(2 * h.radius)) + " mm)"));
  }
  def.inside = [=](const Vector3d& p) {
    if (!insideAlignedBox(p, Vector3d(-90, -60, 0), Vector3d(90, 60, thickness)))
      return false;
    for (const Hole& h : holes)
      if (std::hypot(p.x() - h.x, p.y() - h.y) < h.radius)
        return false;
    return true;
  };
  return def;
}

ModelDefinition
countersunkPlate()
{
  // M6-like holes: 6.4 mm clearance bore; 90-degree countersinks 12.8 mm across; one
  // counterbore 11 mm across and 5 mm deep with its flat floor.
  constexpr double thickness = 10, bore = 3.2, sink = 6.4,
                   sink_start = thickness - (sink - bore);
  constexpr double cb_radius = 5.5, cb_floor = 5;
  static const Vector2d sinks[] = { { -32, -10 }, { -32, 12 }, { 2, -10 } };
  static const Vector2d counterbore(28, 5);
  ModelDefinition def;
  const std::size_t first = addPrism(def.patches, Frame(), rectangle(-45, -25, 45, 25), 0,
                                     thickness, kRectangleSides, "bottom face", "top face");
  for (const Vector2d& c : sinks) {
    const Vector3d centre(c.x(), c.y(), 0);
    cutCircularHole(def.patches[first + kBottom], centre, Vector3d::UnitZ(), bore);
    cutCircularHole(def.patches[first + kTop], centre, Vector3d::UnitZ(), sink);
    def.patches.push_back(
        cylinderBand(Frame::at(centre), bore, 0, sink_start, -1, "countersunk hole bore"));
    def.patches.push_back(
        coneBand(Frame::at(centre), sink_start, bore, thickness, sink, -1, "countersink cone"));
  }
  const Vector3d cb(counterbore.x(), counterbore.y(), 0);
  cutCircularHole(def.patches[first + kBottom], cb, Vector3d::UnitZ(), bore);
  cutCircularHole(def.patches[first + kTop], cb, Vector3d::UnitZ(), cb_radius);
  def.patches.push_back(
      cylinderBand(Frame::at(cb), bore, 0, cb_floor, -1, "counterbored hole bore"));
  def.patches.push_back(
      ringFace(Frame::at(cb), cb_floor, bore, cb_radius, true, "counterbore floor"));
  def.patches.push_back(
      cylinderBand(Frame::at(cb), cb_radius, cb_floor, thickness, -1, "counterbore wall"));
  def.inside = [=](const Vector3d& p) {
    if (!insideAlignedBox(p, Vector3d(-45, -25, 0), Vector3d(45, 25, thickness)))
      return false;
    for (const Vector2d& c : sinks) {
      const double rho = std::hypot(p.x() - c.x(), p.y() - c.y());
      if (rho < bore + std::max(0.0, p.z() - sink_start)) // the 45-degree countersink
        return false;
    }
    const double rho = std::hypot(p.x() - counterbore.x(), p.y() - counterbore.y());
    return rho >= (p.z() > cb_floor ? cb_radius : bore);
  };
  return def;
}

ModelDefinition
lBracket()
{
  // An L profile whose leg leans back 20 degrees (110 degrees between the legs), extruded
  // 40 mm; a slot through the base and a round hole through the leg.
  constexpr double t = 8, base = 80, leg = 55, width = 40, hole_radius = 5;
  constexpr double slot_radius = 4.5, slot_z = 20, slot_a = 32, slot_b = 56, hole_at = 36;
  const double tilt = degrees(110);
  const Vector2d u(std::cos(tilt), std::sin(tilt));        // along the leg
  const Vector2d m(std::sin(tilt), -std::cos(tilt));       // across the leg, into the part
  const Vector2d inner_corner((t - m.y() * t) / m.x(), t); // m . q = t meets y = t
  const Vector2d leg_top = leg * u;
  const Polygon2d profile{ { Vector2d(0, 0), Vector2d(base, 0), Vector2d(base, t), inner_corner,
                             leg_top + t * m, leg_top } };
  ModelDefinition def;
  const std::size_t first = addPrism(def.patches, Frame(), profile, 0, width,
                                     { "base bottom face", "base end face", "base top face",
                                       "leg inner face", "leg end face", "leg outer face" },
                                     "profile face (near)", "profile face (far)");
  // The slot runs through the base along y.
  const Vector3d a(slot_a, 0, slot_z), b(slot_b, 0, slot_z);
  for (std::size_t side : { first + 0, first + 2 })
    cutSlot(def.patches[side], a, b, Vector3d::UnitY(), slot_radius);
  def.patches.push_back(planarFace(
      Frame::fromAxes(a + Vector3d(0, 0, slot_radius), Vector3d::UnitX(), Vector3d::UnitY(),
                      -Vector3d::UnitZ()),
      Region2d{ rectangle(0, 0, slot_b - slot_a, t), {} }, "slot flat wall (upper)"));
  def.patches.push_back(planarFace(Frame::at(a - Vector3d(0, 0, slot_radius)),
                                   Region2d{ rectangle(0, 0, slot_b - slot_a, t), {} },
                                   "slot flat wall (lower)"));
  for (const double side : { -1.0, 1.0 }) {
    CylinderBand end;
    end.frame = Frame::fromAxes(side < 0 ? a : b, side * Vector3d::UnitX(), Vector3d::UnitZ(),
                                Vector3d::UnitY());
    end.radius = slot_radius;
    end.z_min = 0;
    end.z_max = t;
    end.angle_start = -kPi / 2; // the half facing away from the slot's middle
    end.angle_span = kPi;
    end.orientation = -1;
    def.patches.push_back(SurfacePatch{ end, "slot round end" });
  }
  // The hole goes through the leg along m.
  const Vector3d hole_point(hole_at * u.x(), hole_at * u.y(), width / 2);
  const Vector3d across(m.x(), m.y(), 0);
  for (std::size_t side : { first + 3, first + 5 })
    cutCircularHole(def.patches[side], hole_point, across, hole_radius);
  def.patches.push_back(cylinderBand(Frame::withZ(hole_point, across, Vector3d::UnitZ()),
                                     hole_radius, 0, t, -1, "leg hole wall"));
  def.inside = [=](const Vector3d& p) {
    if (p.z() < 0 || p.z() > width || !insidePolygon(profile, p.head<2>()))
      return false;
    const double along = std::clamp(p.x(), slot_a, slot_b);
    if (std::hypot(p.x() - along, p.z() - slot_z) < slot_radius)
      return false;
    return distanceToLine(p, hole_point, across) >= hole_radius;
  };
  return def;
}

ModelDefinition
vBlock()
{
  // A V-block: a 100-degree groove with a relief slot at its root and 20-degree bevels on the
  // top edges, so that neighbouring planes meet at 160, 130 and 110 degrees, not only at 90.
  constexpr double half_width = 30, height = 40, depth = 12, relief = 2, relief_depth = 4;
  constexpr double half_length = 40, bevel_drop = 3;
  const double bevel_run = bevel_drop / std::tan(degrees(20));
  const double flank_run = depth / std::tan(degrees(50));
  const double root = height - depth;
  std::vector<Vector2d> right = { { half_width, 0 },
                                  { half_width, height - bevel_drop },
                                  { half_width - bevel_run, height },
                                  { relief + flank_run, height },
                                  { relief, root },
                                  { relief, root - relief_depth } };
  Polygon2d profile{ { Vector2d(-half_width, 0) } };
  for (const Vector2d& v : right)
    profile.vertices.push_back(v);
  for (auto it = right.rbegin(); it != right.rend() - 1; ++it) // mirror, without the base
    profile.vertices.push_back(Vector2d(-it->x(), it->y()));
  // The profile lies in the (y, z) plane and is extruded along x.
  const Frame frame = Frame::fromAxes(Vector3d::Zero(), Vector3d::UnitY(), Vector3d::UnitZ(),
                                      Vector3d::UnitX());
  ModelDefinition def;
  addPrism(def.patches, frame, profile, -half_length, half_length,
           { "base face", "right side face", "right bevel (20 deg)", "right top land",
             "right V flank", "right relief wall", "relief floor", "left relief wall",
             "left V flank", "left top land", "left bevel (20 deg)", "left side face" },
           "front end face", "back end face");
  def.inside = [=](const Vector3d& p) {
    return std::abs(p.x()) <= half_length && insidePolygon(profile, Vector2d(p.y(), p.z()));
  };
  return def;
}

ModelDefinition
hexNut()
{
  // M12-like nut, 24 mm across flats and 10 mm thick, with 1 mm 45-degree bore chamfers.
  constexpr double across_flats = 24, thickness = 10, bore = 6, chamfer = 1;
  const double corner = across_flats / 2 / std::cos(degrees(30));
  Polygon2d hexagon;
  for (int k = 0; k < 6; ++k)
    hexagon.vertices.push_back(corner *
                               Vector2d(std::cos(degrees(60 * k)), std::sin(degrees(60 * k))));
  ModelDefinition def;
  const std::size_t first =
      addPrism(def.patches, Frame(), hexagon, 0, thickness,
               { "flat 1", "flat 2", "flat 3", "flat 4", "flat 5", "flat 6" }, "bearing face",
               "top face");
  for (std::size_t cap : { first + 6, first + 7 })
    cutCircularHole(def.patches[cap], Vector3d::Zero(), Vector3d::UnitZ(), bore + chamfer);
  def.patches.push_back(cylinderBand(Frame(), bore, chamfer, thickness - chamfer, -1, "bore"));
  def.patches.push_back(
      coneBand(Frame(), 0, bore + chamfer, chamfer, bore, -1, "bore chamfer (bearing side)"));
  def.patches.push_back(coneBand(Frame(), thickness - chamfer, bore, thickness, bore + chamfer,
                                 -1, "bore chamfer (top)"));
  def.inside = [=](const Vector3d& p) {
    if (p.z() < 0 || p.z() > thickness || !insidePolygon(hexagon, p.head<2>()))
      return false;
    const double bore_at =
        bore + std::max(0.0, chamfer - p.z()) + std::max(0.0, p.z() - (thickness - chamfer));
    return axialRadius(p) >= bore_at;
  };
  return def;
}
} // namespace

void
detail::addPrismaticParts(std::vector<CatalogEntry>& catalog)
{
  catalog.push_back(
      { "box", "80 x 50 x 30 mm block, 6 planes at sharp 90-degree edges: the baseline", box });
  catalog.push_back(
      { "plate_holes",
        "180 x 120 x 12 mm plate, 4 through holes 8-30 mm: inward-facing cylinders, "
        "small features next to large planes",
        plateWithHoles });
  catalog.push_back(
      { "countersunk_plate",
        "90 x 50 x 10 mm plate, 3 countersunk holes and a counterbore: small cones "
        "and cylinders in series, a floor annulus",
        countersunkPlate });
  catalog.push_back({ "l_bracket",
                      "L bracket, legs at 110 degrees, a slot and a hole: non-orthogonal and "
                      "concave plane edges, half-cylinders",
                      lBracket });
  catalog.push_back({ "v_block",
                      "V-block with a relief slot and 20-degree bevels: planes at 160/130/110 "
                      "degrees, narrow faces",
                      vBlock });
  catalog.push_back({ "hex_nut",
                      "M12-like hex nut, 24 mm across flats, chamfered bore: six planes at 120 "
                      "degrees, small chamfer cones",
                      hexNut });
}

} // namespace hps::generator
