#pragma once
/// \file segment_merging.h
/// \brief Repairs of a cut beyond the paper: adjacent segments that one primitive explains
/// are joined, and fragments too small to be a feature dissolve into their neighbours.
///
/// The greedy order of Algorithm 1 can split one face between two subtrees (a sliver of a
/// neighbouring face merged in early, and the face's two halves met only above it), so no
/// cut of the tree holds the face whole. Joining adjacent segments whose union passes the
/// inlier test mends that without giving up the tree's segments.

#include <pcl_hierarchical_seg/core/inlier_test.h>
#include <pcl_hierarchical_seg/core/neighbour_graph.h>

#include <functional>
#include <vector>

namespace hps {

/// Joins adjacent segments whose union passes the inlier test (and, when the options ask,
/// the description-length comparison). Small segments are tried first, each with its
/// neighbours in order of shared boundary (longest first); passes are repeated until one
/// joins nothing, and a pair that failed is tried again only once one side has changed.
/// Segments with fewer than `min_points` points take no part (they are fragments, left to
/// dissolve). Labels are kept (a joined segment takes the label of the larger), so some
/// labels may end up empty. Returns the number of joins. A segment's candidate unions are
/// tested `threads` at a time (<= 0: all cores), the first to pass in rank order joining:
/// the joins are those of testing one at a time, whatever the threads.
std::size_t
mergeExplainedNeighbours(const PointData& data, const NeighbourGraph& graph,
                         std::vector<std::uint32_t>& labels, const InlierTestOptions& options,
                         std::size_t min_points = 0, int threads = 0);

/// Judges the union of two adjacent segments for the join loop below: `joined` holds the
/// members of segment `a` (its first `size_a` entries) and then those of `b`. Called from
/// several threads at once: it must be safe so.
using UnionTest = std::function<bool(const std::vector<PointIndex>& joined, std::size_t size_a,
                                     std::uint32_t a, std::uint32_t b)>;

/// The join loop of mergeExplainedNeighbours with any test of a union (the order, the
/// retries only after a change and the labels as documented there).
std::size_t
joinNeighbours(const PointData& data, const NeighbourGraph& graph,
               std::vector<std::uint32_t>& labels, std::size_t min_points,
               const UnionTest& union_passes, int threads = 0);

/// Joins adjacent segments as mergeExplainedNeighbours does, but reads the normals relative
/// to the parts: the union must pass the inlier test's distances, its primitive may disagree
/// (beyond options.max_normal_angle) with more of the points' normals than the two
/// segments' own primitives do by at most `normal_margin` of the union's weight, and the
/// description length (when the options ask) must prefer it whole. For normals that are wrong
/// on whole pieces of a face (the pieces then fail the normal test with any primitive, their
/// own included), where the absolute test keeps the pieces apart.
std::size_t
mergeNeighboursWithRelativeNormals(const PointData& data, const NeighbourGraph& graph,
                                   std::vector<std::uint32_t>& labels,
                                   const InlierTestOptions& options, double normal_margin,
                                   std::size_t min_points = 0, int threads = 0);

/// Labels of segments with fewer than `min_points` points (candidates to dissolve).
std::vector<bool>
smallSegments(const std::vector<std::uint32_t>& labels, std::size_t min_points);

} // namespace hps
