// Tests of generateModel: exactness of the ground truth (points on their primitives, normals,
// curvatures), counts, determinism, noise, outliers, uneven density and misuse.

#include <pcl_hierarchical_seg/generator/generator.h>
#include <pcl_hierarchical_seg/generator/model_catalog.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace {
using namespace hps::generator;
using Eigen::Vector3d;

std::vector<std::string>
allModelNames()
{
  std::vector<std::string> names;
  for (const ModelInfo& m : listModels())
    names.push_back(m.name);
  return names;
}

GeneratorOptions
withPoints(std::size_t n, std::uint64_t seed = 1)
{
  GeneratorOptions o;
  o.points = n;
  o.seed = seed;
  return o;
}

bool
sameCloud(const GeneratedModel& a, const GeneratedModel& b)
{
  // Bitwise: == on doubles, and NaN normals compared as NaN on both sides.
  if (a.labels != b.labels || a.types != b.types || a.points.size() != b.points.size())
    return false;
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    if (a.points.positions[i] != b.points.positions[i])
      return false;
    const Vector3d &na = a.points.normals[i], &nb = b.points.normals[i];
    if (!(na == nb) && !(na.hasNaN() && nb.hasNaN()))
      return false;
  }
  return true;
}

class GeneratorEveryModel : public ::testing::TestWithParam<std::string>
{
};

TEST_P(GeneratorEveryModel, PointsLieOnTheirPrimitivesWithTrueNormals)
{
  const GeneratedModel m = generateModel(GetParam(), withPoints(20000));
  ASSERT_EQ(m.points.size(), 20000u);
  ASSERT_GT(m.bbox_diagonal, 0);
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    const Patch& patch = m.patches.at(m.labels[i]);
    const Vector3d& p = m.points.positions[i];
    const Vector3d& n = m.points.normals[i];
    ASSERT_LT(hps::distance(patch.primitive, p), 1e-9 * m.bbox_diagonal)
        << patch.role << " point " << i;
    ASSERT_NEAR(n.norm(), 1.0, 1e-12);
    // The solid's outward normal is normalAt(primitive) times the patch's orientation.
    const double agreement = n.dot(hps::normalAt(patch.primitive, p)) * patch.orientation;
    ASSERT_GT(agreement, 1 - 1e-9) << patch.role << " point " << i;
    ASSERT_EQ(m.types[i], static_cast<std::uint8_t>(patch.type));
  }
}

TEST_P(GeneratorEveryModel, LabelsAreContiguousAndEveryPatchIsSampled)
{
  const GeneratedModel m = generateModel(GetParam(), withPoints(20000));
  std::vector<std::size_t> counts(m.patches.size());
  for (std::uint32_t label : m.labels) {
    ASSERT_LT(label, m.patches.size());
    ++counts[label];
  }
  for (std::size_t k = 0; k < m.patches.size(); ++k) {
    EXPECT_EQ(m.patches[k].label, k);
    EXPECT_EQ(m.patches[k].type, hps::typeOf(m.patches[k].primitive));
    EXPECT_EQ(m.patches[k].n_points, counts[k]) << m.patches[k].role;
    // Every patch keeps at least ~0.3 % of the points, so that its ground truth means
    // something.
    EXPECT_GE(counts[k], 60u) << m.patches[k].role;
    EXPECT_FALSE(m.patches[k].role.empty());
  }
}

TEST_P(GeneratorEveryModel, PointsAreSplitInProportionToArea)
{
  // Largest remainder: within one point of N * area / total area.
  const std::size_t n = 12345;
  const GeneratedModel m = generateModel(GetParam(), withPoints(n));
  double total = 0;
  for (const Patch& p : m.patches)
    total += p.area;
  for (const Patch& p : m.patches)
    EXPECT_NEAR(double(p.n_points), n * p.area / total, 1.0) << p.role;
}

TEST_P(GeneratorEveryModel, CurvaturesMatchTheBendingOfNeighbouringPoints)
{
  // For two nearby points p, q of one patch, -2 n_p . (q - p) / |q - p|^2 is the curvature of
  // the surface along the chord (exact on circles), which lies between the principal
  // curvatures. This checks the values and the sign convention (positive where the surface
  // bends away from the outward normal) without any fitting.
  const GeneratedModel m = generateModel(GetParam(), withPoints(20000));
  std::vector<std::vector<std::size_t>> by_patch(m.patches.size());
  for (std::size_t i = 0; i < m.points.size(); ++i)
    by_patch[m.labels[i]].push_back(i);
  std::size_t checked = 0;
  for (const auto& members : by_patch) {
    for (std::size_t a = 0; a < std::min<std::size_t>(members.size(), 60); ++a) {
      const std::size_t i = members[a];
      const Vector3d& p = m.points.positions[i];
      const Vector3d& n = m.points.normals[i];
      const Eigen::Vector2d k = m.points.curvatures[i];
      ASSERT_LE(k(0), k(1));
      const double kmax = std::max(std::abs(k(0)), std::abs(k(1)));
      // Short chords (an eighth of the smallest radius of curvature, at most 2 % of the part).
      const double reach = std::min(0.02 * m.bbox_diagonal, kmax > 0 ? 0.125 / kmax : 1e300);
      for (std::size_t j : members) {
        const Vector3d d = m.points.positions[j] - p;
        const double len2 = d.squaredNorm();
        if (j == i || len2 > reach * reach || len2 < 0.0025 * reach * reach)
          continue;
        const double kappa = -2 * n.dot(d) / len2;
        // 5 % for the chord's departure from a normal section, plus rounding of n . d.
        const double slack = 0.05 * kmax + 1e-10 * m.bbox_diagonal / len2;
        ASSERT_GE(kappa, k(0) - slack);
        ASSERT_LE(kappa, k(1) + slack);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 100u);
}

TEST_P(GeneratorEveryModel, SameSeedSameCloudOtherSeedOtherCloud)
{
  GeneratorOptions o = withPoints(3000, 7);
  o.noise = 0.002;
  o.outliers = 0.05;
  o.uneven_density = 0.5;
  const GeneratedModel a = generateModel(GetParam(), o);
  const GeneratedModel b = generateModel(GetParam(), o);
  EXPECT_TRUE(sameCloud(a, b));
  o.seed = 8;
  const GeneratedModel c = generateModel(GetParam(), o);
  EXPECT_FALSE(sameCloud(a, c));
}

TEST_P(GeneratorEveryModel, UnevenDensityKeepsTheCountAndTheSurface)
{
  GeneratorOptions o = withPoints(5000);
  o.uneven_density = 1;
  const GeneratedModel m = generateModel(GetParam(), o);
  ASSERT_EQ(m.points.size(), 5000u);
  std::size_t sum = 0;
  for (const Patch& p : m.patches)
    sum += p.n_points;
  EXPECT_EQ(sum, 5000u);
  for (std::size_t i = 0; i < m.points.size(); ++i)
    ASSERT_LT(hps::distance(m.patches[m.labels[i]].primitive, m.points.positions[i]),
              1e-9 * m.bbox_diagonal);
}

INSTANTIATE_TEST_SUITE_P(Catalogue, GeneratorEveryModel, ::testing::ValuesIn(allModelNames()),
                         [](const auto& info) { return info.param; });

TEST(Generator, ListsAtLeastTheDocumentedModels)
{
  const std::vector<ModelInfo> models = listModels();
  std::set<std::string> names;
  for (const ModelInfo& m : models) {
    EXPECT_TRUE(names.insert(m.name).second) << "duplicate " << m.name;
    EXPECT_FALSE(m.description.empty());
    EXPECT_EQ(m.name.find(' '), std::string::npos);
    EXPECT_GE(m.n_patches, 1u);
  }
  for (const char* required :
       { "box",         "plate_holes",  "stepped_shaft", "flange",          "countersunk_plate",
         "knob",        "capsule_pin",  "pipe_elbow",    "rounded_box",     "nozzle",
         "torus_ring",  "l_bracket",    "v_block",       "hex_nut",         "ball_stud",
         "cup_socket",  "single_plane", "single_sphere", "single_cylinder", "single_cone",
         "single_torus" })
    EXPECT_EQ(names.count(required), 1u) << required;
  std::size_t closed = 0;
  for (const ModelInfo& m : models)
    closed += m.closed;
  EXPECT_GE(closed, 10u);
}

TEST(Generator, CoversAllFivePrimitiveTypesWithBothOrientations)
{
  std::set<std::pair<int, int>> seen; // (type, orientation)
  for (const ModelInfo& info : listModels())
    for (const Patch& p : generateModel(info.name, withPoints(200)).patches)
      seen.insert({ static_cast<int>(p.type), p.orientation });
  for (int t = 0; t < 5; ++t)
    EXPECT_EQ(seen.count({ t, 1 }), 1u) << "type " << t << " convex";
  for (int t = 1; t < 5; ++t) // planes have no inward orientation
    EXPECT_EQ(seen.count({ t, -1 }), 1u) << "type " << t << " concave";
}

TEST(Generator, NoiseIsIsotropicGaussianOfTheRequestedSigma)
{
  // Noise is drawn from its own stream, so the noisy cloud is the clean one plus noise.
  GeneratorOptions o = withPoints(20000, 3);
  const GeneratedModel clean = generateModel("flange", o);
  o.noise = 0.004;
  const GeneratedModel noisy = generateModel("flange", o);
  ASSERT_EQ(clean.labels, noisy.labels);
  ASSERT_DOUBLE_EQ(clean.bbox_diagonal, noisy.bbox_diagonal);
  const double sigma = o.noise * clean.bbox_diagonal;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < clean.points.size(); ++i) {
    const Vector3d d = noisy.points.positions[i] - clean.points.positions[i];
    sum += d;
    sum2 += d.cwiseAbs2();
    ASSERT_EQ(clean.points.normals[i], noisy.points.normals[i]); // true normals are kept
  }
  const double n = double(clean.points.size());
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(sum(axis) / n, 0, 4 * sigma / std::sqrt(n));
    EXPECT_NEAR(std::sqrt(sum2(axis) / n), sigma, 0.03 * sigma);
  }
}

TEST(Generator, OutliersAreCountedLabelledAndInsideTheEnlargedBox)
{
  GeneratorOptions o = withPoints(10000);
  o.outliers = 0.0375;
  const GeneratedModel m = generateModel("l_bracket", o);
  EXPECT_EQ(m.n_outliers, 375u);
  ASSERT_EQ(m.points.size(), 10375u);
  Eigen::AlignedBox3d surface_box, outlier_box;
  std::size_t outliers = 0;
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    if (m.labels[i] == kOutlierLabel) {
      ++outliers;
      EXPECT_EQ(m.types[i], kOutlierType);
      EXPECT_TRUE(m.points.normals[i].hasNaN());
      EXPECT_TRUE(m.points.curvatures[i].hasNaN());
      outlier_box.extend(m.points.positions[i]);
    } else {
      EXPECT_LT(m.types[i], 5);
      surface_box.extend(m.points.positions[i]);
    }
  }
  EXPECT_EQ(outliers, 375u);
  // The model's exact box holds the surface points, and with its 2.5 % margin the outliers,
  // which fill it.
  const ModelDefinition def = defineModel("l_bracket");
  Eigen::AlignedBox3d exact;
  for (const SurfacePatch& p : def.patches)
    exact.extend(patchBounds(p.geometry, def.pose));
  EXPECT_NEAR(exact.diagonal().norm(), m.bbox_diagonal, 1e-9 * m.bbox_diagonal);
  const double tol = 1e-9 * m.bbox_diagonal, margin = 0.025 * m.bbox_diagonal;
  EXPECT_TRUE((surface_box.min().array() >= exact.min().array() - tol).all());
  EXPECT_TRUE((surface_box.max().array() <= exact.max().array() + tol).all());
  EXPECT_GT(surface_box.diagonal().norm(), 0.97 * m.bbox_diagonal);
  EXPECT_TRUE((outlier_box.min().array() >= exact.min().array() - margin - tol).all());
  EXPECT_TRUE((outlier_box.max().array() <= exact.max().array() + margin + tol).all());
  EXPECT_TRUE((outlier_box.min().array() < exact.min().array()).all());
  EXPECT_TRUE((outlier_box.max().array() > exact.max().array()).all());
  // Shuffled: outliers are spread over the whole index range, not appended.
  std::size_t in_first_half = 0;
  for (std::size_t i = 0; i < m.points.size() / 2; ++i)
    in_first_half += m.labels[i] == kOutlierLabel;
  EXPECT_GT(in_first_half, 120u);
  EXPECT_LT(in_first_half, 255u);
}

TEST(Generator, OutliersDoNotMoveTheSurfacePoints)
{
  GeneratorOptions o = withPoints(4000, 11);
  const GeneratedModel clean = generateModel("knob", o);
  o.outliers = 0.1;
  const GeneratedModel with = generateModel("knob", o);
  std::multiset<std::tuple<double, double, double>> a, b;
  for (const Vector3d& p : clean.points.positions)
    a.insert({ p.x(), p.y(), p.z() });
  for (std::size_t i = 0; i < with.points.size(); ++i)
    if (with.labels[i] != kOutlierLabel)
      b.insert({ with.points.positions[i].x(), with.points.positions[i].y(),
                 with.points.positions[i].z() });
  EXPECT_EQ(a, b);
}

TEST(Generator, UnevenDensityVariesAboutTenfoldAtFullStrength)
{
  // On a single plane, compare the densest and sparsest tenth of a grid of cells.
  GeneratorOptions o = withPoints(200000);
  o.uneven_density = 1;
  const GeneratedModel m = generateModel("single_plane", o);
  const ModelDefinition def = defineModel("single_plane");
  constexpr int kCells = 10; // 10 x 6 cells of 10 mm on the 100 x 60 mm rectangle
  std::vector<int> counts(kCells * 6, 0);
  for (const Vector3d& p : m.points.positions) {
    const Vector3d q = def.pose.inverse() * p;
    const int cx = std::clamp(int((q.x() + 50) / 10), 0, kCells - 1);
    const int cy = std::clamp(int((q.y() + 30) / 10), 0, 5);
    ++counts[cy * kCells + cx];
  }
  std::sort(counts.begin(), counts.end());
  const double ratio = double(counts.back()) / counts.front();
  EXPECT_GT(ratio, 4.0);
  EXPECT_LT(ratio, 12.0);
  // And 0 is exactly uniform: the same cells agree within Poisson noise.
  o.uneven_density = 0;
  const GeneratedModel u = generateModel("single_plane", o);
  std::vector<int> flat(kCells * 6, 0);
  for (const Vector3d& p : u.points.positions) {
    const Vector3d q = def.pose.inverse() * p;
    ++flat[std::clamp(int((q.y() + 30) / 10), 0, 5) * kCells +
           std::clamp(int((q.x() + 50) / 10), 0, kCells - 1)];
  }
  const double expected = 200000.0 / flat.size();
  for (int c : flat)
    EXPECT_NEAR(c, expected, 5 * std::sqrt(expected));
}

TEST(Generator, TinyCloudsAreValid)
{
  const GeneratedModel one = generateModel("rounded_box", withPoints(1));
  EXPECT_EQ(one.points.size(), 1u);
  std::size_t sum = 0;
  for (const Patch& p : one.patches)
    sum += p.n_points;
  EXPECT_EQ(sum, 1u);
}

TEST(Generator, RejectsUnknownModelsAndBadOptions)
{
  EXPECT_THROW(generateModel("no_such_model"), std::invalid_argument);
  EXPECT_THROW(generateModel(""), std::invalid_argument);
  GeneratorOptions o;
  o.points = 0;
  EXPECT_THROW(generateModel("box", o), std::invalid_argument);
  o = GeneratorOptions();
  o.noise = -0.01;
  EXPECT_THROW(generateModel("box", o), std::invalid_argument);
  o.noise = std::nan("");
  EXPECT_THROW(generateModel("box", o), std::invalid_argument);
  o = GeneratorOptions();
  o.outliers = -1;
  EXPECT_THROW(generateModel("box", o), std::invalid_argument);
  o = GeneratorOptions();
  o.uneven_density = 1.5;
  EXPECT_THROW(generateModel("box", o), std::invalid_argument);
  o = GeneratorOptions();
  o.uneven_density = std::numeric_limits<double>::infinity();
  EXPECT_THROW(validateOptions(o), std::invalid_argument);
  try {
    o = GeneratorOptions();
    o.noise = -1;
    validateOptions(o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("noise"), std::string::npos);
  }
}

} // namespace
