// Triangle meshes from STL (through PCL) and OFF files (io/mesh_io.h), and clouds sampled from
// the shared data's CAD meshes segmented against what their B-rep says.
#include <pcl_hierarchical_seg/core/segmentation_pipeline.h>
#include <pcl_hierarchical_seg/io/mesh_io.h>

#include <pcl/conversions.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "temp_dir.h"
#include "test_support.h"

namespace {

/// The four faces of the tetrahedron (0,0,0), (1,0,0), (0,1,0), (0,0,1).
const float kTetrahedron[4][3][3] = { { { 0, 0, 0 }, { 0, 1, 0 }, { 1, 0, 0 } },
                                      { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 0, 1 } },
                                      { { 0, 0, 0 }, { 0, 0, 1 }, { 0, 1, 0 } },
                                      { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } } };
const double kTetrahedronArea = 1.5 + std::sqrt(3.0) / 2;

/// A binary STL whose 80-byte header begins with "solid", as many exporters write it (a
/// reader that trusts the first word takes it for ASCII).
std::string
binaryStl()
{
  std::string bytes(80, ' ');
  std::memcpy(bytes.data(), "solid tetrahedron", 17);
  const std::uint32_t count = 4;
  bytes.append(reinterpret_cast<const char*>(&count), 4);
  for (const auto& tri : kTetrahedron) {
    const float normal[3] = { 0, 0, 0 };
    bytes.append(reinterpret_cast<const char*>(normal), sizeof normal);
    for (const auto& v : tri)
      bytes.append(reinterpret_cast<const char*>(v), 3 * sizeof(float));
    bytes.append(2, '\0'); // attribute byte count
  }
  return bytes;
}

std::string
asciiStl()
{
  std::string text = "solid tetrahedron\n";
  for (const auto& tri : kTetrahedron) {
    text += " facet normal 0 0 0\n  outer loop\n";
    for (const auto& v : tri)
      text += "   vertex " + std::to_string(v[0]) + " " + std::to_string(v[1]) + " " +
              std::to_string(v[2]) + "\n";
    text += "  endloop\n endfacet\n";
  }
  return text + "endsolid tetrahedron\n";
}

double
surfaceArea(const hps::TriangleMesh& m)
{
  double area = 0;
  for (const Eigen::Vector3i& t : m.triangles)
    area +=
        0.5 *
        (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm();
  return area;
}

/// Runs f, which must throw hps::FileError with `fragment` in its message.
template <typename F>
void
expectFileError(F&& f, const std::string& fragment)
{
  try {
    f();
    ADD_FAILURE() << "no exception; expected: " << fragment;
  } catch (const hps::FileError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

} // namespace

TEST(MeshIo, BinaryAndAsciiStlAndOff)
{
  hps_test::TempDir dir;
  for (const std::string& path :
       { dir.write("binary.stl", binaryStl()), dir.write("ascii.STL", asciiStl()),
         dir.write("tetra.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n"
                                "0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n"
                                "3 1 2 3\n") }) {
    const hps::TriangleMesh mesh = hps::readTriangleMesh(path);
    EXPECT_EQ(mesh.triangles.size(), 4u) << path;
    EXPECT_NEAR(surfaceArea(mesh), kTetrahedronArea, 1e-6) << path;
  }
}

TEST(MeshIo, BadFilesGetOneErrorNamingThem)
{
  hps_test::TempDir dir;
  expectFileError([&] { hps::readTriangleMesh(dir.file("none.stl")); }, "no such file");
  expectFileError([&] { hps::readTriangleMesh(dir.write("m.obj", "v 0 0 0\n")); },
                  "unknown mesh format '.obj'");
  expectFileError([&] { hps::readTriangleMesh(dir.write("junk.stl", "not a mesh at all")); },
                  "junk.stl");
  expectFileError([&] { hps::readTriangleMesh(dir.write("bad.off", "OFF\n1 0 0\n0 0 x\n")); },
                  "bad.off: 3: 'x' is not a coordinate");
  // Readable, but nothing to sample: one triangle of collinear vertices.
  expectFileError(
      [&] {
        hps::readTriangleMesh(dir.write("flat.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n2 0 0\n"
                                                    "3 0 1 2\n"));
      },
      "cannot be sampled");
}

// featuretype.STL (trimesh's test part) comes with its STEP B-rep: 49 planar faces (on 38
// distinct planes), 46 cylindrical faces (on 29 distinct cylinders: a hole's wall is often
// two half faces) and one B-spline face. Sampled with 100,000 points, the defaults must find
// the planar faces one by one and each cylinder once (docs/REAL_DATA.md, "CAD meshes").
TEST(CadMeshes, FeaturetypeHasTheFacesOfItsBrep)
{
  HPS_REQUIRE_DATA(dir, "cad_meshes");
  const hps::TriangleMesh mesh = hps::readTriangleMesh((dir / "featuretype.STL").string());
  const hps::PipelineResult r = hps::runSegmentationPipeline(
      hps::sampleMeshSurface(mesh, 100000, 1), hps::SegmentationParameters());
  int planes = 0, cylinders = 0;
  for (const hps::Segment& s : r.segmentation.segments) {
    planes += s.fit.ok() && s.fit.type() == hps::PrimitiveType::Plane;
    cylinders += s.fit.ok() && s.fit.type() == hps::PrimitiveType::Cylinder;
  }
  EXPECT_GE(planes, 45);
  EXPECT_LE(planes, 53);
  EXPECT_GE(cylinders, 26);
  EXPECT_LE(cylinders, 46);
}

// cylinder.off (CGAL's) is one tessellated cylinder: one segment, a cylinder, whose radius is
// the vertices' distance from its axis (the facets' chords lie inside by less than 1 %).
TEST(CadMeshes, TheTessellatedCylinderIsOneCylinder)
{
  HPS_REQUIRE_DATA(dir, "cad_meshes");
  const hps::TriangleMesh mesh = hps::readTriangleMesh((dir / "cylinder.off").string());
  const hps::PipelineResult r = hps::runSegmentationPipeline(
      hps::sampleMeshSurface(mesh, 30000, 1), hps::SegmentationParameters());
  ASSERT_EQ(r.segmentation.segments.size(), 1u);
  const hps::PrimitiveFit& fit = r.segmentation.segments[0].fit;
  ASSERT_TRUE(fit.ok());
  ASSERT_EQ(fit.type(), hps::PrimitiveType::Cylinder);
  const auto& c = std::get<hps::Cylinder>(fit.primitive);
  double mean = 0;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    const Eigen::Vector3d d = v - c.axis_point;
    mean += (d - d.dot(c.axis_dir) * c.axis_dir).norm();
  }
  mean /= static_cast<double>(mesh.vertices.size());
  EXPECT_NEAR(c.radius, mean, 0.01 * mean);
  EXPECT_LT(c.radius, mean);
}

// A PCL mesh built in a program (as pcl::io::loadPolygonFile gives it): a unit square as one
// quad, split into two triangles; bad meshes are refused.
TEST(MeshIo, PolygonMeshToTriangles)
{
  pcl::PointCloud<pcl::PointXYZ> corners;
  for (const auto& [x, y] : { std::pair{ 0.f, 0.f }, { 1.f, 0.f }, { 1.f, 1.f }, { 0.f, 1.f } })
    corners.push_back(pcl::PointXYZ(x, y, 0));
  pcl::PolygonMesh polygons;
  pcl::toPCLPointCloud2(corners, polygons.cloud);
  pcl::Vertices quad;
  quad.vertices = { 0, 1, 2, 3 };
  polygons.polygons.push_back(quad);
  const hps::TriangleMesh mesh = hps::toTriangleMesh(polygons);
  ASSERT_EQ(mesh.triangles.size(), 2u);
  EXPECT_NEAR(surfaceArea(mesh), 1.0, 1e-12);
  const auto points = hps::sampleMeshSurface(mesh, 500, 1);
  for (const Eigen::Vector3d& p : points)
    ASSERT_TRUE(p.x() >= 0 && p.x() <= 1 && p.y() >= 0 && p.y() <= 1 && p.z() == 0);

  polygons.polygons[0].vertices = { 0, 1, 4 };
  EXPECT_THROW(hps::toTriangleMesh(polygons), std::invalid_argument);
  pcl::PolygonMesh no_xyz;
  pcl::PointCloud<pcl::Intensity> intensities;
  intensities.push_back(pcl::Intensity());
  pcl::toPCLPointCloud2(intensities, no_xyz.cloud);
  EXPECT_THROW(hps::toTriangleMesh(no_xyz), std::invalid_argument);
}
