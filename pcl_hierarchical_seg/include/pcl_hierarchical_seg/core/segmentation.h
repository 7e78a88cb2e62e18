#pragma once
/// \file segmentation.h
/// \brief A flat segmentation: per-point labels, and per segment its points and primitive.

#include <pcl_hierarchical_seg/core/cluster_tree.h>
#include <pcl_hierarchical_seg/core/neighbour_graph.h>
#include <pcl_hierarchical_seg/core/primitive_selection.h>

#include <cstdint>
#include <vector>

namespace hps {

/// Label of a point that belongs to no segment (NaN input, or an outlier left out).
constexpr std::uint32_t kUnlabelled = 0xFFFFFFFFu;

/// One more than the largest label (kUnlabelled aside): the size of a per-label table.
std::uint32_t
labelCount(const std::vector<std::uint32_t>& labels);

/// A point on the boundary between labels a < b: it has a neighbour of the other label.
struct PairBoundaryPoint
{
  std::uint32_t a, b;
  std::uint64_t place; ///< the point's place key (cluster_statistics.h placeKeys)
  PointIndex point;
};

/// The points of U on each pair's boundary, by pair, then by place (so that nothing depends on
/// the input's order), once each: a point with neighbours of two other labels is on two
/// boundaries, an unlabelled point on none. A pass over a pair's boundary then costs its
/// length, not the sizes of its two segments.
std::vector<PairBoundaryPoint>
pairBoundaryPoints(const NeighbourGraph& graph, const std::vector<std::uint32_t>& labels,
                   const std::vector<std::uint64_t>& place);

/// How a segment's primitive is chosen and fitted.
struct SegmentFitOptions
{
  PrimitiveMask primitives = kAllPrimitives;
  /// Type selection (the simplest type that explains the segment, primitive_selection.h).
  PrimitiveSelectionOptions selection;
  /// Polish the candidates on the true geometric residual before choosing
  /// (geometric_refinement.h).
  bool geometric_refinement = true;
  /// Trimmed refits: after a fit, the points farther than `trim_factor` times the median
  /// distance (and beyond the selection's residual floor) are set aside and the fit is
  /// repeated, this many times. A segment whose boundary still holds a few of its
  /// neighbour's points (before Algorithm 2 has moved them) then gets its own primitive,
  /// not a compromise. 0: plain least squares.
  int trim_rounds = 1;
  double trim_factor = 3.0;
};

struct Segment
{
  std::vector<PointIndex> points; ///< ascending
  PrimitiveFit fit;               ///< status Ok unless no type fits (e.g. under 3 points)
  double weight_sum = 0;
  double relative_rms = 0; ///< sqrt(residual / weight_sum) / bbox diagonal
  NodeId node = kNoNode;   ///< the tree node it was cut as, until refinement moves points
};

struct Segmentation
{
  std::vector<std::uint32_t> labels; ///< one per point: segment index or kUnlabelled
  std::vector<Segment> segments;
};

/// Fits one segment's points: every enabled type, each polished (when asked), then the
/// simplest that explains them (selectPrimitive).
PrimitiveFit
fitSegment(const PointSubset& points, const SegmentFitOptions& options);

/// Groups points by label into segments, renumbered so that segment 0 is the largest (ties:
/// the one holding the smallest point index), and fits each (in parallel). Labels equal to
/// kUnlabelled stay so.
/// \param node_of_label optional tree node per input label (empty: none).
/// \param types_of_label optional types per input label its primitive is fitted within
///        (intersected with options.primitives; a label beyond it, or whose types fit
///        nothing, is fitted with options.primitives alone).
Segmentation
makeSegmentation(const PointData& data, const std::vector<std::uint32_t>& labels,
                 const SegmentFitOptions& options, double bbox_diagonal,
                 const std::vector<NodeId>& node_of_label = {}, int threads = 0,
                 const std::vector<PrimitiveMask>& types_of_label = {});

/// Renumbers a segmentation's points: point p becomes input_index[p] (a permutation), the
/// labels follow and each segment's points are sorted again. Segments keep their order.
void
mapToInputIndices(Segmentation& segmentation, const std::vector<PointIndex>& input_index);

} // namespace hps
