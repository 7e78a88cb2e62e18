#include <pcl_hierarchical_seg/generator/model_catalog.h>
#include <pcl_hierarchical_seg/generator/random.h>

#include <stdexcept>

namespace hps::generator {

namespace {
/// FNV-1a: a stable hash of the name (std::hash is not specified across libraries).
std::uint64_t
hashName(const std::string& name)
{
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : name) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::vector<CatalogEntry>
buildCatalog()
{
  std::vector<CatalogEntry> catalog;
  detail::addPrismaticParts(catalog);
  detail::addTurnedParts(catalog);
  detail::addBlendedParts(catalog);
  detail::addSinglePrimitives(catalog);
  return catalog;
}
} // namespace

const std::vector<CatalogEntry>&
modelCatalog()
{
  static const std::vector<CatalogEntry> catalog = buildCatalog();
  return catalog;
}

Eigen::Isometry3d
modelPose(const std::string& name)
{
  Random random(mixSeed(hashName(name), 0));
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  // Redraw until no local axis is within acos(0.95) = 18 degrees of a world axis: a part
  // whose face normals nearly line up with x, y or z would make voxel grids, axis-aligned
  // boxes and the like look better than they are.
  do {
    const double a = degrees(random.uniform(20, 70));
    const double b = degrees(random.uniform(20, 70));
    const double c = degrees(random.uniform(20, 70));
    pose.linear() = (Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(b, Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(c, Eigen::Vector3d::UnitX()))
                        .toRotationMatrix();
  } while (pose.linear().cwiseAbs().maxCoeff() > 0.95);
  const double x = random.uniform(-100, 100);
  const double y = random.uniform(-100, 100);
  const double z = random.uniform(-100, 100);
  pose.translation() = Eigen::Vector3d(x, y, z);
  return pose;
}

ModelDefinition
defineModel(const std::string& name)
{
  for (const CatalogEntry& entry : modelCatalog()) {
    if (entry.name != name)
      continue;
    ModelDefinition def = entry.build();
    def.name = entry.name;
    def.description = entry.description;
    def.pose = modelPose(entry.name);
    for (const SurfacePatch& patch : def.patches)
      validatePatch(patch.geometry);
    return def;
  }
  throw std::invalid_argument("unknown model '" + name +
                              "' (hps_generate --list shows the models)");
}

} // namespace hps::generator
