// Tests of the SHREC 2022 and Fit4CAD readers (core/dataset_readers.h): small files written in
// the real formats to a temporary directory, malformed ones, and a smoke test on the shared
// data that skips when it is absent.
#include <pcl_hierarchical_seg/core/dataset_readers.h>
#include <pcl_hierarchical_seg/core/mesh_sampling.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <fstream>
#include <map>

#include "primitive_sampling.h"
#include "test_support.h"

using namespace hps_test;

namespace {

/// A fresh directory under the system temp dir, removed with the fixture.
class DatasetReaders : public ::testing::Test
{
protected:
  void
  SetUp() override
  {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           (std::string("hps_dataset_readers_") + info->name() + "_" +
            std::to_string(reinterpret_cast<std::uintptr_t>(this)));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void
  TearDown() override
  {
    std::filesystem::remove_all(dir_);
  }
  /// Writes `text` as dir/name and returns its path.
  std::string
  write(const std::string& name, const std::string& text) const
  {
    const std::filesystem::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  std::string
  dir() const
  {
    return dir_.string();
  }

  std::filesystem::path dir_;
};

/// Runs f, which must throw DatasetFormatError at `line` with `fragment` in its message.
template <typename F>
void
expectFormatError(F&& f, std::size_t line, const std::string& fragment)
{
  try {
    f();
    ADD_FAILURE() << "no exception; expected line " << line << ": " << fragment;
  } catch (const hps::DatasetFormatError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(e.path() + ":" + std::to_string(line) + ": "),
              std::string::npos)
        << e.what();
  }
}

// A small Fit4CAD cloud in the real layout: five points; a plane (points 1-3) and a cylinder
// (points 3-5) sharing point 3; statement forms as found in the data set (a space before ':=',
// blank lines between statements, a statement split over two lines, trailing ", ").
const char* kFit4CadPoints = "Points:=[\n"
                             "[1.000000000000, 0.000000000000, -2.500000000000], \n"
                             "[0.000000000000, 1.000000000000, -2.500000000000], \n"
                             "[-1.000000000000, 0.000000000000, 0.000000000000], \n"
                             "[0.000000000000, -1.000000000000, 1.000000000000], \n"
                             "[1e-3, 2.5E+1, -0.5] \n"
                             " ];\n";
const char* kFit4CadPrimitives = "Primitive1:=[2 1 3];\n\nPrimitive2:=[3 5 4 5];\n\n";
const char* kFit4CadImplicit = "Primitive1 :=[Plane, [0 0 1 2.5]];\n\n"
                               "Primitive2 :=[Cylinder, [1 1 0 0 0 0 -0 0 -0\n-1]];\n\n";

} // namespace

TEST_F(DatasetReaders, ShrecCloud)
{
  const std::string path =
      write("pointCloud7.txt", "3.121408789530051,5.754082561664,2.30007326088868\n"
                               "-1e-3,+2,3.5E2\r\n"
                               "\n"
                               "0,0,0");
  const std::vector<Eigen::Vector3d> p = hps::readShrecCloud(path);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0], Eigen::Vector3d(3.121408789530051, 5.754082561664, 2.30007326088868));
  EXPECT_EQ(p[1], Eigen::Vector3d(-1e-3, 2, 350));
  EXPECT_EQ(p[2], Eigen::Vector3d::Zero());
}

TEST_F(DatasetReaders, ShrecCloudErrors)
{
  const std::string a = write("a.txt", "1,2,3\n1,2\n");
  expectFormatError([&] { hps::readShrecCloud(a); }, 2, "expected ','");
  const std::string b = write("b.txt", "1,2,3\n4,5,6,7\n");
  expectFormatError([&] { hps::readShrecCloud(b); }, 2, "after the z coordinate");
  const std::string c = write("c.txt", "1,2,3\n\nx,5,6\n");
  expectFormatError([&] { hps::readShrecCloud(c); }, 3, "expected the x coordinate");
  const std::string d = write("d.txt", "1 2 3\n");
  expectFormatError([&] { hps::readShrecCloud(d); }, 1, "expected ','");
  const std::string e = write("e.txt", "1,nan,3\n");
  expectFormatError([&] { hps::readShrecCloud(e); }, 1, "not finite");
  const std::string f = write("f.txt", "\n\n");
  expectFormatError([&] { hps::readShrecCloud(f); }, 0, "no points");
  expectFormatError([&] { hps::readShrecCloud(dir() + "/missing.txt"); }, 0,
                    "cannot open the file");
}

TEST_F(DatasetReaders, ShrecGroundTruthOfEveryType)
{
  // Values as in the data set: one a line, axes not exactly unit.
  {
    const auto gt = hps::readShrecGroundTruth(write("p.txt", "1\n0\n0\n2\n1\n2\n3\n"));
    EXPECT_EQ(gt.shrec_code, 1);
    ASSERT_EQ(gt.type, hps::PrimitiveType::Plane);
    const auto& s = std::get<hps::Plane>(gt.primitive);
    EXPECT_EQ(s.normal, Eigen::Vector3d::UnitZ());
    EXPECT_DOUBLE_EQ(s.d, -3.0);
  }
  {
    const auto gt = hps::readShrecGroundTruth(write(
        "c.txt", "2\n2.90635451505017\n-0.295375897400444\n0.267247988593432\n"
                 "0.917241294222871\n4.08637815273971\n2.81894535670279\n2.32266267279367\n"));
    ASSERT_EQ(gt.type, hps::PrimitiveType::Cylinder);
    const auto& s = std::get<hps::Cylinder>(gt.primitive);
    EXPECT_DOUBLE_EQ(s.radius, 2.90635451505017);
    EXPECT_NEAR(s.axis_dir.norm(), 1.0, 1e-15);
    EXPECT_NEAR(s.axis_dir.x(), -0.295375897400444, 1e-6);
    EXPECT_EQ(s.axis_point,
              Eigen::Vector3d(4.08637815273971, 2.81894535670279, 2.32266267279367));
  }
  {
    const auto gt = hps::readShrecGroundTruth(write("s.txt", "3\n1.5\n-4\n2\n-4\n"));
    ASSERT_EQ(gt.type, hps::PrimitiveType::Sphere);
    const auto& s = std::get<hps::Sphere>(gt.primitive);
    EXPECT_EQ(s.radius, 1.5);
    EXPECT_EQ(s.center, Eigen::Vector3d(-4, 2, -4));
  }
  {
    const std::string path = write("k.txt", "4\n0.5\n0\n0\n-2\n1\n1\n1\n");
    const auto gt = hps::readShrecGroundTruth(path);
    ASSERT_EQ(gt.type, hps::PrimitiveType::Cone);
    const auto& s = std::get<hps::Cone>(gt.primitive);
    EXPECT_EQ(s.half_angle, 0.5);
    EXPECT_EQ(s.axis_dir, -Eigen::Vector3d::UnitZ());
    EXPECT_EQ(s.apex, Eigen::Vector3d(1, 1, 1));
    // With the cloud, the axis is turned to point from the apex into the cone.
    const std::vector<Eigen::Vector3d> above = { { 1.5, 1, 2 }, { 1, 0.5, 3 } };
    const auto oriented = hps::readShrecGroundTruth(path, &above);
    EXPECT_EQ(std::get<hps::Cone>(oriented.primitive).axis_dir, Eigen::Vector3d::UnitZ());
    const std::vector<Eigen::Vector3d> below = { { 1.5, 1, 0 } };
    const auto kept = hps::readShrecGroundTruth(path, &below);
    EXPECT_EQ(std::get<hps::Cone>(kept.primitive).axis_dir, -Eigen::Vector3d::UnitZ());
  }
  {
    const auto gt =
        hps::readShrecGroundTruth(write("t.txt", "5\n3.2\n1.6\n0\n0\n1\n-4.9\n6.1\n-4.4\n"));
    ASSERT_EQ(gt.type, hps::PrimitiveType::Torus);
    const auto& s = std::get<hps::Torus>(gt.primitive);
    EXPECT_EQ(s.major_radius, 3.2);
    EXPECT_EQ(s.minor_radius, 1.6);
    EXPECT_EQ(s.axis_dir, Eigen::Vector3d::UnitZ());
    EXPECT_EQ(s.center, Eigen::Vector3d(-4.9, 6.1, -4.4));
  }
}

TEST_F(DatasetReaders, ShrecGroundTruthErrors)
{
  auto read = [&](const std::string& text) {
    const std::string path = write("gt.txt", text);
    return [path] { hps::readShrecGroundTruth(path); };
  };
  expectFormatError(read(""), 0, "empty file");
  expectFormatError(read("6\n1\n"), 1, "type code must be 1");
  expectFormatError(read("2.5\n1\n"), 1, "type code must be 1");
  expectFormatError(read("3 1\n"), 1, "after the type code");
  expectFormatError(read("3\n1\n2\n3\n"), 4, "needs 4 values after the code, found 3");
  expectFormatError(read("3\n1\n2\n3\n4\n5\n"), 6, "needs 4 values after the code, found 5");
  expectFormatError(read("3\n-1\n2\n3\n4\n"), 2, "sphere radius must be > 0");
  expectFormatError(read("2\n1\n0\n0\n0\n1\n2\n3\n"), 3, "cylinder axis is the zero vector");
  expectFormatError(read("4\n1.6\n0\n0\n1\n0\n0\n0\n"), 2, "half-angle must be in (0, pi/2)");
  expectFormatError(read("5\n3\n0\n0\n0\n1\n0\n0\n0\n"), 3, "torus minor radius must be > 0");
  expectFormatError(read("1\n0\n0\n1\n0\nz\n0\n"), 6, "expected a value");
}

TEST_F(DatasetReaders, Fit4Cad)
{
  write("PC7.txt", kFit4CadPoints);
  write("PC7_primitives.txt", kFit4CadPrimitives);
  write("PC7_implicit.txt", kFit4CadImplicit);
  const hps::Fit4CadCloud c = hps::readFit4Cad(dir(), "PC7");
  EXPECT_EQ(c.name, "PC7");
  ASSERT_EQ(c.points.size(), 5u);
  EXPECT_EQ(c.points[0], Eigen::Vector3d(1, 0, -2.5));
  EXPECT_EQ(c.points[4], Eigen::Vector3d(1e-3, 25, -0.5));
  ASSERT_EQ(c.primitives.size(), 2u);
  EXPECT_EQ(c.primitives[0].id, 1);
  EXPECT_EQ(c.primitives[0].type_name, "Plane");
  EXPECT_EQ(c.primitives[0].segment.type, hps::PrimitiveType::Plane);
  EXPECT_EQ(c.primitives[0].segment.points, (std::vector<hps::PointIndex>{ 0, 1, 2 }));
  EXPECT_EQ(c.primitives[0].coefficients, (std::vector<double>{ 0, 0, 1, 2.5 }));
  EXPECT_EQ(c.primitives[1].segment.type, hps::PrimitiveType::Cylinder);
  // 1-based to 0-based, sorted, the repeated 5 kept once; point 3 is on both (a shared edge).
  EXPECT_EQ(c.primitives[1].segment.points, (std::vector<hps::PointIndex>{ 2, 3, 4 }));
  ASSERT_EQ(c.primitives[1].coefficients.size(), 10u);
  EXPECT_EQ(c.primitives[1].coefficients[9], -1.0);
  const std::vector<hps::LabelledSegment> truth = c.groundTruth();
  ASSERT_EQ(truth.size(), 2u);
  EXPECT_EQ(truth[1].points, c.primitives[1].segment.points);
  // The truth scores itself perfectly, shared edge and all.
  const hps::SegmentationScore score = hps::scoreSegmentation(truth, truth, c.points.size());
  EXPECT_DOUBLE_EQ(score.mean_iou, 1.0);
  EXPECT_DOUBLE_EQ(score.type_accuracy, 1.0);
}

TEST_F(DatasetReaders, Fit4CadErrors)
{
  write("PC1_primitives.txt", kFit4CadPrimitives);
  write("PC1_implicit.txt", kFit4CadImplicit);
  auto points = [&](const std::string& text) {
    write("PC1.txt", text);
    return [this] { hps::readFit4Cad(dir(), "PC1"); };
  };
  expectFormatError(points("Point:=[\n"), 1, "expected 'Points' at the start of the file");
  expectFormatError(points("Points:=[\n[1, 2, 3],\n[1, 2 3],\n];\n"), 3,
                    "expected ',' after the y coordinate");
  expectFormatError(points("Points:=[\n[1, 2, 3]\n[1, 2, 3]\n];\n"), 3, "between points");
  expectFormatError(points("Points:=[\n[1, 2, 3],\n"), 3, "the end of the file");
  expectFormatError(points("Points:=[\n[1, 2, 3]];\nPoints"), 3, "unexpected 'Points'");
  expectFormatError([&] { hps::readFit4Cad(dir(), "PC2"); }, 0, "cannot open the file");

  write("PC1.txt", kFit4CadPoints);
  auto members = [&](const std::string& text) {
    write("PC1_primitives.txt", text);
    return [this] { hps::readFit4Cad(dir(), "PC1"); };
  };
  expectFormatError(members("Primitive1:=[1 2];\n\nPrimitive2:=[6];\n"), 3,
                    "point index 6 outside 1..5");
  expectFormatError(members("Primitive1:=[0 1];\n"), 1, "point index 0 outside 1..5");
  expectFormatError(members("Primitive1:=[1 2];\nPrimitive1:=[3];\n"), 2, "listed twice");
  expectFormatError(members("Primitive1:=[1 2 x];\n"), 1, "expected a point index");
  expectFormatError(members("Primitive1:=[1 2]\n"), 2, "expected ';'");
  expectFormatError(members("Primitive1:=[1 2];\n"), 3, "Primitive2 has no points in");
  expectFormatError(members("Primitive1:=[1 2];\nPrimitive2:=[3];\nPrimitive3:=[4];\n"), 3,
                    "Primitive3 has no type in");

  write("PC1_primitives.txt", kFit4CadPrimitives);
  auto implicit = [&](const std::string& text) {
    write("PC1_implicit.txt", text);
    return [this] { hps::readFit4Cad(dir(), "PC1"); };
  };
  expectFormatError(implicit("Primitive1 :=[Plane, [0 0 1 2.5]];\n\n"
                             "Primitive2 :=[Ellipsoid, [1 1 0 0 0 0 0 0 0 -1]];\n"),
                    3, "unknown primitive type 'Ellipsoid'");
  expectFormatError(implicit("Primitive1 :=[Plane, [0 0 1]];\n"), 1,
                    "a plane needs 4 coefficients, found 3");
  expectFormatError(implicit("Primitive1 :=[Plane, [0 0 1 2]];\n"
                             "Primitive2 :=[Torus, [1 2 3]];\n"),
                    2, "a torus needs 35 coefficients");
  expectFormatError(implicit("Primitive1 :=[Plane [0 0 1 2]];\n"), 1,
                    "expected ',' after the type");
}

TEST(JoinSplitFaces, JoinsTouchingFacesOfOneSurfaceOnly)
{
  // A grid on z = 0 cut into faces: A (x < 5) and B (x >= 5) touch; C is another face of the
  // same plane far away; D touches A but is a different plane (z = 0 written as a plane
  // through x: different coefficients); E is B's plane with coefficients scaled by -2.
  hps::Fit4CadCloud c;
  auto face = [&](int id, hps::PrimitiveType type, double x0, double x1,
                  std::vector<double> coefficients) {
    hps::Fit4CadPrimitive p;
    p.id = id;
    p.segment.type = type;
    p.coefficients = std::move(coefficients);
    for (double x = x0; x < x1; x += 1)
      for (double y = 0; y < 3; y += 1) {
        p.segment.points.push_back(static_cast<hps::PointIndex>(c.points.size()));
        c.points.emplace_back(x, y, 0);
      }
    c.primitives.push_back(p);
  };
  face(1, hps::PrimitiveType::Plane, 0, 5, { 0, 0, 1, 0 });
  face(2, hps::PrimitiveType::Plane, 5, 8, { 0, 0, 1, 0 });
  face(3, hps::PrimitiveType::Plane, 50, 53, { 0, 0, 1, 0 });
  face(4, hps::PrimitiveType::Plane, -3, 0, { 1e-3, 0, 1, 0 });
  face(5, hps::PrimitiveType::Plane, 8, 10, { 0, 0, -2, 0 });
  face(6, hps::PrimitiveType::Cylinder, 10, 12, { 0, 0, 1, 0, 0, 0, 0, 0, 0, 0 });
  const std::vector<hps::LabelledSegment> joined = hps::joinSplitFaces(c);
  ASSERT_EQ(joined.size(), 4u); // {1, 2, 5}, {3}, {4}, {6}
  EXPECT_EQ(joined[0].points.size(), 15u + 9u + 6u);
  EXPECT_TRUE(std::is_sorted(joined[0].points.begin(), joined[0].points.end()));
  EXPECT_EQ(joined[1].points, c.primitives[2].segment.points);
  EXPECT_EQ(joined[2].points, c.primitives[3].segment.points);
  EXPECT_EQ(joined[3].type, hps::PrimitiveType::Cylinder);
  // A gap smaller than the spacing joins nothing.
  EXPECT_EQ(hps::joinSplitFaces(c, 0.5).size(), c.primitives.size());
}

TEST_F(DatasetReaders, Listings)
{
  for (const char* n : { "PC10", "PC9", "PC120" }) {
    write(std::string(n) + ".txt", kFit4CadPoints);
    write(std::string(n) + "_primitives.txt", kFit4CadPrimitives);
    write(std::string(n) + "_implicit.txt", kFit4CadImplicit);
  }
  write("PC11.txt", kFit4CadPoints); // no label files: not listed
  write("PCx.txt", "");
  EXPECT_EQ(hps::listFit4CadClouds(dir()),
            (std::vector<std::string>{ "PC9", "PC10", "PC120" }));

  for (const char* n : { "20", "3", "100" }) {
    write(std::string("pointCloud") + n + ".txt", "0,0,0\n");
    write(std::string("GTpointCloud") + n + ".txt", "3\n1\n0\n0\n0\n");
  }
  write("pointCloud4.txt", "0,0,0\n"); // no ground truth: not listed
  EXPECT_EQ(hps::listShrecClouds(dir()), (std::vector<int>{ 3, 20, 100 }));
  expectFormatError([&] { hps::listShrecClouds(dir() + "/none"); }, 0, "not a directory");
  expectFormatError([&] { hps::listFit4CadClouds(dir() + "/none"); }, 0, "not a directory");
}

TEST(ParameterErrors, OfEachType)
{
  const Eigen::Vector3d ref(0, 0, 0);
  {
    hps::Sphere t, f;
    t.radius = 2;
    f.radius = 2.2;
    f.center = Eigen::Vector3d(0, 0, 0.5);
    const auto e = hps::parameterErrors(f, t, 10, ref);
    EXPECT_NEAR(e.radius, 0.1, 1e-12);
    EXPECT_NEAR(e.position, 0.05, 1e-12);
  }
  {
    hps::Cylinder t, f;
    t.axis_point = Eigen::Vector3d(0, 0, 100); // far along the axis: compared near ref
    f.axis_point = Eigen::Vector3d(1, 0, 0);
    f.axis_dir = -Eigen::Vector3d::UnitZ(); // axes are lines
    const auto e = hps::parameterErrors(f, t, 4, ref);
    EXPECT_NEAR(e.axis_angle, 0, 1e-15);
    EXPECT_NEAR(e.position, 0.25, 1e-12);
  }
  {
    hps::Cone t, f;
    f.half_angle = t.half_angle + 0.01;
    f.axis_dir = Eigen::Vector3d(std::sin(0.02), 0, std::cos(0.02));
    const auto e = hps::parameterErrors(f, t, 1, ref);
    EXPECT_NEAR(e.half_angle, 0.01, 1e-12);
    EXPECT_NEAR(e.axis_angle, 0.02, 1e-12);
  }
  {
    hps::Torus t, f;
    f.minor_radius = 1.1;
    f.major_radius = 1.8;
    const auto e = hps::parameterErrors(f, t, 1, ref);
    EXPECT_NEAR(e.radius, 0.1, 1e-12);
    EXPECT_NEAR(e.minor_radius, 0.1, 1e-12);
  }
  {
    hps::Plane t, f;
    t.d = -1; // z = 1
    f.d = -1.5;
    const auto e = hps::parameterErrors(f, t, 5, ref);
    EXPECT_NEAR(e.position, 0.1, 1e-12);
  }
  EXPECT_THROW(hps::parameterErrors(hps::Sphere(), hps::Plane(), 1, ref),
               std::invalid_argument);
  EXPECT_THROW(hps::parameterErrors(hps::Sphere(), hps::Sphere(), 0, ref),
               std::invalid_argument);
}

TEST(FitSinglePrimitive, RecoversASampledCylinder)
{
  std::mt19937_64 rng(5);
  const Sample s = sampleCylinder(randomPose(rng, 3), 0.7, 2.0, 4.0, 3000, rng);
  hps::Primitive truth;
  ASSERT_EQ(hps::fitPrimitive(hps::PrimitiveType::Cylinder, s.all(), truth),
            hps::FitStatus::Ok); // exact normals: the truth to round-off
  const hps::SinglePrimitiveFit r = hps::fitSinglePrimitive(s.data.positions, truth);
  ASSERT_EQ(r.status, hps::FitStatus::Ok);
  EXPECT_LT(r.errors.radius, 1e-9);
  EXPECT_LT(r.errors.axis_angle, 1e-9);
  EXPECT_LT(r.errors.position, 1e-9);
  ASSERT_TRUE(r.selected.ok());
  EXPECT_EQ(r.selected.type(), hps::PrimitiveType::Cylinder);
  EXPECT_THROW(hps::fitSinglePrimitive({}, truth), std::invalid_argument);
}

// The shared data: every file parses and matches the data README's inventory.
TEST(DatasetReadersRealData, Fit4CadTrainingClouds)
{
  HPS_REQUIRE_DATA(dir, "fit4cad_train");
  const std::vector<std::string> names = hps::listFit4CadClouds(dir.string());
  EXPECT_EQ(names.size(), 44u);
  std::array<int, hps::kPrimitiveTypeCount> per_type{};
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const hps::Fit4CadCloud c = hps::readFit4Cad(dir.string(), name);
    std::vector<int> covered(c.points.size(), 0);
    for (const hps::Fit4CadPrimitive& p : c.primitives) {
      ++per_type[static_cast<int>(p.segment.type)];
      EXPECT_FALSE(p.segment.points.empty());
      for (hps::PointIndex i : p.segment.points)
        ++covered[i];
    }
    EXPECT_EQ(std::count(covered.begin(), covered.end(), 0), 0) << "points on no primitive";
    if (name == "PC29") {
      EXPECT_EQ(c.points.size(), 2500u);
      EXPECT_EQ(c.primitives.size(), 6u);
    }
  }
  // The README's totals: 353 plane, 9 sphere, 190 cylinder, 19 cone, 15 tori.
  EXPECT_EQ(per_type, (std::array<int, 5>{ 353, 9, 190, 19, 15 }));
}

TEST(DatasetReadersRealData, ShrecTrainingClouds)
{
  HPS_REQUIRE_DATA(dir, "shrec2022_train");
  const std::vector<int> ids = hps::listShrecClouds(dir.string());
  EXPECT_FALSE(ids.empty());
  for (int id : ids) {
    SCOPED_TRACE(id);
    const std::string n = std::to_string(id);
    const auto cloud = hps::readShrecCloud((dir / ("pointCloud" + n + ".txt")).string());
    EXPECT_EQ(cloud.size(), 8100u);
    const auto gt =
        hps::readShrecGroundTruth((dir / ("GTpointCloud" + n + ".txt")).string(), &cloud);
    // Noise-free: every point on the true surface, to round-off, in our conventions.
    const hps::NormalisedFrame frame = hps::NormalisedFrame::of(cloud);
    double worst = 0;
    for (const Eigen::Vector3d& p : cloud)
      worst = std::max(worst, hps::distance(gt.primitive, p));
    EXPECT_LT(worst, 1e-12 * frame.scale);
    if (gt.type == hps::PrimitiveType::Cone) {
      const hps::Cone& cone = std::get<hps::Cone>(gt.primitive);
      for (const Eigen::Vector3d& p : cloud)
        ASSERT_GT((p - cone.apex).dot(cone.axis_dir), 0);
    }
  }
}

// OFF meshes (core/mesh_sampling.h): a unit cube's six quads, with a comment, a blank line
// and "OFF" on the counts' line, become twelve triangles.
TEST_F(DatasetReaders, OffMesh)
{
  const std::string path = write("cube.off", "OFF 8 6 0\n"
                                             "# a unit cube\n"
                                             "0 0 0\n1 0 0\n1 1 0\n0 1 0\n"
                                             "\n"
                                             "0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
                                             "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n"
                                             "4 2 3 7 6\n4 1 2 6 5\n4 0 4 7 3\n");
  const hps::TriangleMesh mesh = hps::readOffMesh(path);
  ASSERT_EQ(mesh.vertices.size(), 8u);
  ASSERT_EQ(mesh.triangles.size(), 12u);
  EXPECT_EQ(mesh.vertices[6], Eigen::Vector3d(1, 1, 1));
  // The first quad's fan: (0 3 2) and (0 2 1).
  EXPECT_EQ(mesh.triangles[0], Eigen::Vector3i(0, 3, 2));
  EXPECT_EQ(mesh.triangles[1], Eigen::Vector3i(0, 2, 1));
  double area = 0;
  for (const Eigen::Vector3i& t : mesh.triangles)
    area += 0.5 * (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                      .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]])
                      .norm();
  EXPECT_NEAR(area, 6.0, 1e-12);
}

TEST_F(DatasetReaders, OffMeshErrors)
{
  const std::string header = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n";
  expectFormatError([&] { hps::readOffMesh(dir() + "/missing.off"); }, 0, "cannot open");
  expectFormatError([&] { hps::readOffMesh(write("a.off", "PLY\n3 1 0\n")); }, 1,
                    "not an OFF file");
  expectFormatError([&] { hps::readOffMesh(write("b.off", "OFF\n3\n")); }, 2,
                    "vertex and the face count");
  expectFormatError([&] { hps::readOffMesh(write("c.off", "OFF\n3 1 0\n0 0 0\n1 0\n")); }, 4,
                    "three coordinates");
  expectFormatError([&] { hps::readOffMesh(write("d.off", "OFF\n3 1 0\n0 0 0\n1 x 0\n")); }, 4,
                    "'x' is not a coordinate");
  expectFormatError([&] { hps::readOffMesh(write("e.off", header + "3 0 1 3\n")); }, 6,
                    "out of range");
  expectFormatError([&] { hps::readOffMesh(write("f.off", header + "2 0 1\n")); }, 6,
                    "at least three");
  expectFormatError([&] { hps::readOffMesh(write("g.off", header)); }, 5, "ends before face 1");
  expectFormatError([&] { hps::readOffMesh(write("h.off", "OFF\n1 0 0\n0 inf 0\n")); }, 3,
                    "not finite");
}
