#pragma once
/// \file boundary_refinement.h
/// \brief Algorithm 2 of the paper (section 3.3): boundary points jump to the adjacent
/// cluster whose best-fitting primitive is closer.
///
/// The early merges of Algorithm 1 are arbitrary (every primitive interpolates fewer than
/// eight points), so cut segments inherit jagged boundaries. Each round fits a primitive to
/// every cluster, then moves boundary points (those with a neighbour in another cluster) to
/// the neighbouring cluster whose primitive is nearest, sweeping until no point moves; the
/// next round refits. As printed, Algorithm 2's "break" sits inside the arc loop; the text
/// (and this code) stops when a whole round, refit included, moves nothing.

#include <pcl_hierarchical_seg/core/neighbour_graph.h>
#include <pcl_hierarchical_seg/core/segmentation.h>

#include <vector>

namespace hps {

struct BoundaryRefinementOptions
{
  /// n_max of Algorithm 2 (the paper never needed more than four); 0: no rounds, only the
  /// fragments' dissolution (min_segment_points).
  int max_rounds = 4;
  /// Assignment sweeps per round at most (each sweep strictly lowers every moved point's
  /// distance to its primitive, so they end anyway; this bounds the time).
  int max_sweeps = 50;
  /// How the clusters' primitives are fitted each round.
  SegmentFitOptions fit;
  int threads = 0;
  /// Clusters with fewer points than this (fragments, segment_merging.h) are treated as
  /// having no primitive, so their points leave for adjacent clusters: those of the input
  /// during the rounds, then, in up to three further rounds, those the rounds left that
  /// small. 0: none.
  std::size_t min_segment_points = 0;
  /// A point moves only to a primitive closer than its own by more than this (length units):
  /// a point on a sharp edge lies on both faces' primitives, and which is nearer by 1e-12 is
  /// round-off (of a scale or an offset of the input), not geometry. The default, 1e-9 of
  /// the diagonal in the core's frame, is far above that round-off (~1e-15) and far below
  /// any noise or sampling step (1e-9 and 1e-8 measured alike on the generator's parts).
  /// 0: any margin.
  double tie_distance = 1e-9;
  /// A point leaves its cluster only for a primitive closer than its own by more than this
  /// many times the RMS residual of the two clusters' fits (the smaller of the two), and the
  /// tie distance at least. Under noise the nearest primitive is a biased judge where faces
  /// join tangentially: a fillet point that its noise pushed outwards lies nearer the
  /// neighbouring faces' planes (which pass outside the fillet), so nearest-primitive moves
  /// strip the fillet of its outer points, its refit radius shrinks, and the next round
  /// strips more (test_boundary_refinement.cpp: 592 of 8,356 points leave a correct noisy
  /// fillet). Within the noise both primitives explain the point, so it stays. The RMS is
  /// that of the segment, not the cloud's noise level: on sparse clean clouds the latter
  /// measures sampling, not noise (Fit4CAD's 1,500-point clouds: 1.6 % of the diagonal).
  /// 0: the nearest primitive, as printed.
  double margin_factor = 0.0;
  /// A cluster's primitive is fitted on an even stride (in place order) of at most this many
  /// of its points: a fit on 20,000 points is as exact as the distances it is used for need,
  /// and the rounds otherwise refit million-point faces in full four times. 0: every point.
  std::size_t max_fit_points = 20000;
};

struct BoundaryRefinementResult
{
  int rounds = 0;         ///< rounds run
  std::size_t moved = 0;  ///< point moves in all
  bool converged = false; ///< the last round moved nothing
};

/// Refines `labels` in place. Points labelled kUnlabelled never move and are never moved to.
/// A cluster that no primitive fits (fewer than 3 points, degenerate) has no distance: its
/// points move to any adjacent cluster that has one, so slivers dissolve.
/// \param graph U (the paper walks the k-NN arcs; U holds them both ways).
/// \param movable optional, indexed by label: only points of labels marked true move, and only
///        to such labels (the local variant: a selected cluster and its neighbours).
BoundaryRefinementResult
refineBoundaries(const PointData& data, const NeighbourGraph& graph,
                 std::vector<std::uint32_t>& labels, const BoundaryRefinementOptions& options,
                 const std::vector<bool>* movable = nullptr);

/// The labels of the clusters adjacent to `label` in U (excluding it), ascending.
std::vector<std::uint32_t>
adjacentLabels(const NeighbourGraph& graph, const std::vector<std::uint32_t>& labels,
               std::uint32_t label);

} // namespace hps
