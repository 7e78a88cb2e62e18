#pragma once
/// \file mesh_io.h
/// \brief Triangle meshes from STL and OFF files, to sample point clouds from
/// (core/mesh_sampling.h).
///
/// STL (ASCII or binary) is read by PCL (pcl::io::loadPolygonFileSTL, VTK's reader), OFF
/// (which PCL does not read) by the core's readOffMesh. Polygons are split into triangle
/// fans. Every problem is one hps::FileError naming the file.

#include <pcl_hierarchical_seg/core/mesh_sampling.h>
#include <pcl_hierarchical_seg/io/file_error.h>

#include <string>

namespace hps {

/// The mesh of an .stl or .off file (by the extension, case-insensitive), checked by
/// requireSampleableMesh.
TriangleMesh
readTriangleMesh(const std::string& path);

} // namespace hps
