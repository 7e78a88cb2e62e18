#pragma once
/// \file cluster_statistics.h
/// \brief What a cluster carries through Algorithm 1 so that the cost of a union can be had
/// without a pass over its points: exact plane moments and a bottom-k sample.
///
/// - Plane moments (weight, first and second moments about a reference point inside the
///   cluster) add exactly under union, and give the plane's residual exactly: the least
///   eigenvalue of the weighted covariance (paper section 4.1).
/// - The sample is the `capacity` points of the cluster with the smallest hash of their
///   index (a bottom-k sketch): the sample of a union is the bottom-k of the two samples, so
///   it is a uniform random sample of the union whatever the merge order, and merging costs
///   O(k). While a cluster has at most `capacity` points the sample is the whole cluster.

#include <pcl_hierarchical_seg/core/plane.h>
#include <pcl_hierarchical_seg/core/point_subset.h>

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace hps {

/// Where each point is, as one integer: its coordinates relative to the bounding box,
/// quantised to 2^-20 of the diagonal and interleaved as (x, y, z) in 20 bits each, so that
/// comparing keys compares points lexicographically. The tie-breaks and the samples of
/// Algorithm 1 depend on these keys, not on point indices, so that shuffling the input, or
/// moving and scaling it (up to float round-off), leaves the tree as it is.
std::vector<std::uint64_t>
placeKeys(const std::vector<Eigen::Vector3d>& positions);

/// The rank of a point in bottom-k samples: a hash (SplitMix64) of its place key.
std::uint64_t
sampleRank(std::uint64_t place_key);

struct PlaneMoments
{
  double weight = 0;
  Eigen::Vector3d reference = Eigen::Vector3d::Zero(); ///< a point inside the cluster
  Eigen::Vector3d first = Eigen::Vector3d::Zero();     ///< sum w (p - reference)
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();    ///< sum w (p - reference)(p - ...)^T
  Eigen::Matrix3d normals = Eigen::Matrix3d::Zero();   ///< sum w n n^T (point normals)

  static PlaneMoments
  ofPoint(const Eigen::Vector3d& p, double w,
          const Eigen::Vector3d& n = Eigen::Vector3d::Zero());
  /// The moments of the union (expressed about this cluster's reference).
  PlaneMoments
  merged(const PlaneMoments& other) const;
  /// The same in place: this becomes the union (spreadNormals adds a point's neighbours' so).
  void
  absorb(const PlaneMoments& other);
  /// The weighted covariance about the centroid times the weight: second - first first^T / w.
  Eigen::Matrix3d
  scatter() const;
  /// sum w d^2 to the least-squares plane (0 for fewer than 3 points' worth of spread).
  double
  planeResidual() const;
  /// sum w (d^2 + normal_weight (1 - (n . n_plane)^2)) for the least-squares plane: the
  /// residual with the normal term of ClusteringOptions::normal_weight.
  double
  planeResidual(double normal_weight) const;
  /// The least-squares plane itself (normal: the covariance's least eigenvector, turned to
  /// agree with `normal_hint` when it is not zero).
  Plane
  plane(const Eigen::Vector3d& normal_hint = Eigen::Vector3d::Zero()) const;
};

/// Merges two bottom-k samples (each ascending by rank[point]) into `out`, keeping at most
/// `capacity` entries. `out` must not alias the inputs.
void
mergeSamples(const std::vector<PointIndex>& a, const std::vector<PointIndex>& b,
             const std::vector<std::uint64_t>& rank, std::size_t capacity,
             std::vector<PointIndex>& out);

} // namespace hps
