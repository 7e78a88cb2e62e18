#pragma once
/// \file point_subset.h
/// \brief The per-point data the algorithmic core works on, and non-owning views of subsets.
///
/// The core never sees PCL point types: the PCL adapters gather a cloud into a
/// PointData (in double, relative to the cloud centroid, see normalised_frame.h) and
/// hand out PointSubset views. A fit reads a subset through its index array, so the
/// clustering can fit many small unions without copying points or allocating.

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace hps {

/// Index of a point in a PointData (32 bits: 4 billion points is enough, and it halves
/// the memory of every neighbour list and cluster).
using PointIndex = std::uint32_t;

/// Per-point arrays of one cloud. All arrays that are not empty have positions.size() entries.
struct PointData
{
  /// Point positions.
  std::vector<Eigen::Vector3d> positions;
  /// Unit normals, consistently oriented (empty when not known).
  std::vector<Eigen::Vector3d> normals;
  /// Point weights, mean 1 (splat areas, paper section 4); empty means every weight is 1.
  std::vector<double> weights;
  /// Signed principal curvatures (k1 <= k2) in 1/length, positive where the surface bends
  /// away from its normal (a sphere with outward normals has (1/R, 1/R)); empty when not known.
  std::vector<Eigen::Vector2d> curvatures;

  std::size_t
  size() const
  {
    return positions.size();
  }
};

/// A non-owning view of some points of a PointData: either the index list
/// [indices, indices + size) or, when indices is null, the first `size` points.
/// Copy it freely; it holds pointers only.
struct PointSubset
{
  const Eigen::Vector3d* positions = nullptr;
  const Eigen::Vector3d* normals = nullptr;    ///< null when not known
  const double* weights = nullptr;             ///< null means every weight is 1
  const Eigen::Vector2d* curvatures = nullptr; ///< null when not known
  const PointIndex* indices = nullptr;         ///< null means 0 .. size-1
  std::size_t size = 0;

  /// The whole of `data`.
  static PointSubset
  all(const PointData& data)
  {
    return of(data, nullptr, data.size());
  }

  /// The points of `data` listed in [indices, indices + count).
  static PointSubset
  of(const PointData& data, const PointIndex* indices, std::size_t count)
  {
    PointSubset s;
    s.positions = data.positions.data();
    s.normals = data.normals.empty() ? nullptr : data.normals.data();
    s.weights = data.weights.empty() ? nullptr : data.weights.data();
    s.curvatures = data.curvatures.empty() ? nullptr : data.curvatures.data();
    s.indices = indices;
    s.size = count;
    return s;
  }

  /// The same arrays, another index list.
  PointSubset
  withIndices(const PointIndex* idx, std::size_t count) const
  {
    PointSubset s = *this;
    s.indices = idx;
    s.size = count;
    return s;
  }

  std::size_t
  index(std::size_t i) const
  {
    return indices ? indices[i] : i;
  }
  const Eigen::Vector3d&
  position(std::size_t i) const
  {
    return positions[index(i)];
  }
  const Eigen::Vector3d&
  normal(std::size_t i) const
  {
    return normals[index(i)];
  }
  double
  weight(std::size_t i) const
  {
    return weights ? weights[index(i)] : 1.0;
  }
  const Eigen::Vector2d&
  curvature(std::size_t i) const
  {
    return curvatures[index(i)];
  }
  bool
  hasNormals() const
  {
    return normals != nullptr;
  }
  bool
  hasCurvatures() const
  {
    return curvatures != nullptr;
  }
};

/// At most `count` of the `size` indices at `points`, evenly spaced (a stride sample for a
/// fit); empty when `count` is 0 or all of them would be taken.
inline std::vector<PointIndex>
evenStride(const PointIndex* points, std::size_t size, std::size_t count)
{
  std::vector<PointIndex> out;
  if (count == 0 || size <= count)
    return out;
  out.reserve(count);
  const double step = static_cast<double>(size) / static_cast<double>(count);
  for (std::size_t i = 0; i < count; ++i)
    out.push_back(points[static_cast<std::size_t>(static_cast<double>(i) * step)]);
  return out;
}

} // namespace hps
