#pragma once
/// \file mesh_sampling.h
/// \brief Point clouds sampled from triangle meshes: how the CAD meshes of the shared data
/// (docs/REAL_DATA.md) become clouds to segment.
///
/// A CAD part exported as a mesh is what many users have instead of a scan. Sampling its
/// triangles uniformly by area gives a cloud with the part's faces and edges and, on curved
/// faces, the facets of the tessellation (the chord error acts as a structured noise).
/// No PCL here: STL files are read by PCL (pcl::io::loadPolygonFileSTL) and converted by the
/// caller; OFF, which PCL does not read, is read here.

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace hps {

struct TriangleMesh
{
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles; ///< vertex indices, counter-clockwise
};

/// Points sampled from a mesh when nobody says how many (hps_segment, hps_viewer, hps_node).
constexpr std::size_t kDefaultMeshPoints = 100000;

/// Appends the polygon with these vertex indices as a fan of triangles from its first corner
/// (the polygons of OFF files and of pcl::PolygonMesh; fewer than three corners add none).
void
appendPolygonFan(const std::vector<int>& corners, TriangleMesh& mesh);

/// Reads an ASCII OFF file (`OFF`, the counts `V F E`, V vertex lines, F polygon lines
/// `n i_1 ... i_n`; `#` comments and blank lines skipped). Polygons of more than three
/// vertices are split into a fan of triangles. Throws DatasetFormatError (dataset_readers.h)
/// naming the file and line on a malformed file, an index out of range or a non-finite
/// coordinate.
TriangleMesh
readOffMesh(const std::string& path);

/// Throws std::invalid_argument unless every index is in range, every vertex finite and the
/// total area positive.
void
requireSampleableMesh(const TriangleMesh& mesh);

/// `count` points uniformly distributed over the mesh's surface by area (degenerate triangles
/// get none). The same mesh, count and seed give the same points on every platform (the
/// random numbers are drawn from std::mt19937_64 and mapped to [0, 1) here).
/// \param triangle_of optional out: the triangle each point lies on.
std::vector<Eigen::Vector3d>
sampleMeshSurface(const TriangleMesh& mesh, std::size_t count, std::uint64_t seed,
                  std::vector<std::uint32_t>* triangle_of = nullptr);

} // namespace hps
