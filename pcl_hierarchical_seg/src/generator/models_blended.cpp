// Blended parts: surfaces that meet tangentially (no crease), where only the curvature
// changes from one face to the next: the hard case for any normal-based segmentation.

#include <pcl_hierarchical_seg/generator/model_catalog.h>
#include <pcl_hierarchical_seg/generator/part_builder.h>

#include <cmath>

namespace hps::generator {

namespace {
using Eigen::Vector3d;

const char* const kAxisNames[3] = { "x", "y", "z" };

ModelDefinition
roundedBox()
{
  // A 60 x 40 x 25 mm box rounded with a 5 mm radius: 6 faces, 12 quarter-cylinders and
  // 8 sphere octants, all tangent-continuous (the Minkowski sum of a box and a ball).
  const Vector3d half(25, 15, 7.5);
  constexpr double r = 5;
  ModelDefinition def;
  const Eigen::Matrix3d e = Eigen::Matrix3d::Identity();
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    for (const double s : { -1.0, 1.0 }) {
      const Frame f =
          Frame::fromAxes(s * (half(a) + r) * e.col(a), e.col(b), e.col(c), s * e.col(a));
      def.patches.push_back(
          planarFace(f, Region2d{ rectangle(-half(b), -half(c), half(b), half(c)), {} },
                     std::string("face ") + (s < 0 ? "-" : "+") + kAxisNames[a]));
    }
  }
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    for (const double sb : { -1.0, 1.0 })
      for (const double sc : { -1.0, 1.0 }) {
        CylinderBand edge;
        edge.frame = Frame::fromAxes(sb * half(b) * e.col(b) + sc * half(c) * e.col(c),
                                     sb * e.col(b), sc * e.col(c), e.col(a));
        edge.radius = r;
        edge.z_min = -half(a);
        edge.z_max = half(a);
        edge.angle_span = kPi / 2; // the quadrant between the two faces it blends
        def.patches.push_back(
            SurfacePatch{ edge, std::string("edge round (along ") + kAxisNames[a] + ")" });
      }
  }
  for (const double sx : { -1.0, 1.0 })
    for (const double sy : { -1.0, 1.0 })
      for (const double sz : { -1.0, 1.0 }) {
        SphereZone corner;
        corner.frame = Frame::fromAxes(Vector3d(sx, sy, sz).cwiseProduct(half), sx * e.col(0),
                                       sy * e.col(1), sz * e.col(2));
        corner.radius = r;
        corner.z_min = 0;
        corner.z_max = r;
        corner.angle_span = kPi / 2; // one octant
        def.patches.push_back(SurfacePatch{ corner, "corner ball" });
      }
  def.inside = [=](const Vector3d& p) { return distanceToCentredBox(p, half) <= r; };
  return def;
}

ModelDefinition
pipeElbow()
{
  // A 90-degree elbow of a 24 x 3 mm tube on a 40 mm bend radius, with straight legs of
  // 30 and 45 mm: each tube wall is cylinder - torus - cylinder, tangent at both joins.
  constexpr double bend = 40, outer = 12, inner = 9, leg_a = 30, leg_b = 45;
  // Leg A runs along y through (bend, 0, 0), for y in [-leg_a, 0]; leg B along x through
  // (0, bend, 0), for x in [-leg_b, 0]; the bend is the quarter torus with x, y >= 0.
  const Frame axis_a = Frame::fromAxes(Vector3d(bend, 0, 0), Vector3d::UnitZ(),
                                       Vector3d::UnitX(), Vector3d::UnitY());
  const Frame axis_b = Frame::fromAxes(Vector3d(0, bend, 0), Vector3d::UnitY(),
                                       Vector3d::UnitZ(), Vector3d::UnitX());
  ModelDefinition def;
  for (const auto& [radius, orientation, wall] :
       { std::make_tuple(outer, 1, "outside"), std::make_tuple(inner, -1, "bore") }) {
    def.patches.push_back(cylinderBand(axis_a, radius, -leg_a, 0, orientation,
                                       std::string("straight leg A (") + wall + ")"));
    TorusBand elbow;
    elbow.major_radius = bend;
    elbow.minor_radius = radius;
    elbow.angle_span = kPi / 2;
    elbow.orientation = orientation;
    def.patches.push_back(SurfacePatch{ elbow, std::string("bend (") + wall + ")" });
    def.patches.push_back(cylinderBand(axis_b, radius, -leg_b, 0, orientation,
                                       std::string("straight leg B (") + wall + ")"));
  }
  def.patches.push_back(ringFace(axis_a, -leg_a, inner, outer, false, "end face A"));
  def.patches.push_back(ringFace(axis_b, -leg_b, inner, outer, false, "end face B"));
  def.inside = [=](const Vector3d& p) {
    double d = -1; // distance from the tube's centre line
    if (p.y() >= -leg_a && p.y() <= 0 && p.x() > 0)
      d = std::hypot(p.x() - bend, p.z());
    else if (p.x() >= 0 && p.y() >= 0)
      d = std::hypot(std::hypot(p.x(), p.y()) - bend, p.z());
    else if (p.x() >= -leg_b && p.x() <= 0 && p.y() > 0)
      d = std::hypot(p.y() - bend, p.z());
    return d >= inner && d <= outer;
  };
  return def;
}

ModelDefinition
torusRing()
{
  // A complete 76 mm ring torus: the convex outer half and the saddle-shaped inner half
  // (negative Gaussian curvature) in one patch.
  ModelDefinition def;
  def.patches = { torusBand(Frame(), 30, 8, -kPi, kPi, 1, "ring") };
  def.inside = [](const Vector3d& p) { return std::hypot(axialRadius(p) - 30, p.z()) <= 8; };
  return def;
}
} // namespace

void
detail::addBlendedParts(std::vector<CatalogEntry>& catalog)
{
  catalog.push_back({ "rounded_box",
                      "60 x 40 x 25 mm box rounded with r 5 mm: 26 tangent-continuous faces "
                      "(planes, quarter cylinders, sphere octants)",
                      roundedBox });
  catalog.push_back({ "pipe_elbow",
                      "90-degree tube elbow, 24 x 3 mm tube: cylinder-torus-cylinder joined "
                      "tangentially, inside and out",
                      pipeElbow });
  catalog.push_back({ "torus_ring",
                      "complete ring torus R 30 r 8 mm: one patch, convex outside and saddle "
                      "inside; must not be split",
                      torusRing });
}

} // namespace hps::generator
