#pragma once
/// \file segment_splitting.h
/// \brief One curved primitive standing in for two faces, split along its profile (beyond
/// the paper).
///
/// Under noise a torus explains a countersink's cone and the bore below it, a cylinder of
/// large radius a 20-degree bevel and the land beside it, within a few noise levels: the
/// inlier test passes, and the description-length check of the cut only compares a node
/// with its two children, which an early merge across the edge has mixed. The faces are
/// there in the segment's *profile*: about a cylinder's axis its cross-section, about a
/// cone's or torus's axis its meridian (distance from the axis, height along it). Two faces
/// of the kinds that share the axis (planes along a cylinder; cylinders, cones and planes
/// about a revolution axis) are two straight pieces of that profile, met at a break the
/// profile's order puts between them (three for a groove's wall, floor and wall). The best
/// two pieces are found exactly from prefix moments of the ordered profile, the best three on
/// a grid, and a split is kept when its parts' primitives describe the points better than
/// the one (compareAlternatives), meet at creases and lie within the noise.

#include <pcl_hierarchical_seg/core/inlier_test.h>

#include <array>
#include <limits>
#include <vector>

namespace hps {

/// A segment's points in a plane of profile, and their order along it.
struct SegmentProfile
{
  std::vector<double> x, y;       ///< profile coordinates, one pair a point
  std::vector<std::size_t> order; ///< indices into the points, along the profile
};

/// The points projected along `axis` (unit), ordered along the arc of their section's best
/// circle, starting after its widest angular gap so that an open arc keeps its ends (along
/// the section's line when it is too straight for a circle). Two planes parallel to the
/// axis are two straight pieces of it.
SegmentProfile
crossSection(const PointData& data, const std::vector<PointIndex>& points,
             const Eigen::Vector3d& axis);

/// The points' meridian (distance from the primitive's axis, height along it), ordered
/// along a cone's generator or about a torus's generating circle. Cylinders, cones and
/// planes about that axis are straight pieces of it. Empty for other primitives.
SegmentProfile
meridianProfile(const Primitive& primitive, const PointData& data,
                const std::vector<PointIndex>& points);

struct TwoLineBreak
{
  std::size_t at = 0; ///< 0: no break leaves two parts large enough
  double residual = std::numeric_limits<double>::infinity(); ///< summed squared distances
};

/// The break 0 < at < size of an ordered profile that minimises the summed squared
/// distances of [0, at) and [at, size) to their own best lines, each part at least
/// `min_part` points; exact over all breaks, from prefix sums of the profile's moments.
TwoLineBreak
bestTwoLineBreak(const SegmentProfile& profile, std::size_t min_part);

struct ThreeLineBreaks
{
  std::array<std::size_t, 2> at = { 0, 0 }; ///< zeros: no breaks leave three parts that large
  double residual = std::numeric_limits<double>::infinity();
};

/// The breaks 0 < at[0] < at[1] < size that minimise the summed squared distances of the
/// three parts to their own best lines (a groove's wall, floor and wall), each part at least
/// `min_part` points, searched over a grid of at most `max_steps` steps along the profile.
ThreeLineBreaks
bestThreeLineBreaks(const SegmentProfile& profile, std::size_t min_part,
                    std::size_t max_steps = 256);

struct ProfileSplitOptions
{
  /// No part smaller than this.
  std::size_t min_part_points = 24;
  /// Parts are split again, down to this many levels.
  int max_depth = 3;
  /// Every part's RMS distance to its primitive must be within this (length units; the
  /// cloud's *measured* noise times a margin): the parts must be faces at the noise level.
  /// A depth camera's smooth warps leave whole faces above it, and splitting them only
  /// fitted the warp (a real scan's background plane came apart into six nearly parallel
  /// planes). Infinite: no bound.
  double max_part_rms = std::numeric_limits<double>::infinity();
  /// A split whose every part holds at least this fraction of the cloud's points (a face's
  /// worth, not a sliver along an edge) charges each part beyond the first `face_part_cost`
  /// of the description length's segment cost instead of a whole one. Under noise three
  /// narrow faces are described by one torus nearly as well as by three primitives, and the
  /// two extra segments' cost kept the torus (noisy capsule_pin at 30,000 points: its end
  /// chamfer and the strips of the faces beside it, 603, 235 and 252 points); slivers are
  /// charged in full, as splits into them are what the segment cost holds back (noisy
  /// v_block at 100,000 points lost 0.007 to them with a fixed 100-point threshold).
  /// Passed to the description length (DescriptionLengthOptions::face_part_points), which
  /// charges it in the parts' DL and in the floor below which it does not fit them.
  /// docs/SEGMENTATION.md, DECISIONS D53. 0 charges every split's parts at face_part_cost.
  double face_part_fraction = 1.0 / 300;
  double face_part_cost = 0.5; ///< in [0, 1]; 1: every part a whole segment cost
};

/// Splits, in place, every segment of `labels` whose primitive is a cylinder, cone or torus
/// and which two or three faces of its profile's straight pieces describe better
/// (compareParts with the test's description-length options; the parts meet at creases of
/// 10 degrees or more and are explained within `max_part_rms`). New segments take fresh
/// labels; returns how many segments were split. Does nothing unless the test uses the
/// description length.
/// \param part_types optional, per label afterwards: the types its primitive was judged
///        as (a part: the straight types of the segment it came from), kAllPrimitives for a
///        label that was not split. A narrow cone band that a sphere also explains stays a
///        cone when refitted within them.
std::size_t
splitCompositeSegments(const PointData& data, std::vector<std::uint32_t>& labels,
                       const InlierTestOptions& options, const ProfileSplitOptions& split = {},
                       std::vector<PrimitiveMask>* part_types = nullptr);

} // namespace hps
