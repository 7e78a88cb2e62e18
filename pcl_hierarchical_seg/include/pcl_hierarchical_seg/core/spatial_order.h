#pragma once
/// \file spatial_order.h
/// \brief A Z-order (Morton) ordering of points: points close in space come close in the
/// order, so work done point by point in that order (k-NN queries) reads memory that is
/// already in cache.

#include <pcl_hierarchical_seg/core/point_subset.h>

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace hps {

/// The 63-bit Morton code of p: its cell in a grid of 2^21 cells per axis over the cube of
/// side `cell * (2^21 - 1)` at `lo`, the three cell coordinates' bits interleaved.
std::uint64_t
mortonCode(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, double cell);

/// The point indices 0..N-1 sorted by the Morton code of their points over the points'
/// bounding box (ties by index).
std::vector<PointIndex>
mortonOrder(const std::vector<Eigen::Vector3d>& positions);

/// The order the pipeline processes a cloud in: mortonOrder of its framed positions. Every
/// per-point stage reads its neighbours' data, which this order keeps near in memory (1M
/// points: 24.8 -> 18.5 s end to end, docs/SPEED.md); it depends on the positions alone, so
/// a shuffled input is processed in the same order.
inline std::vector<PointIndex>
processingOrder(const std::vector<Eigen::Vector3d>& framed_positions)
{
  return mortonOrder(framed_positions);
}

/// `values` rearranged: result[i] = values[order[i]] (empty stays empty, for optional
/// per-point arrays such as normals).
template <typename T>
std::vector<T>
gatherInOrder(const std::vector<T>& values, const std::vector<PointIndex>& order)
{
  std::vector<T> out;
  if (values.empty())
    return out;
  out.reserve(order.size());
  for (const PointIndex i : order)
    out.push_back(values[i]);
  return out;
}

/// Every stride-th point of mortonOrder (the first, the (stride+1)-th, ...), in Z-order: an
/// even subsample in space, about as many points of each region as its share of the cloud.
/// \param stride >= 1
std::vector<PointIndex>
zOrderStride(const std::vector<Eigen::Vector3d>& positions, std::size_t stride);

} // namespace hps
