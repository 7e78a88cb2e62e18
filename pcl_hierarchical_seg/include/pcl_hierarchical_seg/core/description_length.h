#pragma once
/// \file description_length.h
/// \brief One primitive or two? A minimum-description-length comparison (beyond the paper).
///
/// At the noise level of a real scan, two faces at a shallow angle (a 20-degree bevel and the
/// land beside it) are explained by one cylinder within a few noise levels, so a distance
/// test alone merges them. What tells them apart is that two planes explain the points
/// *better*, by more than their extra parameters can account for. The description length of
/// a set explained by one primitive is, in nats,
///   DL = SSR / (2 sigma^2) + (k + 1) / 2 * ln(n) + segment_cost,
/// (Gaussian residuals of the measured noise sigma; k parameters and one label, each costing
/// half a log of the count; a fixed price per segment), and a set is split when its parts'
/// DLs sum to less.

#include <pcl_hierarchical_seg/core/segmentation.h>

#include <limits>
#include <vector>

namespace hps {

struct DescriptionLengthOptions
{
  /// sigma: the cloud's noise level (length units), floored at `noise_floor`.
  double noise_level = 0;
  double noise_floor = 2.5e-4;
  /// Nats charged per segment on top of its parameters (the boundary it needs, in effect).
  double segment_cost = 20.0;
  /// Fit on at most this many points (an even stride over the set).
  std::size_t fit_points = 1024;
  SegmentFitOptions fit;
  /// The types the parts of a split may take (the whole: `fit.primitives`); a split that
  /// claims a particular kind of pair (two faces of a profile's straight pieces) is judged
  /// with only those kinds.
  PrimitiveMask part_primitives = kAllPrimitives;
  /// A split whose every part holds at least this many of the points compared charges each
  /// part beyond the first `face_part_cost` of segment_cost instead of a whole one, in the
  /// parts' DL and in the floor below which they are not fitted (the profile splits' parts
  /// of a face's worth, segment_splitting.h). The default: never.
  std::size_t face_part_points = std::numeric_limits<std::size_t>::max();
  double face_part_cost = 1.0;
};

/// DL of `count` points of total weight `weight` with residual `residual` by a `type`.
double
descriptionLength(double residual, std::size_t count, PrimitiveType type,
                  const DescriptionLengthOptions& options);

struct SplitComparison
{
  double whole = 0; ///< DL of one primitive for all
  /// DL of one primitive for each part; or, when the whole costs no more than the parts
  /// could at the least (their prices and parameters), that least, the parts not fitted.
  double parts = 0;
  /// compareParts: the parts' primitives, when they were fitted (empty otherwise).
  std::vector<PrimitiveFit> part_fits;
  bool
  splitIsBetter() const
  {
    return parts < whole;
  }
};

/// Compares one primitive for points[0, count) with one each for [0, split) and
/// [split, count), all fitted (fitSegment) on the same strided sample. A part too small to
/// fit makes the split lose.
SplitComparison
compareSplit(const PointData& data, const PointIndex* points, std::size_t count,
             std::size_t split, const DescriptionLengthOptions& options);

/// The same for any number of parts: [0, breaks[0]), [breaks[0], breaks[1]), ...,
/// [breaks.back(), count); `breaks` ascending, inside (0, count).
SplitComparison
compareParts(const PointData& data, const PointIndex* points, std::size_t count,
             const std::vector<std::size_t>& breaks, const DescriptionLengthOptions& options);

/// compareParts for several ways to cut the same points, each `alternatives[i]` a list of
/// breaks as there: one sample and one fit of the whole for all of them.
std::vector<SplitComparison>
compareAlternatives(const PointData& data, const PointIndex* points, std::size_t count,
                    const std::vector<std::vector<std::size_t>>& alternatives,
                    const DescriptionLengthOptions& options);

} // namespace hps
