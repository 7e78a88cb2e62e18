#pragma once
/// \file geometry_subsample.h
/// \brief An even subsample of a cloud's per-point geometry, and labels spread from it back
/// to every point (beyond the paper).
///
/// The provisional segmentation whose primitives give the normals (primitive_normals.h)
/// only needs each face's primitive and roughly where the face ends: on a million points it
/// cost half the run (docs/SPEED.md). On a subsample it costs what the subsample costs, and
/// one nearest-primitive pass over the whole cloud puts the boundaries back where the full
/// resolution has them.

#include <pcl_hierarchical_seg/core/point_subset.h>
#include <pcl_hierarchical_seg/core/segmentation_pipeline.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace hps {

/// The geometry of some points of a cloud, with their own graph U and spacing.
struct GeometrySubsample
{
  /// Positions, normals, curvatures, weights, plane and quadric residuals are the chosen
  /// points' own (estimated on the whole cloud, so no worse for the subsample); the graph and
  /// the spacing are the subsample's; the noise level is the cloud's.
  PointGeometry geometry;
  std::vector<PointIndex> chosen; ///< the cloud's index of each subsample point, ascending
};

/// Every m-th point in Z-order (spatial_order.h), m the smallest stride that leaves at most
/// `max_points`: about as many points of each region as its share of the cloud, so uneven
/// density stays uneven in proportion. The chosen points do not depend on the cloud's scale
/// or offset (the Z-order is over its bounding box).
/// \param k_graph neighbours of the subsample's graph U (SegmentationParameters::k_graph)
/// \throws std::invalid_argument if max_points < 2 or the geometry is empty.
GeometrySubsample
subsampleGeometry(const PointGeometry& geometry, std::size_t max_points, std::size_t k_graph,
                  int threads = 0);

/// Gives the subsample the cloud's current normals (after a provisional pass replaced them).
void
takeNormals(GeometrySubsample& subsample, const PointGeometry& geometry);

/// Each point's label is that of the chosen point nearest to it in hops of `graph` (ties: the
/// chosen point that comes first in `chosen`). Points that no labelled chosen point reaches,
/// and chosen points labelled kUnlabelled, stay kUnlabelled.
/// \param chosen_labels one label per entry of `chosen`
std::vector<std::uint32_t>
spreadLabels(const NeighbourGraph& graph, const std::vector<PointIndex>& chosen,
             const std::vector<std::uint32_t>& chosen_labels);

} // namespace hps
