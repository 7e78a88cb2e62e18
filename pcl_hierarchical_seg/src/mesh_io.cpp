#include <pcl_hierarchical_seg/core/dataset_readers.h>
#include <pcl_hierarchical_seg/io/mesh_io.h>

#include <pcl/conversions.h>
#include <pcl/io/vtk_lib_io.h>
#include <pcl/point_types.h>

#include <charconv>
#include <filesystem>

namespace hps {

namespace {

TriangleMesh
readStl(const std::string& path)
{
  pcl::PolygonMesh polygons;
  // VTK's reader prints its own errors and returns no points on a bad file.
  if (pcl::io::loadPolygonFileSTL(path, polygons) <= 0 || polygons.polygons.empty())
    throw FileError(path, "not a readable STL mesh (no triangles)");
  try {
    return toTriangleMesh(polygons);
  } catch (const std::invalid_argument& e) {
    throw FileError(path, e.what());
  }
}

} // namespace

TriangleMesh
toTriangleMesh(const pcl::PolygonMesh& polygons)
{
  const auto has = [&](const char* name) {
    for (const pcl::PCLPointField& f : polygons.cloud.fields)
      if (f.name == name)
        return true;
    return false;
  };
  if (!has("x") || !has("y") || !has("z"))
    throw std::invalid_argument("the mesh's cloud has no x y z fields");
  pcl::PointCloud<pcl::PointXYZ> vertices;
  pcl::fromPCLPointCloud2(polygons.cloud, vertices);
  TriangleMesh mesh;
  mesh.vertices.reserve(vertices.size());
  for (const pcl::PointXYZ& v : vertices)
    mesh.vertices.emplace_back(v.x, v.y, v.z);
  for (const pcl::Vertices& polygon : polygons.polygons) {
    for (const std::uint32_t v : polygon.vertices)
      if (v >= mesh.vertices.size())
        throw std::invalid_argument("a polygon's vertex index is out of range");
    appendPolygonFan(std::vector<int>(polygon.vertices.begin(), polygon.vertices.end()), mesh);
  }
  return mesh;
}

std::size_t
meshPointsFromText(const std::string& text)
{
  unsigned long long n = 0; // from_chars: digits only, no sign, no blanks
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), n);
  if (error != std::errc() || end != text.data() + text.size() || n == 0 || n > 100000000ull)
    throw std::invalid_argument("must be a whole number from 1 to 100000000, not '" + text +
                                "'");
  return static_cast<std::size_t>(n);
}

bool
isMeshFile(const std::string& path)
{
  const std::string ext = lowerCaseExtension(path);
  return ext == ".stl" || ext == ".off";
}

TriangleMesh
readTriangleMesh(const std::string& path)
{
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw FileError(path,
                    std::filesystem::exists(path, ec) ? "not a regular file" : "no such file");
  const std::string ext = lowerCaseExtension(path);
  TriangleMesh mesh;
  if (ext == ".stl") {
    mesh = readStl(path);
  } else if (ext == ".off") {
    try {
      mesh = readOffMesh(path);
    } catch (const DatasetFormatError& e) {
      throw FileError(path, e.what() + path.size() + 1); // drop readOffMesh's "path:" prefix
    }
  } else {
    throw FileError(path, "unknown mesh format '" + ext + "' (.stl or .off)");
  }
  try {
    requireSampleableMesh(mesh);
  } catch (const std::invalid_argument& e) {
    throw FileError(path, std::string("the mesh cannot be sampled: ") + e.what());
  }
  return mesh;
}

LoadedCloud
loadMeshAsCloud(const std::string& path, std::size_t count, std::uint64_t seed)
{
  if (count == 0)
    throw FileError(path, "0 points to sample from the mesh");
  const TriangleMesh mesh = readTriangleMesh(path);
  const std::vector<Eigen::Vector3d> samples = sampleMeshSurface(mesh, count, seed);
  LoadedCloud cloud;
  cloud.points.reset(new pcl::PointCloud<pcl::PointXYZ>);
  cloud.points->reserve(samples.size());
  for (const Eigen::Vector3d& p : samples)
    cloud.points->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                          static_cast<float>(p.z())));
  cloud.fields = { "x", "y", "z" };
  cloud.format = lowerCaseExtension(path).substr(1) + " mesh, " + std::to_string(count) +
                 " points sampled";
  cloud.valid_points = samples.size();
  return cloud;
}

LoadedCloud
loadCloudOrMesh(const std::string& path, std::size_t mesh_points)
{
  return isMeshFile(path) ? loadMeshAsCloud(path, mesh_points) : loadCloud(path);
}

} // namespace hps
