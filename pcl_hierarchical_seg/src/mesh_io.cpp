#include <pcl_hierarchical_seg/core/dataset_readers.h>
#include <pcl_hierarchical_seg/io/mesh_io.h>

#include <pcl/conversions.h>
#include <pcl/io/vtk_lib_io.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cctype>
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
  pcl::PointCloud<pcl::PointXYZ> vertices;
  pcl::fromPCLPointCloud2(polygons.cloud, vertices);
  TriangleMesh mesh;
  mesh.vertices.reserve(vertices.size());
  for (const pcl::PointXYZ& v : vertices)
    mesh.vertices.emplace_back(v.x, v.y, v.z);
  for (const pcl::Vertices& polygon : polygons.polygons) {
    for (const std::uint32_t v : polygon.vertices)
      if (v >= mesh.vertices.size())
        throw FileError(path, "a polygon's vertex index is out of range");
    for (std::size_t c = 1; c + 1 < polygon.vertices.size(); ++c)
      mesh.triangles.emplace_back(static_cast<int>(polygon.vertices[0]),
                                  static_cast<int>(polygon.vertices[c]),
                                  static_cast<int>(polygon.vertices[c + 1]));
  }
  return mesh;
}

} // namespace

TriangleMesh
readTriangleMesh(const std::string& path)
{
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw FileError(path,
                    std::filesystem::exists(path, ec) ? "not a regular file" : "no such file");
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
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

} // namespace hps
