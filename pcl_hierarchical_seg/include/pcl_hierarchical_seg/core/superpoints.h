#pragma once
/// \file superpoints.h
/// \brief An over-segmentation into small patches that do not cross sharp edges, the
/// bottom level of the cluster tree (beyond the paper; its future work asks for "an initial
/// segmentation that splits the input properly").
///
/// Below eight points every primitive interpolates, so Algorithm 1's first merges are
/// arbitrary (section 3.3); under noise, clusters stay ambiguous until they are several
/// noise levels across. Merges made in that phase across a sharp edge are never undone and
/// leave every later node near the edge contaminated. Superpoints confine that phase: each
/// is grown from a flat seed over U while normals turn smoothly and points stay near the
/// tangent plane, up to a small radius.

#include <pcl_hierarchical_seg/core/neighbour_graph.h>

#include <vector>

namespace hps {

struct SuperpointOptions
{
  /// Largest angle (radians) between a point's normal and its neighbour's that it joins
  /// from; twice this is allowed against the seed's normal.
  double max_normal_step = 12.0 * 3.14159265358979323846 / 180.0;
  /// Largest distance (length units) of a point from the tangent plane of the neighbour it
  /// joins from: about two noise levels.
  double plane_tolerance = 0;
  /// Largest distance (length units) from the seed.
  double max_radius = 0;
  /// Most points in one superpoint.
  std::size_t max_size = 64;
  /// Threads for the sort of the seeds (<= 0: all cores); the superpoints are the same.
  int threads = 0;
};

/// Labels 0 .. S-1, one per point. Seeds are taken in increasing order of `flatness` (e.g.
/// the local plane residuals; ties by index), so patches start inside faces, not on edges.
/// Needs oriented unit normals.
std::vector<std::uint32_t>
growSuperpoints(const std::vector<Eigen::Vector3d>& positions,
                const std::vector<Eigen::Vector3d>& normals, const NeighbourGraph& graph,
                const std::vector<double>& flatness, const SuperpointOptions& options);

} // namespace hps
