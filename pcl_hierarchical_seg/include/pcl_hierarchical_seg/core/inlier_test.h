#pragma once
/// \file inlier_test.h
/// \brief Whether one primitive explains a set of points, judged point by point against the
/// noise level of the cloud: the test behind the default cut (beyond the paper).
///
/// The paper's cut compares a cluster's RMS residual with epsilon = 1 % of the diagonal.
/// An RMS hides what users care about: a hole wall merged into its face raises the RMS of
/// a large face by little. Here a set is explained when nearly all of its points lie within
/// a few noise levels of the primitive and nearly all of their normals agree with it; the
/// noise level is measured on the cloud (local plane residuals), so one setting serves
/// clean CAD samples and noisy scans alike.

#include <pcl_hierarchical_seg/core/segmentation.h>

namespace hps {

struct InlierTestOptions
{
  /// The cloud's noise level (RMS, length units), e.g. PointGeometry::noise_level.
  double noise_level = 0;
  /// A point is an inlier within max(distance_factor * noise_level, distance_floor).
  double distance_factor = 4.0;
  double distance_floor = 1e-3; ///< length units (1e-3 of the diagonal in the core's frame)
  /// At least this fraction of the weight must be inliers.
  double inlier_fraction = 0.99;
  /// A normal agrees within this angle (radians; unsigned: a hole's normals face the axis).
  double max_normal_angle = 25.0 * 3.14159265358979323846 / 180.0;
  /// At least this fraction of the weight must have agreeing normals.
  double normal_fraction = 0.9;
  /// Fit on at most this many points (an even stride); the test itself reads every point.
  std::size_t fit_points = 512;
  SegmentFitOptions fit;
  /// Also require that one primitive describes a set in fewer nats than two do
  /// (description_length.h): cutByInlierTest splits an explained node whose two children
  /// describe it better, mergeExplainedNeighbours joins only what one primitive describes
  /// better. segment_cost: the nats charged per segment.
  bool use_description_length = true;
  double segment_cost = 20.0;
  /// cutByInlierTest: below a failing node whose smaller child holds less than this fraction
  /// of it, the chain of larger children (a spine: one surface with small pieces merged into
  /// it one after another) is searched by galloping and bisection instead of one node at a
  /// time. 0: every node top-down.
  double spine_fraction = 0.05;
};

struct DescriptionLengthOptions;
/// The description-length options that go with an inlier test (same noise, floor, fits).
DescriptionLengthOptions
descriptionLengthOptions(const InlierTestOptions& options);

struct InlierTestResult
{
  bool explained = false;
  PrimitiveFit fit; ///< fitted on the (strided) points
  double inlier_fraction = 0;
  double normal_fraction = 0;
};

/// Fits the points and tests them (see the file comment). Sets of fewer than 3 points are
/// explained by definition (no primitive is determined, none is contradicted).
InlierTestResult
testInliers(const PointData& data, const PointIndex* points, std::size_t count,
            const InlierTestOptions& options);

} // namespace hps

#include <pcl_hierarchical_seg/core/cluster_tree.h>

namespace hps {

/// The cut of the largest nodes the inlier test explains, top-down from the root (children
/// of a node that fails are tried in turn); the nodes of one level are tested in parallel.
/// On a spine (InlierTestOptions::spine_fraction) the first explained node is found in
/// O(log length) tests, taking the test to be monotone along it (a part of an explained set
/// is explained); the small pieces along the spine are tried as usual. Sorted by node id.
std::vector<NodeId>
cutByInlierTest(const ClusterTree& tree, const PointData& data,
                const InlierTestOptions& options, int threads = 0);

} // namespace hps
