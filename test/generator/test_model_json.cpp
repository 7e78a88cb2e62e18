// The ground-truth JSON: round trips for every model, PCL coefficient layouts, and clear
// errors for damaged documents.

#include <pcl_hierarchical_seg/generator/model_json.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {
using namespace hps::generator;
using Eigen::Vector3d;

GeneratedModel
sampleModel(const std::string& name)
{
  GeneratorOptions o;
  o.points = 2000;
  o.noise = 0.001;
  o.outliers = 0.02;
  o.uneven_density = 0.3;
  o.seed = 12345678901234567ull; // beyond 2^53: must survive as an integer
  return generateModel(name, o);
}

class GeneratorJsonRoundTrip : public ::testing::TestWithParam<std::string>
{
};

TEST_P(GeneratorJsonRoundTrip, EveryFieldComesBackExactly)
{
  const GeneratedModel m = sampleModel(GetParam());
  const GeneratedModel r = patchesFromJson(patchesToJson(m));
  EXPECT_EQ(r.name, m.name);
  EXPECT_EQ(r.description, m.description);
  EXPECT_EQ(r.closed, m.closed);
  EXPECT_EQ(r.options.points, m.options.points);
  EXPECT_EQ(r.options.noise, m.options.noise);
  EXPECT_EQ(r.options.outliers, m.options.outliers);
  EXPECT_EQ(r.options.uneven_density, m.options.uneven_density);
  EXPECT_EQ(r.options.seed, m.options.seed);
  EXPECT_EQ(r.bbox_diagonal, m.bbox_diagonal);
  EXPECT_EQ(r.n_outliers, m.n_outliers);
  EXPECT_TRUE(r.points.positions.empty());
  ASSERT_EQ(r.patches.size(), m.patches.size());
  for (std::size_t k = 0; k < m.patches.size(); ++k) {
    const Patch &a = m.patches[k], &b = r.patches[k];
    EXPECT_EQ(b.label, a.label);
    EXPECT_EQ(b.role, a.role);
    EXPECT_EQ(b.type, a.type);
    EXPECT_EQ(b.n_points, a.n_points);
    EXPECT_EQ(b.area, a.area);
    EXPECT_EQ(b.orientation, a.orientation);
    // Shortest round-trip number printing: the parameters come back bit for bit.
    EXPECT_EQ(pclCoefficients(b.primitive), pclCoefficients(a.primitive)) << a.role;
  }
}

INSTANTIATE_TEST_SUITE_P(Catalogue, GeneratorJsonRoundTrip,
                         ::testing::Values("box", "stepped_shaft", "countersunk_plate", "knob",
                                           "pipe_elbow", "cup_socket", "single_cone"),
                         [](const auto& info) { return std::string(info.param); });

TEST(GeneratorJson, DocumentHasTheDocumentedFields)
{
  const GeneratedModel m = sampleModel("flange");
  const nlohmann::json j = nlohmann::json::parse(patchesToJson(m));
  EXPECT_EQ(j["format"], "hps_ground_truth");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["units"], "mm");
  EXPECT_EQ(j["outlier_label"].get<std::uint64_t>(), 4294967295u);
  EXPECT_EQ(j["outlier_type"], 255);
  EXPECT_EQ(j["n_points"].get<std::size_t>(), m.labels.size());
  EXPECT_EQ(j["n_surface_points"].get<std::size_t>() + j["n_outliers"].get<std::size_t>(),
            m.labels.size());
  std::size_t sum = 0;
  for (const auto& p : j["patches"]) {
    sum += p["n_points"].get<std::size_t>();
    const std::string type = p["type"];
    const auto& params = p["parameters"];
    if (type == "plane") {
      EXPECT_TRUE(params.contains("normal") && params.contains("d") &&
                  params.contains("point"));
      EXPECT_EQ(p["coefficients"].size(), 4u);
    } else if (type == "cylinder") {
      EXPECT_TRUE(params.contains("axis_point") && params.contains("axis_dir") &&
                  params.contains("radius"));
      EXPECT_EQ(p["coefficients"].size(), 7u);
    } else if (type == "cone") {
      EXPECT_TRUE(params.contains("apex") && params.contains("axis_dir") &&
                  params.contains("half_angle"));
      EXPECT_EQ(p["coefficients"].size(), 7u);
    }
    EXPECT_TRUE(p["role"].is_string());
  }
  EXPECT_EQ(sum, j["n_surface_points"].get<std::size_t>());
  // The plane's point is on the plane.
  for (const Patch& p : m.patches) {
    if (const auto* plane = std::get_if<hps::Plane>(&p.primitive)) {
      EXPECT_NEAR(plane->signedDistance(-plane->d * plane->normal), 0, 1e-9);
    }
  }
}

TEST(GeneratorJson, CoefficientLayoutsFollowPcl)
{
  hps::Plane plane;
  plane.normal = Vector3d(0, 0.6, 0.8);
  plane.d = -2;
  EXPECT_EQ(pclCoefficients(plane), (std::vector<double>{ 0, 0.6, 0.8, -2 }));
  hps::Sphere sphere;
  sphere.center = Vector3d(1, 2, 3);
  sphere.radius = 4;
  EXPECT_EQ(pclCoefficients(sphere), (std::vector<double>{ 1, 2, 3, 4 }));
  hps::Cylinder cyl;
  cyl.axis_point = Vector3d(1, 2, 3);
  cyl.axis_dir = Vector3d(0, 1, 0);
  cyl.radius = 5;
  EXPECT_EQ(pclCoefficients(cyl), (std::vector<double>{ 1, 2, 3, 0, 1, 0, 5 }));
  hps::Cone cone;
  cone.apex = Vector3d(1, 2, 3);
  cone.axis_dir = Vector3d(1, 0, 0);
  cone.half_angle = 0.25;
  EXPECT_EQ(pclCoefficients(cone), (std::vector<double>{ 1, 2, 3, 1, 0, 0, 0.25 }));
  hps::Torus torus;
  torus.center = Vector3d(1, 2, 3);
  torus.axis_dir = Vector3d(0, 0, 1);
  torus.major_radius = 7;
  torus.minor_radius = 2;
  EXPECT_EQ(pclCoefficients(torus), (std::vector<double>{ 7, 2, 1, 2, 3, 0, 0, 1 }));
}

std::string
damaged(const std::function<void(nlohmann::json&)>& edit)
{
  nlohmann::json j = nlohmann::json::parse(patchesToJson(sampleModel("knob")));
  edit(j);
  return j.dump();
}

void
expectError(const std::string& text, const std::string& fragment)
{
  try {
    patchesFromJson(text);
    FAIL() << "accepted a document that should say '" << fragment << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(GeneratorJson, DamagedDocumentsAreRejectedWithTheFieldNamed)
{
  expectError("{ not json", "does not parse");
  expectError("[]", "missing 'format'");
  expectError(damaged([](auto& j) { j["format"] = "something else"; }), "format");
  expectError(damaged([](auto& j) { j["version"] = 2; }), "version");
  expectError(damaged([](auto& j) { j.erase("options"); }), "missing 'options'");
  expectError(damaged([](auto& j) { j["options"]["noise"] = "loud"; }), "'noise'");
  expectError(damaged([](auto& j) { j["patches"][1]["parameters"].erase("radius"); }),
              "patches[1].parameters: missing 'radius'");
  expectError(damaged([](auto& j) { j["patches"][0]["type"] = "ellipsoid"; }), "unknown type");
  expectError(damaged([](auto& j) { j["patches"][2]["label"] = 7; }), "labels must be");
  expectError(damaged([](auto& j) { j["patches"][0]["orientation"] = 0; }), "orientation");
  expectError(damaged([](auto& j) { j["patches"][0]["n_points"] = -3; }), "non-negative");
  expectError(damaged([](auto& j) {
                j["patches"][0]["parameters"]["normal"] = { 1, 2 };
              }),
              "array of 3 numbers");
}

} // namespace
