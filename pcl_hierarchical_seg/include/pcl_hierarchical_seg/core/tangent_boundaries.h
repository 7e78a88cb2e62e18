#pragma once
/// \file tangent_boundaries.h
/// \brief The boundary of a tangent join placed halfway across the band the noise hides it in.
///
/// Where two faces join tangentially (a pipe's straight leg and its bend, a fillet and its
/// face), their primitives lie within the noise of each other over a band on both sides of
/// the tangent line, and neither a point's distances nor a graph cut over them can tell where
/// in the band the boundary lies: every place costs the same. But the band itself is seen
/// without the noise. At a point x where the two primitives' normals agree, the difference of
/// its signed distances to them is the offset between the two surfaces there, and the point's
/// own noise cancels from it. Near a tangent line that offset grows as the square of the
/// distance t from it, c t^2 + b (b: the fits' bias), on both sides alike, so the points whose
/// offset is under a threshold form a band symmetric about the tangent line whatever the bias.
/// Each of the band's points goes to the side whose unambiguous points are fewer graph arcs
/// away: the boundary lands in the middle of the band, on the tangent line.

#include <pcl_hierarchical_seg/core/neighbour_graph.h>
#include <pcl_hierarchical_seg/core/primitive.h>
#include <pcl_hierarchical_seg/core/segmentation.h>

#include <optional>
#include <vector>

namespace hps {

struct TangentBoundaryOptions
{
  /// The noise level sigma (length units); <= 0: nothing is done.
  double noise_level = 0;
  /// A point is in a pair's band when the two primitives' offset there is under this many
  /// sigma.
  double band_offset = 0.5;
  /// A pair counts as a tangent join when the median angle between its two primitives'
  /// normals at the points of its boundary is under this (radians).
  double max_normal_angle = 0.17;
  /// Each side needs at least this many unambiguous points along the band: a band that runs
  /// across a whole narrow face (a fillet narrower than the band) has no middle to find.
  std::size_t min_side_points = 10;
  /// A band holding more than this fraction of either segment is not a join's band (two
  /// pieces of one surface, or primitives that agree everywhere): the pair is left alone.
  double max_band_fraction = 0.5;
};

struct TangentBoundaryResult
{
  std::size_t pairs = 0; ///< tangent pairs whose band was placed
  std::size_t moved = 0; ///< points that changed label
};

/// Relabels in place. primitives[l] is label l's primitive (nullopt: its pairs are left
/// alone). Only points of the two segments of a pair change, to one of the two labels.
TangentBoundaryResult
placeTangentBoundaries(const PointData& data, const NeighbourGraph& graph,
                       const std::vector<std::optional<Primitive>>& primitives,
                       std::vector<std::uint32_t>& labels,
                       const TangentBoundaryOptions& options);

} // namespace hps
