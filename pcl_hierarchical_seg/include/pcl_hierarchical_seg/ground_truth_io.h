#pragma once
/// \file ground_truth_io.h
/// \brief Ground-truth clouds as PCD files: the point type, an atomic writer, a checking
/// reader.
///
/// A ground-truth PCD has the fields
///   x y z normal_x normal_y normal_z   float (F 4): position (mm) and the true outward normal
///                                      (NaN for outliers)
///   label                              uint32 (U 4): patch label 0 .. S-1, 4294967295 for an
///                                      outlier (hps::generator::kOutlierLabel)
///   type                               uint8 (U 1): PrimitiveType code 0 plane, 1 sphere,
///                                      2 cylinder, 3 cone, 4 torus; 255 for an outlier
/// The patches' primitives and roles are in the JSON beside it (generator/model_json.h).

#include <pcl_hierarchical_seg/core/point_subset.h>
#include <pcl_hierarchical_seg/generator/generator.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/register_point_struct.h>

#include <cstdint>
#include <string>
#include <vector>

namespace hps {

/// One point of a ground-truth cloud (see the file comment for the fields).
struct EIGEN_ALIGN16 PointGroundTruth
{
  PCL_ADD_POINT4D;
  PCL_ADD_NORMAL4D;
  std::uint32_t label;
  std::uint8_t type;
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};

/// What readGroundTruthPcd returns: positions and normals (as the core's PointData), labels
/// and types, one entry a point.
struct GroundTruthCloud
{
  PointData points;
  std::vector<std::uint32_t> labels;
  std::vector<std::uint8_t> types;
};

/// The model's points as a cloud of PointGroundTruth (float positions and normals).
pcl::PointCloud<PointGroundTruth>
toGroundTruthCloud(const generator::GeneratedModel& model);

/// Writes the model's points to `path` as PCD (binary unless `binary` is false; ASCII with
/// 9 significant digits, enough to read every float back exactly), through a temporary file
/// renamed over `path`: the file is complete or absent. Throws std::runtime_error on failure.
void
writeGroundTruthPcd(const std::string& path, const generator::GeneratedModel& model,
                    bool binary = true);

/// Reads a ground-truth PCD. Throws std::runtime_error, naming the file and the problem, when
/// it is missing or unreadable, lacks a field, has a field of the wrong type, or holds a type
/// code other than 0-4 and 255.
GroundTruthCloud
readGroundTruthPcd(const std::string& path);

} // namespace hps

POINT_CLOUD_REGISTER_POINT_STRUCT(
    hps::PointGroundTruth,
    (float, x, x)(float, y, y)(float, z, z)(float, normal_x, normal_x)(
        float, normal_y, normal_y)(float, normal_z, normal_z)(std::uint32_t, label,
                                                              label)(std::uint8_t, type, type))
