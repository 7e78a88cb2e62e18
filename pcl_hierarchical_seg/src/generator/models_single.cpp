// Single-primitive patches (open surfaces, no solid): one primitive each, for fit tests and
// for checking that a segmentation leaves an unbroken primitive in one piece.

#include <pcl_hierarchical_seg/generator/model_catalog.h>
#include <pcl_hierarchical_seg/generator/part_builder.h>

namespace hps::generator {

namespace {
ModelDefinition
singlePlane()
{
  ModelDefinition def;
  def.patches = { planarFace(Frame(), Region2d{ rectangle(-50, -30, 50, 30), {} },
                             "rectangle 100 x 60 mm") };
  return def;
}

ModelDefinition
singleSphere()
{
  ModelDefinition def;
  def.patches = { sphereZone(Frame(), 25, -12.5, 25, 1, "cap beyond a hemisphere, R 25 mm") };
  return def;
}

ModelDefinition
singleCylinder()
{
  CylinderBand band;
  band.radius = 20;
  band.z_min = -25;
  band.z_max = 25;
  band.angle_start = degrees(-120);
  band.angle_span = degrees(240);
  ModelDefinition def;
  def.patches = { SurfacePatch{ band, "240-degree band, r 20 mm, 50 mm long" } };
  return def;
}

ModelDefinition
singleCone()
{
  ModelDefinition def;
  def.patches = { coneBand(Frame(), 10, 5, 40, 20, 1,
                           "frustum, radius 5 to 20 mm, half-angle 26.6 degrees") };
  return def;
}

ModelDefinition
singleTorus()
{
  TorusBand band;
  band.major_radius = 30;
  band.minor_radius = 10;
  band.tube_start = -0.7 * kPi; // past the top and bottom into the saddle-shaped inner half
  band.tube_end = 0.7 * kPi;
  band.angle_span = 1.5 * kPi;
  ModelDefinition def;
  def.patches = { SurfacePatch{
      band, "270-degree band, R 30 r 10 mm, outer and part of the inner half" } };
  return def;
}
} // namespace

void
detail::addSinglePrimitives(std::vector<CatalogEntry>& catalog)
{
  catalog.push_back({ "single_plane", "one planar rectangle 100 x 60 mm (open)", singlePlane });
  catalog.push_back({ "single_sphere",
                      "one sphere cap R 25 mm, larger than a hemisphere (open)",
                      singleSphere });
  catalog.push_back(
      { "single_cylinder", "one 240-degree cylinder band r 20 mm (open)", singleCylinder });
  catalog.push_back(
      { "single_cone", "one cone frustum band, half-angle 26.6 degrees (open)", singleCone });
  catalog.push_back({ "single_torus",
                      "one 270-degree torus band R 30 r 10 mm with saddle part (open)",
                      singleTorus });
}

} // namespace hps::generator
