// The catalogue's parts checked against their closed-form solids: the patches must be exactly
// the solid's boundary (every patch point on it with the normal pointing out, every boundary
// point on some patch, no surface covered twice), and their areas must add up (divergence
// theorem). The solid's inside() is written from the part's dimensions, independently of its
// patches, so an error in either shows.

#include <pcl_hierarchical_seg/generator/model_catalog.h>

#include <gtest/gtest.h>

#include <cmath>

namespace {
using namespace hps::generator;
using Eigen::Vector3d;

std::vector<std::string>
closedModelNames()
{
  std::vector<std::string> names;
  for (const CatalogEntry& e : modelCatalog())
    if (defineModel(e.name).closed())
      names.push_back(e.name);
  return names;
}

std::vector<std::string>
allModelNames()
{
  std::vector<std::string> names;
  for (const CatalogEntry& e : modelCatalog())
    names.push_back(e.name);
  return names;
}

Eigen::AlignedBox3d
localBounds(const ModelDefinition& def)
{
  Eigen::AlignedBox3d box;
  for (const SurfacePatch& p : def.patches)
    box.extend(patchBounds(p.geometry, Eigen::Isometry3d::Identity()));
  return box;
}

struct LocalSample
{
  SurfaceSample s;
  std::size_t patch;
};

/// `per_patch` area-uniform points on each patch, patch by patch.
std::vector<LocalSample>
samplePatches(const ModelDefinition& def, std::size_t per_patch, std::uint64_t seed)
{
  Random random(seed);
  std::vector<LocalSample> out;
  for (std::size_t k = 0; k < def.patches.size(); ++k)
    for (std::size_t i = 0; i < per_patch; ++i)
      out.push_back({ samplePatch(def.patches[k].geometry, random), k });
  return out;
}

class GeneratorClosedModel : public ::testing::TestWithParam<std::string>
{
};

TEST_P(GeneratorClosedModel, NormalsPointOutOfTheSolid)
{
  const ModelDefinition def = defineModel(GetParam());
  const double eps = 1e-8 * localBounds(def).diagonal().norm();
  for (const LocalSample& ls : samplePatches(def, 2000, 5)) {
    const SurfaceSample& s = ls.s;
    ASSERT_TRUE(def.inside(s.position - eps * s.normal))
        << def.patches[ls.patch].role << " at " << s.position.transpose();
    ASSERT_FALSE(def.inside(s.position + eps * s.normal))
        << def.patches[ls.patch].role << " at " << s.position.transpose();
  }
}

TEST_P(GeneratorClosedModel, EveryBoundaryPointOfTheSolidIsOnAPatch)
{
  // Short random segments that cross the solid's boundary, bisected down to the crossing:
  // the crossings sample the whole boundary (in proportion to its projected area), so a
  // missing face, an uncut hole or a band too short shows up as an uncovered crossing.
  const ModelDefinition def = defineModel(GetParam());
  const Eigen::AlignedBox3d box = localBounds(def);
  const double diag = box.diagonal().norm();
  const Vector3d lo = box.min().array() - 0.05 * diag, hi = box.max().array() + 0.05 * diag;
  Random random(17);
  std::size_t crossings = 0;
  std::vector<std::size_t> hits(def.patches.size(), 0);
  for (int attempt = 0; attempt < 2000000 && crossings < 4000; ++attempt) {
    Vector3d a(random.uniform(lo.x(), hi.x()), random.uniform(lo.y(), hi.y()),
               random.uniform(lo.z(), hi.z()));
    Vector3d d(random.normal(), random.normal(), random.normal());
    Vector3d b = a + 0.03 * diag * d.normalized();
    const bool inside_a = def.inside(a);
    if (inside_a == def.inside(b))
      continue;
    for (int i = 0; i < 80; ++i) {
      const Vector3d mid = 0.5 * (a + b);
      (def.inside(mid) == inside_a ? a : b) = mid;
    }
    const Vector3d crossing = 0.5 * (a + b);
    bool covered = false;
    for (std::size_t k = 0; k < def.patches.size(); ++k)
      if (patchContains(def.patches[k].geometry, crossing, 1e-7 * diag)) {
        covered = true;
        ++hits[k];
      }
    ASSERT_TRUE(covered) << "boundary point " << crossing.transpose() << " is on no patch";
    ++crossings;
  }
  EXPECT_EQ(crossings, 4000u);
  for (std::size_t k = 0; k < def.patches.size(); ++k)
    EXPECT_GT(hits[k], 0u) << def.patches[k].role << " is never crossed";
}

TEST_P(GeneratorClosedModel, PatchesDoNotOverlap)
{
  const ModelDefinition def = defineModel(GetParam());
  const double tol = 1e-9 * localBounds(def).diagonal().norm();
  for (const LocalSample& ls : samplePatches(def, 500, 23))
    for (std::size_t k = 0; k < def.patches.size(); ++k) {
      if (k != ls.patch) {
        ASSERT_FALSE(patchContains(def.patches[k].geometry, ls.s.position, tol))
            << def.patches[ls.patch].role << " overlaps " << def.patches[k].role;
      }
    }
}

TEST_P(GeneratorClosedModel, AreasAndNormalsSatisfyTheDivergenceTheorem)
{
  // For a closed surface, the integral of n dA is 0 and the integral of (p - c) . n dA / 3 is
  // the volume, for any c. Estimated from each patch's samples and its exact area, against
  // the volume of the solid by Monte Carlo in its bounds: checks the area formulas, the
  // sampling density and the closure together.
  const ModelDefinition def = defineModel(GetParam());
  const Eigen::AlignedBox3d box = localBounds(def);
  const Vector3d c = box.center();
  // Per patch: the mean and the variance of n and of (p - c) . n / 3, so that the tolerances
  // are the estimates' own standard errors rather than guesses. About a million samples,
  // split by area (thin walls and tori need many: their flux terms cancel).
  double total_area = 0;
  for (const SurfacePatch& p : def.patches)
    total_area += patchArea(p.geometry);
  Vector3d total_flux = Vector3d::Zero(), flux_var = Vector3d::Zero();
  double flux_volume = 0, volume_var = 0;
  Random sampler(29);
  for (const SurfacePatch& patch : def.patches) {
    const double area = patchArea(patch.geometry);
    const auto m = static_cast<std::size_t>(std::max(5000.0, 1e6 * area / total_area));
    Vector3d sn = Vector3d::Zero(), sn2 = Vector3d::Zero();
    double sv = 0, sv2 = 0;
    for (std::size_t i = 0; i < m; ++i) {
      const SurfaceSample s = samplePatch(patch.geometry, sampler);
      const double v = (s.position - c).dot(s.normal) / 3;
      sn += s.normal;
      sn2 += s.normal.cwiseAbs2();
      sv += v;
      sv2 += v * v;
    }
    const double dm = double(m);
    total_flux += area * sn / dm;
    flux_var += area * area * (sn2 / dm - (sn / dm).cwiseAbs2()).cwiseMax(0.0) / dm;
    flux_volume += area * sv / dm;
    volume_var += area * area * std::max(0.0, sv2 / dm - (sv / dm) * (sv / dm)) / dm;
  }
  Random random(31);
  constexpr std::size_t kVolumeSamples = 2000000;
  std::size_t in = 0;
  for (std::size_t i = 0; i < kVolumeSamples; ++i)
    in += def.inside(Vector3d(random.uniform(box.min().x(), box.max().x()),
                              random.uniform(box.min().y(), box.max().y()),
                              random.uniform(box.min().z(), box.max().z())));
  const double f = double(in) / kVolumeSamples;
  const double mc_volume = box.volume() * f;
  const double mc_var = box.volume() * box.volume() * f * (1 - f) / kVolumeSamples;
  for (int axis = 0; axis < 3; ++axis)
    EXPECT_NEAR(total_flux(axis), 0, 5 * std::sqrt(flux_var(axis)) + 1e-9 * total_area);
  EXPECT_NEAR(flux_volume, mc_volume, 5 * std::sqrt(volume_var + mc_var));
  // The tolerance above must be small enough to mean something (a wrong area formula is off
  // by far more).
  EXPECT_LT(5 * std::sqrt(volume_var + mc_var), 0.05 * mc_volume);
}

TEST_P(GeneratorClosedModel, EveryPatchHoldsAtLeastThreePermilleOfTheArea)
{
  const ModelDefinition def = defineModel(GetParam());
  double total = 0;
  for (const SurfacePatch& p : def.patches)
    total += patchArea(p.geometry);
  for (const SurfacePatch& p : def.patches)
    EXPECT_GE(patchArea(p.geometry) / total, 0.003) << p.role;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, GeneratorClosedModel,
                         ::testing::ValuesIn(closedModelNames()),
                         [](const auto& info) { return info.param; });

class GeneratorAnyModel : public ::testing::TestWithParam<std::string>
{
};

TEST_P(GeneratorAnyModel, PlanarFacesHaveTheAreaTheyClaim)
{
  // Monte Carlo in the outer bounds: holes outside the outer shape or overlapping one another
  // would make the exact area (outer minus holes) wrong.
  const ModelDefinition def = defineModel(GetParam());
  Random random(41);
  for (const SurfacePatch& patch : def.patches) {
    const auto* face = std::get_if<PlanarFace>(&patch.geometry);
    if (!face)
      continue;
    const Eigen::Vector4d b = shapeBounds(face->region.outer);
    constexpr int kSamples = 200000;
    int in = 0;
    for (int i = 0; i < kSamples; ++i)
      in += face->region.contains(
          Eigen::Vector2d(random.uniform(b(0), b(2)), random.uniform(b(1), b(3))));
    const double rect = (b(2) - b(0)) * (b(3) - b(1));
    const double f = double(in) / kSamples;
    EXPECT_NEAR(rect * f, face->region.area(),
                5 * rect * std::sqrt(f * (1 - f) / kSamples) + 1e-9)
        << patch.role;
  }
}

TEST_P(GeneratorAnyModel, PoseIsFarFromAxisAligned)
{
  // No local axis within 18 degrees of a world axis.
  const ModelDefinition def = defineModel(GetParam());
  EXPECT_LE(def.pose.linear().cwiseAbs().maxCoeff(), 0.95);
  EXPECT_TRUE((def.pose.linear().transpose() * def.pose.linear()).isIdentity(1e-12));
  EXPECT_GT(def.pose.translation().norm(), 1.0);
}

TEST_P(GeneratorAnyModel, BoundsHoldEverySampleAndAreTight)
{
  // patchBounds is exact for planar faces and within 1e-4 relative for curved patches.
  const ModelDefinition def = defineModel(GetParam());
  Eigen::AlignedBox3d bounds, samples;
  for (const SurfacePatch& p : def.patches)
    bounds.extend(patchBounds(p.geometry, def.pose));
  const double diag = bounds.diagonal().norm();
  Random random(43);
  for (std::size_t k = 0; k < def.patches.size(); ++k)
    for (int i = 0; i < 20000; ++i) {
      const Vector3d p = def.pose * samplePatch(def.patches[k].geometry, random).position;
      EXPECT_LE(bounds.exteriorDistance(p), 1e-4 * diag) << def.patches[k].role;
      samples.extend(p);
    }
  EXPECT_GT(samples.diagonal().norm(), 0.99 * diag);
}

TEST_P(GeneratorAnyModel, PartSizeIsRealistic)
{
  const double diag = localBounds(defineModel(GetParam())).diagonal().norm();
  EXPECT_GT(diag, 20.0);
  EXPECT_LT(diag, 260.0);
}

INSTANTIATE_TEST_SUITE_P(Catalogue, GeneratorAnyModel, ::testing::ValuesIn(allModelNames()),
                         [](const auto& info) { return info.param; });

TEST(GeneratorCatalog, UnknownNameThrows)
{
  EXPECT_THROW(defineModel("cube"), std::invalid_argument);
}

TEST(GeneratorCatalog, PoseIsFixedPerModel)
{
  EXPECT_TRUE(modelPose("box").isApprox(modelPose("box"), 0));
  EXPECT_FALSE(modelPose("box").isApprox(modelPose("flange"), 1e-6));
}

} // namespace
