#pragma once
/// \file mesh_io.h
/// \brief Triangle meshes from STL and OFF files, to sample point clouds from
/// (core/mesh_sampling.h).
///
/// STL (ASCII or binary) is read by PCL (pcl::io::loadPolygonFileSTL, VTK's reader), OFF
/// (which PCL does not read) by the core's readOffMesh. Polygons are split into triangle
/// fans. Every problem is one hps::FileError naming the file.

#include <pcl_hierarchical_seg/core/mesh_sampling.h>
#include <pcl_hierarchical_seg/io/cloud_io.h>
#include <pcl_hierarchical_seg/io/file_error.h>

#include <pcl/PolygonMesh.h>

#include <cstdint>
#include <string>

namespace hps {

/// The mesh of an .stl or .off file (by the extension, case-insensitive), checked by
/// requireSampleableMesh.
TriangleMesh
readTriangleMesh(const std::string& path);

/// A PCL mesh (e.g. from pcl::io::loadPolygonFile) as the core's triangles: its cloud's
/// x y z, its polygons split into fans. Throws std::invalid_argument when the cloud has no
/// x y z or a polygon's index is out of range. With sampleMeshSurface this is what PCL's
/// pcl_mesh_sampling tool does, inside a program.
TriangleMesh
toTriangleMesh(const pcl::PolygonMesh& polygons);

/// A count of points to sample as typed ("--mesh-points 20000", `mesh_points: 20000`): digits
/// only, 1 to 100,000,000. Throws std::invalid_argument saying so.
std::size_t
meshPointsFromText(const std::string& text);

/// Whether the path names a mesh readTriangleMesh() reads (.stl or .off, any case).
bool
isMeshFile(const std::string& path);

/// A mesh file as a cloud for the apps: `count` points sampled by area
/// (sampleMeshSurface, the given seed), no normals; `format` is e.g. "stl mesh, 100000
/// points sampled". Throws FileError as readTriangleMesh, and when `count` is 0.
LoadedCloud
loadMeshAsCloud(const std::string& path, std::size_t count, std::uint64_t seed = 1);

/// The input of the apps and the node: a mesh (isMeshFile) sampled at `mesh_points` points by
/// loadMeshAsCloud, any other file read by loadCloud.
LoadedCloud
loadCloudOrMesh(const std::string& path, std::size_t mesh_points = kDefaultMeshPoints);

} // namespace hps
