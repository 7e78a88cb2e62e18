// Tests of the parameters by name (io/config.h): the table covers every field, YAML and JSON
// round trips, the bundled config files, and every kind of bad key or value, whose message
// names the key, the line and the file.
#include <pcl_hierarchical_seg/io/config.h>

#include <gtest/gtest.h>

#include <limits>
#include <set>

#include "temp_dir.h"

namespace {

using hps::CutMethod;
using hps::FileError;
using hps::NormalWeighting;
using hps::SegmentationParameters;
using hps_test::TempDir;

/// A parameter set with every field away from its default.
SegmentationParameters
unusualParameters()
{
  SegmentationParameters p;
  p.k_graph = 7;
  p.k_normals = 33;
  p.k_normals_wide = 50;
  p.normal_spread_ratio = 0.45;
  p.normal_weighting = NormalWeighting::GaussianGlobal;
  p.splat_weights = !p.splat_weights;
  p.sharpen_normals = !p.sharpen_normals;
  p.primitive_normal_passes = 2;
  p.provisional_points = 12345;
  p.provisional_points_clean = 4321;
  p.primitives =
      hps::maskOf(hps::PrimitiveType::Plane) | hps::maskOf(hps::PrimitiveType::Torus);
  p.cost_floor = 3.3e-7;
  p.lazy_updates = !p.lazy_updates;
  p.sample_size = 17;
  p.normal_length = 0.1 + 0.2; // not a short decimal
  p.superpoint_radius = 1.5;
  p.superpoint_normal_step = 7;
  p.superpoint_size = 9;
  p.superpoint_planes = !p.superpoint_planes;
  p.cut = CutMethod::SkipViolatingMerges;
  p.epsilon = 0.0123456789012345;
  p.segment_count = 12;
  p.distance_factor = 2.5;
  p.distance_floor = 2e-4;
  p.inlier_fraction = 0.95;
  p.max_normal_angle = 12.5;
  p.normal_fraction = 0.75;
  p.spine_search = !p.spine_search;
  p.noise_level = 1e-3;
  p.merge_neighbours = !p.merge_neighbours;
  p.profile_splits = !p.profile_splits;
  p.refine_first_max_noise = 3e-5;
  p.segment_cost = 3;
  p.min_segment_points = 5;
  p.refine = !p.refine;
  p.refinement_rounds = 2;
  p.refinement_margin = 0.25;
  p.boundary_smoothing = 0.75;
  p.tangent_boundaries = !p.tangent_boundaries;
  p.geometric_polish = !p.geometric_polish;
  p.threads = 3;
  return p;
}

void
expectSame(const SegmentationParameters& a, const SegmentationParameters& b)
{
  EXPECT_EQ(hps::listParameters(a), hps::listParameters(b))
      << hps::parametersToYaml(a, false) << "---\n"
      << hps::parametersToYaml(b, false);
}

/// parseConfig(yaml) throws a FileError naming `source` with `problem` in the message.
void
expectConfigError(const std::string& yaml, const std::string& problem)
{
  try {
    hps::parseConfig(yaml, "test.yaml");
    ADD_FAILURE() << "no error for:\n" << yaml;
  } catch (const FileError& e) {
    EXPECT_EQ(e.file(), "test.yaml");
    EXPECT_NE(e.problem().find(problem), std::string::npos)
        << "message: '" << e.what() << "', expected '" << problem << "'";
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
}

TEST(ConfigTable, EveryFieldHasADistinctNameAndDescription)
{
  const auto& names = hps::parameterNames();
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
  for (const std::string& name : names)
    EXPECT_FALSE(hps::parameterDescription(name).empty()) << name;
  EXPECT_TRUE(hps::parameterDescription("nonsense").empty());
  // Every field is reached: moving each one away from its default changes the list in
  // exactly one place.
  const auto defaults = hps::listParameters(SegmentationParameters());
  const auto unusual = hps::listParameters(unusualParameters());
  ASSERT_EQ(defaults.size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(defaults[i].name, names[i]);
    EXPECT_NE(defaults[i], unusual[i]) << names[i] << " is not read from its field";
    SegmentationParameters one;
    hps::setParameter(one, names[i], unusual[i].value);
    const auto changed = hps::listParameters(one);
    for (std::size_t j = 0; j < names.size(); ++j)
      EXPECT_EQ(changed[j] == unusual[j], i == j || defaults[j] == unusual[j])
          << "setting " << names[i] << " changed " << names[j];
  }
}

TEST(ConfigTable, ValuesAndCoercions)
{
  SegmentationParameters p;
  hps::setParameter(p, "epsilon", std::int64_t{ 1 }); // a whole number for a number
  EXPECT_EQ(p.epsilon, 1.0);
  hps::setParameter(p, "primitives", std::string("cylinder"));
  EXPECT_EQ(p.primitives, hps::maskOf(hps::PrimitiveType::Cylinder));
  hps::setParameter(p, "primitives", std::string("all"));
  EXPECT_EQ(p.primitives, hps::kAllPrimitives);
  hps::setParameter(p, "cut", std::string("segment_count"));
  EXPECT_EQ(p.cut, CutMethod::SegmentCount);
  hps::setParameter(p, "normal_weighting", std::string("uniform"));
  EXPECT_EQ(p.normal_weighting, NormalWeighting::Uniform);
  hps::setParameter(p, "threads", std::int64_t{ -1 });
  EXPECT_EQ(p.threads, -1);

  auto expectBad = [](const std::string& name, const hps::ParameterValue& value,
                      const std::string& problem) {
    SegmentationParameters q;
    try {
      hps::setParameter(q, name, value);
      ADD_FAILURE() << name << " accepted a bad value";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << e.what();
    }
  };
  expectBad("k_grpah", std::int64_t{ 1 },
            "unknown parameter 'k_grpah' (did you mean 'k_graph'?)");
  expectBad("colour", std::int64_t{ 1 }, "unknown parameter 'colour'");
  expectBad("k_graph", std::int64_t{ -3 },
            "parameter 'k_graph' must be a whole number >= 0, got -3");
  expectBad("k_graph", 2.5, "'k_graph' must be a whole number");
  expectBad("k_graph", true, "'k_graph' must be a whole number");
  expectBad("threads", std::int64_t{ 1 } << 40, "'threads' must be a whole number");
  expectBad("epsilon", std::string("small"), "'epsilon' must be a number, got 'small'");
  expectBad("epsilon", std::numeric_limits<double>::infinity(), "finite");
  expectBad("refine", std::int64_t{ 1 }, "'refine' must be true or false, got 1");
  expectBad("cut", std::string("greedy"), "'cut' must be inlier_test, stop_at_first_violation");
  expectBad("normal_weighting", std::string("gauss"), "must be uniform, gaussian_per_point");
  expectBad("primitives", std::vector<std::string>{ "plane", "box" },
            "unknown primitive type 'box'");
  expectBad("primitives", std::vector<std::string>{}, "empty");
  expectBad("primitives", std::int64_t{ 3 }, "a list of primitive types");
}

TEST(ConfigTable, ValuesFromText)
{
  using V = hps::ParameterValue;
  EXPECT_EQ(hps::parameterValueFromText("true"), V(true));
  EXPECT_EQ(hps::parameterValueFromText("False"), V(false));
  EXPECT_EQ(hps::parameterValueFromText("12"), V(std::int64_t{ 12 }));
  EXPECT_EQ(hps::parameterValueFromText("-3"), V(std::int64_t{ -3 }));
  EXPECT_EQ(hps::parameterValueFromText("0.02"), V(0.02));
  EXPECT_EQ(hps::parameterValueFromText("1e-5"), V(1e-5));
  EXPECT_EQ(hps::parameterValueFromText("inlier_test"), V(std::string("inlier_test")));
  EXPECT_EQ(hps::parameterValueFromText("nan"), V(std::string("nan")));
  EXPECT_EQ(hps::parameterValueFromText("plane, cylinder"),
            V(std::vector<std::string>{ "plane", "cylinder" }));
  SegmentationParameters p;
  hps::setParameter(p, "primitives", hps::parameterValueFromText("plane,sphere"));
  EXPECT_EQ(p.primitives,
            hps::maskOf(hps::PrimitiveType::Plane) | hps::maskOf(hps::PrimitiveType::Sphere));
  EXPECT_THROW(hps::setParameter(p, "primitives", hps::parameterValueFromText("plane,,cone")),
               std::invalid_argument);
}

TEST(ConfigNames, EnumsAndPrimitives)
{
  for (CutMethod m : { CutMethod::InlierTest, CutMethod::StopAtFirstViolation,
                       CutMethod::SkipViolatingMerges, CutMethod::SegmentCount })
    EXPECT_EQ(hps::cutMethodFromString(hps::toString(m)), m);
  EXPECT_FALSE(hps::cutMethodFromString("Inlier_Test"));
  for (NormalWeighting w : { NormalWeighting::Uniform, NormalWeighting::GaussianPerPoint,
                             NormalWeighting::GaussianGlobal })
    EXPECT_EQ(hps::normalWeightingFromString(hps::toString(w)), w);
  EXPECT_FALSE(hps::normalWeightingFromString(""));
  for (unsigned mask = 1; mask <= hps::kAllPrimitives; ++mask)
    EXPECT_EQ(
        hps::primitiveMaskFromNames(hps::primitiveNames(static_cast<hps::PrimitiveMask>(mask))),
        mask);
  EXPECT_EQ(hps::primitiveNames(hps::kAllPrimitives),
            (std::vector<std::string>{ "plane", "sphere", "cylinder", "cone", "torus" }));
}

TEST(ConfigYaml, RoundTrips)
{
  for (const SegmentationParameters& p : { SegmentationParameters(), unusualParameters() }) {
    expectSame(hps::parseConfig(hps::parametersToYaml(p), "a.yaml"), p);
    expectSame(hps::parseConfig(hps::parametersToYaml(p, false), "b.yaml"), p);
  }
  TempDir dir;
  hps::writeConfigFile(dir.file("out.yaml"), unusualParameters());
  expectSame(hps::readConfigFile(dir.file("out.yaml")), unusualParameters());
  EXPECT_EQ(dir.entries(), std::vector<std::string>{ "out.yaml" });
}

TEST(ConfigYaml, PartialFilesKeepTheBase)
{
  const SegmentationParameters base = unusualParameters();
  const SegmentationParameters p = hps::parseConfig(
      "# only two\nk_graph: 12\ncut: stop_at_first_violation\n", "x.yaml", base);
  EXPECT_EQ(p.k_graph, 12u);
  EXPECT_EQ(p.cut, CutMethod::StopAtFirstViolation);
  EXPECT_EQ(p.k_normals, base.k_normals);
  EXPECT_EQ(p.epsilon, base.epsilon);
  expectSame(hps::parseConfig("", "empty.yaml", base), base);
  expectSame(hps::parseConfig("# nothing but comments\n", "c.yaml"), SegmentationParameters());
}

TEST(ConfigYaml, Syntax)
{
  const SegmentationParameters p = hps::parseConfig(
      "primitives:\n  - plane\n  - cone\nepsilon: .5\nrefine: False\nsample_size: +3\n"
      "cost_floor: 1E-3\r\nnoise_level: 2  # a comment\n",
      "s.yaml");
  EXPECT_EQ(p.primitives,
            hps::maskOf(hps::PrimitiveType::Plane) | hps::maskOf(hps::PrimitiveType::Cone));
  EXPECT_EQ(p.epsilon, 0.5);
  EXPECT_FALSE(p.refine);
  EXPECT_EQ(p.sample_size, 3u);
  EXPECT_EQ(p.cost_floor, 1e-3);
  EXPECT_EQ(p.noise_level, 2.0);
  const SegmentationParameters flow = hps::parseConfig(
      "{k_graph: 8, primitives: [sphere], cut: 'skip_violating_merges'}", "f.yaml");
  EXPECT_EQ(flow.k_graph, 8u);
  EXPECT_EQ(flow.primitives, hps::maskOf(hps::PrimitiveType::Sphere));
  EXPECT_EQ(flow.cut, CutMethod::SkipViolatingMerges);
}

TEST(ConfigYaml, Errors)
{
  expectConfigError("k_graph: 10\nk_grpah: 3\n",
                    "line 2: unknown parameter 'k_grpah' (did you mean 'k_graph'?)");
  expectConfigError("k_graph: ten\n",
                    "line 1: parameter 'k_graph' must be a whole number >= 0, got 'ten'");
  expectConfigError("k_graph: \"10\"\n", "must be a whole number");
  expectConfigError("epsilon: 1e-2x\n", "'epsilon' must be a number");
  expectConfigError("epsilon: .nan\n", "'epsilon' must be a number");
  expectConfigError("refine: yes\n", "'refine' must be true or false, got 'yes'");
  expectConfigError("cut: fast\n", "'cut' must be inlier_test");
  expectConfigError("primitives: [plane, cube]\n", "unknown primitive type 'cube'");
  expectConfigError("primitives: []\n", "empty");
  expectConfigError("primitives: [[plane]]\n", "must be a list of names");
  expectConfigError("epsilon:\n", "line 1: parameter 'epsilon' has no value");
  expectConfigError("epsilon: {a: 1}\n", "must be a value, not a map");
  expectConfigError("k_graph: 1\n\nk_graph: 2\n", "line 3: parameter 'k_graph' is given twice");
  expectConfigError("- k_graph\n- 3\n", "must be a map");
  expectConfigError("just words\n", "must be a map");
  expectConfigError("k_graph: [1\n", "not valid YAML");
  expectConfigError("k_graph: 0\n", "k_graph must be >= 1");
  expectConfigError("cut: segment_count\n", "segment_count must be >= 1");
  expectConfigError("inlier_fraction: 2\n", "inlier_fraction");
}

TEST(ConfigYaml, Files)
{
  TempDir dir;
  try {
    hps::readConfigFile(dir.file("missing.yaml"));
    ADD_FAILURE() << "read a missing file";
  } catch (const FileError& e) {
    EXPECT_EQ(e.file(), dir.file("missing.yaml"));
    EXPECT_EQ(e.problem(), "no such file");
  }
  EXPECT_THROW(hps::readConfigFile(dir.path().string()), FileError);
  const std::string bad = dir.write("bad.yaml", "k_normals: 40\nsmoothing: 3\n");
  try {
    hps::readConfigFile(bad);
    ADD_FAILURE() << "read a bad file";
  } catch (const FileError& e) {
    EXPECT_EQ(std::string(e.what()), bad + ": line 2: unknown parameter 'smoothing'");
  }
  EXPECT_THROW(hps::writeConfigFile(dir.file("no/dir/x.yaml"), SegmentationParameters()),
               FileError);
}

TEST(ConfigYaml, BundledFiles)
{
  const std::string dir = std::string(HPS_SOURCE_DIR) + "/config/";
  const SegmentationParameters clean = hps::readConfigFile(dir + "default.yaml");
  expectSame(clean, SegmentationParameters());
  EXPECT_EQ(clean.k_graph, 10u);
  EXPECT_EQ(clean.k_normals, 20u);
  SegmentationParameters noisy_expected;
  noisy_expected.k_normals = 40;
  expectSame(hps::readConfigFile(dir + "noisy.yaml"), noisy_expected);
  SegmentationParameters depth_expected;
  depth_expected.noise_level = 0.001;
  expectSame(hps::readConfigFile(dir + "depth_camera.yaml"), depth_expected);
  // Every parameter is spelt out in the default file, so it documents them all.
  const std::string text = hps_test::readBytes(dir + "default.yaml");
  for (const std::string& name : hps::parameterNames())
    EXPECT_NE(text.find("\n" + name + ":"), std::string::npos) << name;
}

TEST(ConfigJson, RoundTripsAndErrors)
{
  for (const SegmentationParameters& p : { SegmentationParameters(), unusualParameters() })
    expectSame(hps::parametersFromJson(hps::parametersToJson(p), "p.json"), p);
  const std::string compact = hps::parametersToJson(SegmentationParameters(), -1);
  EXPECT_EQ(compact.find('\n'), std::string::npos);
  EXPECT_EQ(compact.rfind("{\"k_graph\":10,\"k_normals\":20,", 0), 0u) << compact;
  EXPECT_EQ(hps::parametersFromJson("{\"k_graph\": 4}", "j.json").k_graph, 4u);
  for (const auto& [json, problem] : std::vector<std::pair<std::string, std::string>>{
           { "{\"k_graph\": -1}", "k_graph" },
           { "{\"kgraph\": 1}", "unknown parameter 'kgraph'" },
           { "[1, 2]", "must be a JSON object" },
           { "{\"epsilon\": null}", "epsilon" },
           { "{\"primitives\": [1]}", "list of names" },
           { "{", "not valid JSON" },
       }) {
    try {
      hps::parametersFromJson(json, "j.json");
      ADD_FAILURE() << "accepted " << json;
    } catch (const FileError& e) {
      EXPECT_EQ(e.file(), "j.json");
      EXPECT_NE(e.problem().find(problem), std::string::npos) << e.what();
    }
  }
}

} // namespace
