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

/// Every stride-th point of mortonOrder (the first, the (stride+1)-th, ...), in Z-order: an
/// even subsample in space, about as many points of each region as its share of the cloud.
/// \param stride >= 1
std::vector<PointIndex>
zOrderStride(const std::vector<Eigen::Vector3d>& positions, std::size_t stride);

} // namespace hps
