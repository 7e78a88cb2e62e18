#pragma once
/// \file cloud_io.h
/// \brief Reading point clouds from PCD, PLY and XYZ text files, and writing labelled clouds.
///
/// The reader checks a file before PCL parses it (PCL 1.13's readers crash or allocate
/// without bound on some damaged headers) and turns every problem into one hps::FileError
/// line naming the file and the problem. It reads positions and, when the file has them,
/// normals; every other field is ignored.
///
/// Formats, chosen by the extension (case-insensitive):
///  - .pcd: any point type with single-valued numeric fields x y z (float, double or
///    integer); normal_x normal_y normal_z are the normals. DATA ascii, binary and
///    binary_compressed; organised clouds keep their width and height, NaN points included.
///  - .ply: ASCII or binary, through pcl::io::loadPLYFile; the vertex properties x y z, and
///    nx ny nz for the normals.
///  - .xyz, .txt: one point a line, "x y z" or "x y z nx ny nz", the values separated by
///    spaces, tabs or commas; `#` starts a comment; blank lines are skipped. Every point line
///    has the same number of values (3 or 6).

#include <pcl_hierarchical_seg/io/file_error.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace hps {

/// What loadCloud() read.
struct LoadedCloud
{
  /// Every point of the file, in file order; organised clouds keep width x height. Points
  /// whose coordinates are not finite in the file are NaN here (is_dense is then false).
  pcl::PointCloud<pcl::PointXYZ>::Ptr points;
  /// One normal per point, as stored (not normalised, not oriented); null when the file has
  /// no normals.
  pcl::PointCloud<pcl::Normal>::Ptr normals;
  /// The names of the file's fields (PCD FIELDS, PLY vertex properties, "x y z [nx ny nz]"
  /// for text files), in file order.
  std::vector<std::string> fields;
  /// "pcd ascii", "pcd binary", "pcd binary_compressed", "ply ascii",
  /// "ply binary_little_endian", "ply binary_big_endian" or "xyz".
  std::string format;
  /// Points with finite x, y and z (at least 1: loadCloud rejects a cloud without any).
  std::size_t valid_points = 0;
  /// Valid points whose normal is finite and not zero (0 without normals).
  std::size_t valid_normals = 0;

  bool
  hasNormals() const
  {
    return normals != nullptr;
  }
  /// Whether every valid point has a usable normal.
  bool
  normalsComplete() const
  {
    return hasNormals() && valid_normals == valid_points;
  }
};

/// The extensions loadCloud() reads, lower case with the dot: ".pcd", ".ply", ".xyz", ".txt".
const std::vector<std::string>&
cloudExtensions();

/// The extension of a path, lower case with the dot ("scan.PCD" gives ".pcd"; "" for none).
std::string
lowerCaseExtension(const std::string& path);

/// Reads a point cloud; the format comes from the extension (see the file comment).
/// \throws FileError naming the file and the problem: no such file, not a regular file, an
///         unknown extension, an unreadable or damaged header, a truncated body, no x/y/z
///         fields (or non-numeric or multi-valued ones), a text line with the wrong number of
///         values or a value that is not a number (with its line number), no points, or no
///         point with finite coordinates.
/// PCL's own warnings and errors are silenced while it reads (the verbosity is restored
/// afterwards); the FileError says what went wrong.
LoadedCloud
loadCloud(const std::string& path);

/// Writes a labelled cloud as PCD with the fields x y z (F 4), rgb (PCL's packed colour: F 4
/// in binary files, U 4 in ASCII ones, as PCL's writer does) and label (U 4), which
/// pcl::PointXYZRGBL, PointXYZRGB and PointXYZL read: one
/// point per input point in input order, with the input's width and height. Unassigned
/// points carry the label kUnlabelled (4294967295).
/// \param labels one per point.
/// \param colours one per point, packed 0xRRGGBB; empty: pcl::segmentColour(label), the
///        colours of HierarchicalPrimitiveSegmentation::getColoredCloud() (pcl::GlasbeyLUT,
///        black for unassigned points).
/// \param binary binary PCD (default) or ASCII (9 significant digits: floats read back
///        exactly).
/// The file is written to a temporary next to `path` and renamed over it, so `path` is left
/// untouched on failure, never half-written.
/// \throws std::invalid_argument when labels or colours do not match the points;
///         FileError when the file cannot be written.
void
saveLabelledCloud(const std::string& path, const pcl::PointCloud<pcl::PointXYZ>& points,
                  const std::vector<std::uint32_t>& labels,
                  const std::vector<std::uint32_t>& colours = {}, bool binary = true);

} // namespace hps
