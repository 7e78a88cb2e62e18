// Tests of the cloud reader and the labelled-cloud writer (io/cloud_io.h): every format on
// files written here (PCD binary, compressed and ASCII; PLY ASCII and binary, with and
// without normals; XYZ text with commas, comments and CRLF), organised clouds with NaNs,
// non-float fields, every error case (the message names the file and the problem), and the
// writer's fields, order, colours and atomicity.
#include <pcl_hierarchical_seg/io/cloud_io.h>

#include <pcl/PCLPointCloud2.h>
#include <pcl/common/colors.h>
#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "temp_dir.h"

namespace {

using hps::FileError;
using hps::loadCloud;
using hps::LoadedCloud;
using hps_test::TempDir;

/// A small cloud with normals, values that floats hold exactly and some that they round.
pcl::PointCloud<pcl::PointNormal>
sampleCloud(std::size_t n = 50)
{
  pcl::PointCloud<pcl::PointNormal> cloud;
  for (std::size_t i = 0; i < n; ++i) {
    pcl::PointNormal p;
    const float t = static_cast<float>(i);
    p.x = 0.1f * t - 2.f;
    p.y = std::sin(t) * 100.f;
    p.z = 1e-3f * t * t;
    const Eigen::Vector3f normal = Eigen::Vector3f(std::cos(t), std::sin(t), 0.5f).normalized();
    p.normal_x = normal.x();
    p.normal_y = normal.y();
    p.normal_z = normal.z();
    p.curvature = 0;
    cloud.push_back(p);
  }
  return cloud;
}

void
expectSamePoints(const pcl::PointCloud<pcl::PointNormal>& expected, const LoadedCloud& got,
                 bool normals)
{
  ASSERT_TRUE(got.points);
  ASSERT_EQ(got.points->size(), expected.size());
  EXPECT_EQ(got.valid_points, expected.size());
  EXPECT_EQ(got.hasNormals(), normals);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ((*got.points)[i].x, expected[i].x) << i;
    EXPECT_EQ((*got.points)[i].y, expected[i].y) << i;
    EXPECT_EQ((*got.points)[i].z, expected[i].z) << i;
    if (normals) {
      EXPECT_EQ((*got.normals)[i].normal_x, expected[i].normal_x) << i;
      EXPECT_EQ((*got.normals)[i].normal_y, expected[i].normal_y) << i;
      EXPECT_EQ((*got.normals)[i].normal_z, expected[i].normal_z) << i;
    }
  }
  if (normals) {
    EXPECT_EQ(got.valid_normals, expected.size());
    EXPECT_TRUE(got.normalsComplete());
  }
}

/// loadCloud(path) throws a FileError naming the file, with `problem` in its message.
void
expectLoadError(const std::string& path, const std::string& problem)
{
  try {
    loadCloud(path);
    ADD_FAILURE() << "no error for " << path << " (expected '" << problem << "')";
  } catch (const FileError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find(path + ": "), std::string::npos) << e.what();
    EXPECT_NE(e.problem().find(problem), std::string::npos)
        << "message: '" << e.what() << "', expected to contain '" << problem << "'";
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "not one line";
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a FileError for " << path << ": " << e.what();
  }
}

std::string
pcdHeader(const std::string& fields, const std::string& size, const std::string& type,
          std::size_t points, const std::string& data)
{
  return "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS " + fields +
         "\nSIZE " + size + "\nTYPE " + type + "\nCOUNT " +
         [&] {
           std::string c;
           for (std::size_t i = 0, n = std::count(fields.begin(), fields.end(), ' ') + 1; i < n;
                ++i)
             c += i ? " 1" : "1";
           return c;
         }() +
         "\nWIDTH " + std::to_string(points) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
         std::to_string(points) + "\nDATA " + data + "\n";
}

// ---- PCD --------------------------------------------------------------------------------

TEST(CloudIoPcd, BinaryCompressedAndAsciiWithNormals)
{
  TempDir dir;
  const auto cloud = sampleCloud();
  pcl::PCDWriter writer;
  ASSERT_EQ(writer.writeBinary(dir.file("b.pcd"), cloud), 0);
  ASSERT_EQ(writer.writeBinaryCompressed(dir.file("c.pcd"), cloud), 0);
  ASSERT_EQ(writer.writeASCII(dir.file("a.pcd"), cloud, 9), 0);
  const LoadedCloud b = loadCloud(dir.file("b.pcd"));
  const LoadedCloud c = loadCloud(dir.file("c.pcd"));
  const LoadedCloud a = loadCloud(dir.file("a.pcd"));
  expectSamePoints(cloud, b, true);
  expectSamePoints(cloud, c, true);
  expectSamePoints(cloud, a, true);
  EXPECT_EQ(b.format, "pcd binary");
  EXPECT_EQ(c.format, "pcd binary_compressed");
  EXPECT_EQ(a.format, "pcd ascii");
  const std::vector<std::string> fields = { "x",        "y",        "z",        "normal_x",
                                            "normal_y", "normal_z", "curvature" };
  EXPECT_EQ(b.fields, fields);
  EXPECT_EQ(a.fields, fields);
  EXPECT_TRUE(b.points->is_dense);
}

TEST(CloudIoPcd, PositionsOnlyAndOtherPointTypes)
{
  TempDir dir;
  pcl::PointCloud<pcl::PointXYZRGBL> rgbl;
  for (int i = 0; i < 20; ++i) {
    pcl::PointXYZRGBL p;
    p.x = static_cast<float>(i);
    p.y = 2.f * static_cast<float>(i);
    p.z = -1.f;
    p.rgba = 0xFF102030u;
    p.label = static_cast<std::uint32_t>(i % 3);
    rgbl.push_back(p);
  }
  ASSERT_EQ(pcl::io::savePCDFileBinary(dir.file("rgbl.pcd"), rgbl), 0);
  const LoadedCloud got = loadCloud(dir.file("rgbl.pcd"));
  EXPECT_FALSE(got.hasNormals());
  EXPECT_EQ(got.valid_normals, 0u);
  EXPECT_FALSE(got.normalsComplete());
  ASSERT_EQ(got.points->size(), 20u);
  EXPECT_EQ((*got.points)[7].x, 7.f);
  EXPECT_EQ((*got.points)[7].y, 14.f);
  EXPECT_EQ((*got.points)[7].z, -1.f);
}

TEST(CloudIoPcd, DoubleAndIntegerCoordinates)
{
  TempDir dir;
  // ASCII with F 8 coordinates and an integer field between them.
  const std::string ascii = pcdHeader("x y i z", "8 8 2 8", "F F I F", 3, "ascii") +
                            "1.25 2.5 7 -3\n0.1 0.2 -5 0.3\n1e3 -1e-3 0 4\n";
  const LoadedCloud a = loadCloud(dir.write("double.pcd", ascii));
  ASSERT_EQ(a.points->size(), 3u);
  EXPECT_EQ((*a.points)[0].x, 1.25f);
  EXPECT_EQ((*a.points)[1].x, 0.1f);
  EXPECT_EQ((*a.points)[2].x, 1000.f);
  EXPECT_EQ((*a.points)[2].z, 4.f);
  // Binary with int16 coordinates.
  std::string binary = pcdHeader("x y z", "2 2 2", "I I I", 2, "binary");
  const std::int16_t values[6] = { 1, -2, 3, 400, 500, -600 };
  binary.append(reinterpret_cast<const char*>(values), sizeof values);
  const LoadedCloud b = loadCloud(dir.write("int16.pcd", binary));
  ASSERT_EQ(b.points->size(), 2u);
  EXPECT_EQ((*b.points)[0].y, -2.f);
  EXPECT_EQ((*b.points)[1].z, -600.f);
}

TEST(CloudIoPcd, OrganisedCloudWithNaNs)
{
  TempDir dir;
  pcl::PointCloud<pcl::PointXYZ> cloud(4, 3);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < cloud.size(); ++i)
    cloud[i] = pcl::PointXYZ(static_cast<float>(i), 1.f, 2.f);
  cloud[1] = pcl::PointXYZ(nan, nan, nan);
  cloud[6].z = nan;
  cloud.is_dense = false;
  for (const bool binary : { true, false }) {
    const std::string path = dir.file(binary ? "org_b.pcd" : "org_a.pcd");
    ASSERT_EQ(binary ? pcl::io::savePCDFileBinary(path, cloud)
                     : pcl::io::savePCDFileASCII(path, cloud),
              0);
    const LoadedCloud got = loadCloud(path);
    EXPECT_EQ(got.points->width, 4u);
    EXPECT_EQ(got.points->height, 3u);
    EXPECT_EQ(got.valid_points, 10u);
    EXPECT_FALSE(got.points->is_dense);
    EXPECT_TRUE(std::isnan((*got.points)[1].x));
    EXPECT_TRUE(std::isnan((*got.points)[6].z));
    EXPECT_EQ((*got.points)[11].x, 11.f);
  }
}

TEST(CloudIoPcd, NormalsWithNaNsAreCounted)
{
  TempDir dir;
  auto cloud = sampleCloud(10);
  cloud[3].normal_x = std::numeric_limits<float>::quiet_NaN();
  cloud[4].normal_x = cloud[4].normal_y = cloud[4].normal_z = 0;
  ASSERT_EQ(pcl::io::savePCDFileBinary(dir.file("n.pcd"), cloud), 0);
  const LoadedCloud got = loadCloud(dir.file("n.pcd"));
  EXPECT_TRUE(got.hasNormals());
  EXPECT_EQ(got.valid_points, 10u);
  EXPECT_EQ(got.valid_normals, 8u);
  EXPECT_FALSE(got.normalsComplete());
}

TEST(CloudIoPcd, UpperCaseExtension)
{
  TempDir dir;
  const auto cloud = sampleCloud(5);
  ASSERT_EQ(pcl::io::savePCDFileBinary(dir.file("UP.PCD"), cloud), 0);
  expectSamePoints(cloud, loadCloud(dir.file("UP.PCD")), true);
}

TEST(CloudIoPcd, DamagedFiles)
{
  TempDir dir;
  const auto cloud = sampleCloud(100);
  pcl::PCDWriter writer;
  ASSERT_EQ(writer.writeBinary(dir.file("good_b.pcd"), cloud), 0);
  ASSERT_EQ(writer.writeBinaryCompressed(dir.file("good_c.pcd"), cloud), 0);
  ASSERT_EQ(writer.writeASCII(dir.file("good_a.pcd"), cloud, 9), 0);
  const std::string b = hps_test::readBytes(dir.file("good_b.pcd"));
  const std::string c = hps_test::readBytes(dir.file("good_c.pcd"));
  const std::string a = hps_test::readBytes(dir.file("good_a.pcd"));

  expectLoadError(dir.write("empty.pcd", ""), "empty");
  expectLoadError(dir.write("text.pcd", "hello world\nthis is not a cloud\n"),
                  "not a PCD file");
  expectLoadError(dir.write("binary_junk.pcd", std::string("\x01\x00\x02\xff", 4)),
                  "not a PCD file");
  expectLoadError(dir.write("trunc_b.pcd", b.substr(0, b.size() - 10)), "truncated");
  expectLoadError(dir.write("trunc_c.pcd", c.substr(0, c.size() - 10)), "truncated");
  expectLoadError(dir.write("trunc_c_sizes.pcd", c.substr(0, c.find("DATA") + 24)),
                  "truncated");
  expectLoadError(dir.write("trunc_a.pcd", a.substr(0, a.size() / 2)), "truncated");
  expectLoadError(dir.write("header_only.pcd", b.substr(0, b.find("DATA"))), "no DATA");
  // A damaged compressed body (the bytes after the two sizes) and damaged sizes.
  std::string damaged = c;
  const std::size_t body = c.find("binary_compressed\n") + 18;
  for (std::size_t i = body + 8; i < damaged.size(); ++i)
    damaged[i] = static_cast<char>(0xFF);
  expectLoadError(dir.write("corrupt_c.pcd", damaged), "PCL cannot read");
  std::string bad_size = c;
  bad_size[body + 4] = static_cast<char>(bad_size[body + 4] + 1);
  expectLoadError(dir.write("corrupt_size.pcd", bad_size), "corrupt compressed body");
  // Header values.
  auto replace = [](std::string s, const std::string& from, const std::string& to) {
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  expectLoadError(dir.write("huge.pcd", replace(b, "POINTS 100", "POINTS 100000000000")),
                  "WIDTH x HEIGHT");
  expectLoadError(dir.write("huge2.pcd", replace(replace(b, "POINTS 100", "POINTS 100000000"),
                                                 "WIDTH 100", "WIDTH 100000000")),
                  "truncated");
  expectLoadError(dir.write("mismatch.pcd", replace(b, "WIDTH 100", "WIDTH 99")),
                  "is not POINTS");
  expectLoadError(dir.write("bad_size.pcd", replace(b, "SIZE 4", "SIZE 3")), "SIZE");
  expectLoadError(dir.write("bad_type.pcd", replace(b, "TYPE F", "TYPE Q")), "TYPE");
  expectLoadError(dir.write("bad_data.pcd", replace(b, "DATA binary", "DATA zipped")), "DATA");
  expectLoadError(dir.write("bad_width.pcd", replace(b, "WIDTH 100", "WIDTH many")),
                  "not a whole number");
  expectLoadError(
      dir.write("unknown_entry.pcd", replace(b, "VIEWPOINT 0 0 0 1 0 0 0", "COLOUR red")),
      "unknown header entry");
  expectLoadError(dir.write("zero.pcd", pcdHeader("x y z", "4 4 4", "F F F", 0, "binary")),
                  "no points");
}

TEST(CloudIoPcd, BadFields)
{
  TempDir dir;
  expectLoadError(dir.write("no_z.pcd", pcdHeader("x y", "4 4", "F F", 1, "ascii") + "1 2\n"),
                  "no field 'z'");
  std::string counted = pcdHeader("x y z", "4 4 4", "F F F", 1, "ascii");
  counted.replace(counted.find("COUNT 1 1 1"), 11, "COUNT 3 1 1");
  expectLoadError(dir.write("count.pcd", counted + "1 2 3 4 5\n"), "COUNT 3");
  expectLoadError(dir.write("values.pcd",
                            pcdHeader("x y z", "4 4 4", "F F F", 2, "ascii") + "1 2 3\n1 2\n"),
                  "line 13: 2 values, expected 3");
  expectLoadError(dir.write("nonnum.pcd", pcdHeader("x y z", "4 4 4", "F F F", 2, "ascii") +
                                              "1 2 3\n1 abc 3\n"),
                  "line 13: 'abc' is not a number");
  expectLoadError(dir.write("nan.pcd", pcdHeader("x y z", "4 4 4", "F F F", 2, "ascii") +
                                           "nan nan nan\nnan 1 2\n"),
                  "none of its 2 points has finite x, y and z");
}

// ---- PLY --------------------------------------------------------------------------------

TEST(CloudIoPly, AsciiAndBinaryWithAndWithoutNormals)
{
  TempDir dir;
  const auto cloud = sampleCloud();
  pcl::PointCloud<pcl::PointXYZ> xyz;
  pcl::copyPointCloud(cloud, xyz);
  pcl::PLYWriter writer;
  ASSERT_EQ(writer.write(dir.file("n_a.ply"), cloud, false, false), 0);
  ASSERT_EQ(writer.write(dir.file("n_b.ply"), cloud, true, false), 0);
  ASSERT_EQ(writer.write(dir.file("p_a.ply"), xyz, false, false), 0);
  ASSERT_EQ(writer.write(dir.file("p_b.ply"), xyz, true, false), 0);
  const LoadedCloud na = loadCloud(dir.file("n_a.ply"));
  const LoadedCloud nb = loadCloud(dir.file("n_b.ply"));
  EXPECT_EQ(na.format, "ply ascii");
  EXPECT_EQ(nb.format, "ply binary_little_endian");
  expectSamePoints(cloud, nb, true);
  // PCL's ASCII PLY writer prints 6 significant digits: compare with a tolerance.
  ASSERT_EQ(na.points->size(), cloud.size());
  ASSERT_TRUE(na.hasNormals());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    EXPECT_NEAR((*na.points)[i].y, cloud[i].y, 1e-3f);
    EXPECT_NEAR((*na.normals)[i].normal_z, cloud[i].normal_z, 1e-5f);
  }
  EXPECT_NE(std::find(nb.fields.begin(), nb.fields.end(), "nx"), nb.fields.end());
  const LoadedCloud pa = loadCloud(dir.file("p_a.ply"));
  const LoadedCloud pb = loadCloud(dir.file("p_b.ply"));
  EXPECT_FALSE(pa.hasNormals());
  EXPECT_FALSE(pb.hasNormals());
  EXPECT_EQ(pb.points->size(), cloud.size());
  EXPECT_EQ((*pb.points)[9].z, cloud[9].z);
}

TEST(CloudIoPly, HandWrittenWithDoublesAndFaces)
{
  TempDir dir;
  const std::string ply =
      "ply\r\nformat ascii 1.0\r\ncomment made by hand\r\nelement vertex "
      "3\r\nproperty double x\r\nproperty double y\r\nproperty double "
      "z\r\nproperty uchar red\r\nelement face 1\r\nproperty list uchar int "
      "vertex_indices\r\nend_header\r\n0 0 0 255\r\n1.5 0 0 0\r\n0 "
      "2.5 0 10\r\n3 0 1 2\r\n";
  const LoadedCloud got = loadCloud(dir.write("mesh.ply", ply));
  ASSERT_EQ(got.points->size(), 3u);
  EXPECT_EQ((*got.points)[1].x, 1.5f);
  EXPECT_EQ((*got.points)[2].y, 2.5f);
  EXPECT_FALSE(got.hasNormals());
}

TEST(CloudIoPly, DamagedFiles)
{
  TempDir dir;
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float "
                           "x\nproperty float y\nproperty float z\nend_header\n";
  expectLoadError(dir.write("empty.ply", ""), "empty");
  expectLoadError(dir.write("text.ply", "hello\n"), "not a PLY file");
  expectLoadError(dir.write("noend.ply", "ply\nformat ascii 1.0\nelement vertex 3\n"),
                  "end_header");
  expectLoadError(dir.write("trunc.ply", head + "0 0 0\n1 0 0\n"), "truncated");
  expectLoadError(dir.write("nonnum.ply", head + "0 0 0\n1 abc 0\n0 1 0\n"),
                  "line 9: 'abc' is not a number");
  expectLoadError(dir.write("count.ply", head + "0 0 0\n1 0\n0 1 0\n"), "line 9: 2 values");
  std::string huge = head;
  huge.replace(huge.find("vertex 3"), 8, "vertex 99999999999");
  expectLoadError(dir.write("huge.ply", huge + "0 0 0\n"), "truncated");
  expectLoadError(dir.write("noxyz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty "
                                         "float a\nend_header\n1\n"),
                  "no vertex property 'x'");
  expectLoadError(dir.write("novertex.ply", "ply\nformat ascii 1.0\nelement face 0\nproperty "
                                            "list uchar int vertex_indices\nend_header\n"),
                  "no vertex element");
  expectLoadError(dir.write("zero.ply",
                            "ply\nformat ascii 1.0\nelement vertex 0\nproperty float "
                            "x\nproperty float y\nproperty float z\nend_header\n"),
                  "no points");
  expectLoadError(dir.write("format.ply", "ply\nformat zip 1.0\nend_header\n"), "format");
  std::string binary = "ply\nformat binary_little_endian 1.0\nelement vertex 1000\nproperty "
                       "float x\nproperty float y\nproperty float z\nend_header\n";
  binary += std::string(100, '\x01');
  expectLoadError(dir.write("trunc_b.ply", binary), "truncated");
}

// ---- XYZ --------------------------------------------------------------------------------

TEST(CloudIoXyz, SeparatorsCommentsAndNormals)
{
  TempDir dir;
  const LoadedCloud plain =
      loadCloud(dir.write("plain.xyz", "# a comment\n\n1 2 3\n4\t5   6\r\n+7,8 , 9 # trailing\n"
                                       "1e-3,-2.5E2,0\n   \n"));
  ASSERT_EQ(plain.points->size(), 4u);
  EXPECT_FALSE(plain.hasNormals());
  EXPECT_EQ(plain.format, "xyz");
  EXPECT_EQ((*plain.points)[1].y, 5.f);
  EXPECT_EQ((*plain.points)[2].x, 7.f);
  EXPECT_EQ((*plain.points)[2].z, 9.f);
  EXPECT_EQ((*plain.points)[3].y, -250.f);
  EXPECT_EQ(plain.fields, (std::vector<std::string>{ "x", "y", "z" }));

  const LoadedCloud normals =
      loadCloud(dir.write("n.txt", "0,0,0,0,0,1\n1,0,0,0,0,1\n0 1 0 0 0 -1\n"));
  ASSERT_TRUE(normals.hasNormals());
  EXPECT_EQ((*normals.normals)[2].normal_z, -1.f);
  EXPECT_EQ(normals.fields.size(), 6u);
  EXPECT_TRUE(normals.normalsComplete());
  // NaN points are kept (and counted out).
  const LoadedCloud with_nan = loadCloud(dir.write("nan.xyz", "nan nan nan\n1 2 3\n"));
  EXPECT_EQ(with_nan.points->size(), 2u);
  EXPECT_EQ(with_nan.valid_points, 1u);
}

TEST(CloudIoXyz, BadLines)
{
  TempDir dir;
  expectLoadError(dir.write("four.xyz", "# header\n1 2 3 4\n"),
                  "line 2: 4 values; expected 3 (x y z) or 6");
  expectLoadError(dir.write("mixed.xyz", "1 2 3\n4 5 6\n\n1 2 3 4 5 6\n"),
                  "line 4: 6 values, but line 1 has 3");
  expectLoadError(dir.write("word.xyz", "1 2 3\n1 two 3\n"), "line 2: 'two' is not a number");
  expectLoadError(dir.write("comma.xyz", "1,,2,3\n"), "line 1: a comma with no value");
  expectLoadError(dir.write("lead.xyz", ",1,2,3\n"), "line 1: a comma with no value");
  expectLoadError(dir.write("trail.xyz", "1,2,3,\n"), "line 1: a comma with no value");
  expectLoadError(dir.write("only_comments.xyz", "# nothing\n\n#\n"), "no points");
  expectLoadError(dir.write("range.xyz", "1 2 1e300\n"), "out of the float range");
  expectLoadError(dir.write("allnan.xyz", "nan 1 2\n1 inf 2\n"), "none of its 2 points");
  expectLoadError(dir.write("empty.txt", ""), "empty");
  expectLoadError(dir.write("binary.xyz", std::string("\x7f"
                                                      "ELF\x02\x01",
                                                      6)),
                  "1 value; expected 3");
}

// ---- files and names --------------------------------------------------------------------

TEST(CloudIoFiles, MissingUnknownAndDirectories)
{
  TempDir dir;
  expectLoadError(dir.file("missing.pcd"), "no such file");
  expectLoadError(dir.write("cloud.las", "LASF"), "unknown extension '.las'");
  expectLoadError(dir.write("cloud", "1 2 3\n"), "no extension");
  std::filesystem::create_directory(dir.file("folder.pcd"));
  expectLoadError(dir.file("folder.pcd"), "directory");
  EXPECT_THROW(loadCloud(""), FileError);
  EXPECT_EQ(hps::cloudExtensions().size(), 4u);
}

TEST(CloudIoFiles, PclVerbosityIsRestored)
{
  TempDir dir;
  pcl::console::setVerbosityLevel(pcl::console::L_WARN);
  // Sizes that pass our checks, garbage that PCL's decompression rejects.
  std::string file = pcdHeader("x y z", "4 4 4", "F F F", 9, "binary_compressed");
  const std::uint32_t sizes[2] = { 32, 9 * 12 };
  file.append(reinterpret_cast<const char*>(sizes), sizeof sizes);
  file += std::string(32, '\xff');
  expectLoadError(dir.write("bad.pcd", file), "PCL cannot read");
  EXPECT_EQ(pcl::console::getVerbosityLevel(), pcl::console::L_WARN);
  pcl::console::setVerbosityLevel(pcl::console::L_INFO);
}

// ---- the labelled cloud -----------------------------------------------------------------

TEST(CloudIoLabelled, FieldsOrderLabelsAndColours)
{
  TempDir dir;
  pcl::PointCloud<pcl::PointXYZ> points;
  for (int i = 0; i < 30; ++i)
    points.push_back(pcl::PointXYZ(0.1f * static_cast<float>(i), 1.f / (1.f + i), -3.f));
  points[4].x = std::numeric_limits<float>::quiet_NaN();
  std::vector<std::uint32_t> labels(30);
  for (std::size_t i = 0; i < 30; ++i)
    labels[i] = static_cast<std::uint32_t>(i % 4);
  labels[4] = 0xFFFFFFFFu;
  for (const bool binary : { true, false }) {
    const std::string path = dir.file(binary ? "lab_b.pcd" : "lab_a.pcd");
    hps::saveLabelledCloud(path, points, labels, {}, binary);
    const std::string bytes = hps_test::readBytes(path);
    EXPECT_NE(bytes.find("\nFIELDS x y z rgb label\n"), std::string::npos);
    EXPECT_NE(bytes.find("\nSIZE 4 4 4 4 4\n"), std::string::npos);
    // PCL's ASCII writer types the packed colour U 4 (it prints it as an integer).
    EXPECT_NE(bytes.find(binary ? "\nTYPE F F F F U\n" : "\nTYPE F F F U U\n"),
              std::string::npos);
    EXPECT_NE(bytes.find("\nPOINTS 30\n"), std::string::npos);
    EXPECT_NE(bytes.find(binary ? "\nDATA binary\n" : "\nDATA ascii\n"), std::string::npos);
    if (binary) { // exactly the points after the header, nothing more
      EXPECT_EQ(bytes.size() - (bytes.find("\nDATA binary\n") + 13), 30u * 20u);
    }
    pcl::PointCloud<pcl::PointXYZRGBL> back;
    ASSERT_EQ(pcl::io::loadPCDFile(path, back), 0);
    ASSERT_EQ(back.size(), 30u);
    for (std::size_t i = 0; i < 30; ++i) {
      EXPECT_EQ(back[i].label, labels[i]);
      if (i == 4) {
        EXPECT_TRUE(std::isnan(back[i].x));
        EXPECT_EQ(back[i].r + back[i].g + back[i].b, 0) << "unlabelled points are black";
        continue;
      }
      EXPECT_EQ(back[i].x, points[i].x) << i;
      EXPECT_EQ(back[i].y, points[i].y) << i;
      const pcl::RGB c = pcl::GlasbeyLUT::at(labels[i]);
      EXPECT_EQ(back[i].r, c.r);
      EXPECT_EQ(back[i].g, c.g);
      EXPECT_EQ(back[i].b, c.b);
    }
    // And our own reader takes it back.
    const LoadedCloud again = loadCloud(path);
    EXPECT_EQ(again.points->size(), 30u);
    EXPECT_EQ(again.valid_points, 29u);
  }
}

TEST(CloudIoLabelled, GivenColoursAndOrganisedClouds)
{
  TempDir dir;
  pcl::PointCloud<pcl::PointXYZ> points(3, 2);
  for (std::size_t i = 0; i < points.size(); ++i)
    points[i] = pcl::PointXYZ(static_cast<float>(i), 0, 0);
  const std::vector<std::uint32_t> labels = { 0, 1, 2, 3, 4, 5 };
  const std::vector<std::uint32_t> colours = {
    0x102030, 0xFFFFFF, 0, 0x00FF00, 0xFF, 0xABCDEF
  };
  hps::saveLabelledCloud(dir.file("org.pcd"), points, labels, colours);
  pcl::PointCloud<pcl::PointXYZRGB> back;
  ASSERT_EQ(pcl::io::loadPCDFile(dir.file("org.pcd"), back), 0);
  EXPECT_EQ(back.width, 3u);
  EXPECT_EQ(back.height, 2u);
  for (std::size_t i = 0; i < 6; ++i)
    EXPECT_EQ(back[i].rgba & 0xFFFFFFu, colours[i]);
}

TEST(CloudIoLabelled, MisuseAndAtomicity)
{
  TempDir dir;
  pcl::PointCloud<pcl::PointXYZ> points;
  points.push_back(pcl::PointXYZ(1, 2, 3));
  EXPECT_THROW(hps::saveLabelledCloud(dir.file("x.pcd"), points, {}), std::invalid_argument);
  EXPECT_THROW(hps::saveLabelledCloud(dir.file("x.pcd"), points, { 0 }, { 1, 2 }),
               std::invalid_argument);
  try {
    hps::saveLabelledCloud(dir.file("no/such/dir/x.pcd"), points, { 0 });
    ADD_FAILURE() << "wrote into a missing directory";
  } catch (const FileError& e) {
    EXPECT_EQ(e.file(), dir.file("no/such/dir/x.pcd"));
    EXPECT_NE(e.problem().find("no such directory"), std::string::npos) << e.what();
  }
  // An existing file is replaced whole; nothing else is left in the directory.
  const std::string path = dir.write("out.pcd", "old contents");
  hps::saveLabelledCloud(path, points, { 7 });
  EXPECT_EQ(dir.entries(), std::vector<std::string>{ "out.pcd" });
  EXPECT_EQ(loadCloud(path).points->size(), 1u);
  // A directory in the way: an error, and it is left as it was.
  std::filesystem::create_directory(dir.file("d.pcd"));
  EXPECT_THROW(hps::saveLabelledCloud(dir.file("d.pcd"), points, { 0 }), FileError);
  EXPECT_TRUE(std::filesystem::is_directory(dir.file("d.pcd")));
  EXPECT_EQ(dir.entries().size(), 2u);
}

} // namespace
