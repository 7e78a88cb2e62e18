#pragma once
/// \file segmentation_pipeline.h
/// \brief The whole method on Eigen data: per-point geometry, Algorithm 1, the cut, Algorithm
/// 2 and the segments' primitives. The PCL class (hierarchical_primitive_segmentation.h) runs
/// the same stages with PCL's search for the k-NN table.

#include <pcl_hierarchical_seg/core/boundary_refinement.h>
#include <pcl_hierarchical_seg/core/cluster_tree.h>
#include <pcl_hierarchical_seg/core/curvature_estimation.h>
#include <pcl_hierarchical_seg/core/hierarchical_clustering.h>
#include <pcl_hierarchical_seg/core/neighbour_graph.h>
#include <pcl_hierarchical_seg/core/normal_estimation.h>
#include <pcl_hierarchical_seg/core/normalised_frame.h>
#include <pcl_hierarchical_seg/core/segmentation.h>
#include <pcl_hierarchical_seg/core/tree_cut.h>

#include <functional>
#include <string>

namespace hps {

/// How a segmentation is read off the tree.
enum class CutMethod
{
  /// Beyond the paper (the default): the largest nodes whose points one primitive explains
  /// within a few noise levels (inlier_test.h), then adjacent segments one primitive
  /// explains are joined and fragments dissolved (segment_merging.h).
  InlierTest,
  /// Paper, literal: stop before the first merge whose relative RMS exceeds epsilon.
  StopAtFirstViolation,
  /// Paper, second reading: skip violating merges and keep going (PAPER_NOTES).
  SkipViolatingMerges,
  /// A given number of segments (the paper's first option in section 3.2).
  SegmentCount,
};

const char*
toString(CutMethod method);

/// The most provisional segmentations SegmentationParameters::primitive_normal_passes may ask
/// for (each costs about one clustering and cut; a second pass measured no better).
constexpr int kMaxPrimitiveNormalPasses = 4;

/// The noise level, as a fraction of the point spacing, above which the wide normals
/// (SegmentationParameters::k_normals_wide) are used. The generator's parts with 0.2 % noise
/// measure 0.18-0.35; noise-free ones 0; Fit4CAD's sparse clouds, whose "noise" is
/// sampling, 0-0.41 (docs/SEGMENTATION.md "Wide normals under noise").
constexpr double kWideNormalsMinNoise = 0.15;

/// The noise level, as a fraction of the point spacing, up to which a cloud counts as clean
/// (a noise-free sample of a CAD model: the generator's clean parts measure about 1e-5) for
/// SegmentationParameters::provisional_points_clean. Real scans measure more (the depth
/// camera's curvsurf_sample 0.037, PCL's stereo mug scene 0.088), and on the mug scene the
/// smaller subsample turned the table into a cylinder (DECISIONS D45).
constexpr double kCleanNoiseRatio = 0.02;

/// The most rounds of spreadNormals a cloud takes (4 at 1,000,000 points with 0.2 % noise):
/// each costs N k additions, and the neighbourhood grows with them.
constexpr int kMaxSpreadRounds = 32;

/// Rounds of spreadNormals for a cloud whose noise level is `noise` at point spacing
/// `spacing`: one per `ratio` of their ratio, floor(noise / (ratio spacing)), at most
/// kMaxSpreadRounds; 0 where that is under 2 (the PCA normals or the wide ones stand) or
/// ratio is 0. The tilt of a plane fitted under noise falls as its neighbourhood's radius and
/// the root of its point count grow, and both grow with the rounds, so the rounds follow the
/// noise-to-spacing ratio (with 0.2 % noise: 0.34 at 100,000 points, 0.6 at 300,000, 1.0 at
/// 1,000,000).
int
spreadRounds(double noise, double spacing, double ratio);

/// Every parameter of the method, with the paper's defaults where it has one.
struct SegmentationParameters
{
  // Per-point geometry (section 2.1).
  std::size_t k_graph = 10;   ///< neighbours for the connectivity graph U
  std::size_t k_normals = 20; ///< neighbours for normals and curvatures (20 clean, 40 noisy)
  /// Noisy clouds (measured noise above kWideNormalsMinNoise of the point spacing): a point
  /// takes the normal of its k_normals_wide neighbours where they are as planar as its
  /// k_normals (normal_estimation.h). Dense noisy clouds need it: at 100,000 points and 0.2 %
  /// noise the k_normals normals shatter faces (docs/SEGMENTATION.md). 0, or not above
  /// k_normals: off.
  std::size_t k_normals_wide = 40;
  /// Dense noisy clouds: where the noise measured on the PCA normals is at least twice this
  /// fraction of the point spacing, every normal is that of its neighbourhood spread over
  /// spreadRounds() rounds of the k_normals table (spreadNormals, normal_estimation.h) instead
  /// of the wide normals, and the cloud's noise level stays the PCA normals': with 0.2 % noise
  /// at 300,000 points twenty neighbours' normals are 24 degrees off the truth (median) and
  /// forty's 18 (docs/SEGMENTATION.md "Spread normals on dense noisy clouds"). 0: off.
  double normal_spread_ratio = 0.2;
  NormalWeighting normal_weighting = NormalWeighting::GaussianPerPoint;
  bool splat_weights = false; ///< weight points by splat area, for uneven sampling (section 4)
  /// Keep estimated normals from blurring across sharp edges (normal_sharpening.h).
  bool sharpen_normals = true;
  /// Provisional segmentations whose primitives replace the estimated normals
  /// (primitive_normals.h) before the tree is built: each pass builds a tree, cuts it by the
  /// inlier test whatever `cut` says, and gives every point that lies within 3 noise levels of
  /// its segment's primitive that primitive's normal; a dense noisy cloud gets one pass more
  /// (provisionalPassCount). Not applied to given normals. 0: off
  /// (half the time of clustering and cut; docs/SEGMENTATION.md).
  int primitive_normal_passes = 1;
  /// The provisional segmentations of a cloud of more points than this run on an even
  /// subsample of this many (geometry_subsample.h), their labels spread back to every point
  /// and refined there by the nearest primitive; 0: on every point. At 1M points the pass
  /// takes a fifth of its time on every point, with the same segments (docs/SPEED.md).
  std::size_t provisional_points = 100000;
  /// A clean cloud (measured noise at most kCleanNoiseRatio of the spacing: a noise-free
  /// sample, whose PCA normals are right away from edges) makes them on at most this many
  /// points: at 100,000 points the 21 clean generator parts gave the same labels with 30,000
  /// as with 100,000 in 0.80 of the time, while the noisy ones lost (0.860 -> 0.841), and so
  /// did PCL's stereo mug scene (its table a cylinder). 0: provisional_points.
  std::size_t provisional_points_clean = 30000;

  // Algorithm 1.
  PrimitiveMask primitives = kAllPrimitives;
  /// Unions whose RMS residual is below this fraction of the diagonal cost 0 (ties).
  double cost_floor = 1e-5;
  /// Lazy re-keying and sampled fits (ClusteringOptions); false/0 for the reference
  /// Algorithm 1 as printed.
  bool lazy_updates = true;
  std::size_t sample_size = 48;
  /// The normal term of Cost(e) (ClusteringOptions::normal_weight), as a length in units of
  /// the median distance to the k_graph-th neighbour: normal_weight = (normal_length *
  /// that distance)^2. 0: the paper's cost.
  double normal_length = 0.5;
  /// Superpoints (superpoints.h) as the tree's bottom level: radius in units of the
  /// k_graph-th neighbour distance (0: off), the normal step in degrees and the largest size.
  double superpoint_radius = 3.0;
  double superpoint_normal_step = 12.0;
  std::size_t superpoint_size = 64;
  /// Arcs inside a superpoint cost the plane's residual alone
  /// (ClusteringOptions::planes_inside_superpoints).
  bool superpoint_planes = false;

  // The cut (section 3.2).
  CutMethod cut = CutMethod::InlierTest;
  double epsilon = 0.01;         ///< relative RMS threshold of the two epsilon cuts
  std::size_t segment_count = 0; ///< for CutMethod::SegmentCount
  /// The inlier test (CutMethod::InlierTest): distances within
  /// max(distance_factor * noise, distance_floor) for inlier_fraction of the points, normals
  /// within max_normal_angle (degrees) for normal_fraction. noise_level > 0 overrides the
  /// level measured on the cloud (both relative to the diagonal).
  double distance_factor = 4.0;
  double distance_floor = 2e-3;
  double inlier_fraction = 0.99;
  double max_normal_angle = 25.0;
  double normal_fraction = 0.9;
  /// Search spines of the tree by bisection in the inlier-test cut
  /// (InlierTestOptions::spine_fraction); false: every node top-down.
  bool spine_search = true;
  double noise_level = 0;
  /// Join adjacent segments whose union passes the inlier test.
  bool merge_neighbours = true;
  /// Run Algorithm 2 before the joins as well as after them when the noise level (measured,
  /// or noise_level) is below this fraction of the diagonal (0: never, 1: always). On clean
  /// data it lets two pieces of one narrow face pass the union's inlier test, but it makes
  /// the result depend on round-off (a part scaled by 1000 segments differently), and under
  /// noise it fragments the segments: off by default (docs/SEGMENTATION.md, DECISIONS D30).
  double refine_first_max_noise = 0;
  /// Compare one primitive with two by description length (description_length.h), with
  /// this price per segment in nats; 0 or less: off.
  double segment_cost = 20.0;
  /// Segments with fewer points dissolve into their neighbours (0: keep all).
  std::size_t min_segment_points = 20;
  /// On a noisy cloud, split a cylinder, cone or torus segment into the two or three faces
  /// of the straight pieces of its profile when they describe it better
  /// (segment_splitting.h), on the final segments; needs segment_cost > 0 and the
  /// inlier-test cut. Measured on the generator's noisy parts: 0.883 -> 0.904 mean mIoU at
  /// 30,000 points, 0.904 -> 0.912 at 100,000 (DECISIONS D47).
  bool profile_splits = true;

  // Algorithm 2 and the reported primitives.
  bool refine = true;
  int refinement_rounds = 4;
  /// A point moves only to a primitive closer than its own by this many RMS residuals of the
  /// two segments (BoundaryRefinementOptions::margin_factor); 0: the nearest, as printed.
  /// The provisional segmentations of primitive_normal_passes use 0 (docs/SEGMENTATION.md).
  double refinement_margin = 1.0;
  bool geometric_polish = true; ///< Levenberg-Marquardt on each segment's primitive
  /// On a noisy cloud (measured noise above kCleanNoiseRatio of the spacing, or noise_level
  /// given), after Algorithm 2, the boundaries are placed by graph cuts over the k-NN graph
  /// (label_smoothing.h: points' distances and normals against the segments' primitives, two
  /// rounds with refits): this is the price of an arc between two segments, in units of a
  /// point's data terms. 0: off. Measured on the generator's noisy parts: 0.847 -> 0.883 mean
  /// mIoU (DECISIONS D46).
  double boundary_smoothing = 0.25;
  /// On a noisy cloud (noise under 0.4 of the spacing), after the final boundary cuts, the
  /// boundary of a tangent join goes to the middle of the band where its two primitives lie
  /// within half a noise level of each other (tangent_boundaries.h), where the cuts cannot
  /// tell one place from another. Measured on the generator's noisy parts: 0.914 -> 0.917 mean
  /// mIoU at 30,000 points (pipe_elbow 0.850 -> 0.886), 0.920 -> 0.923 at 100,000 (D51).
  bool tangent_boundaries = true;

  int threads = 0; ///< <= 0: all cores
};

/// Wall-clock seconds of each stage.
struct StageTimings
{
  double knn = 0, normals = 0, orientation = 0, curvatures = 0, weights = 0,
         primitive_normals = 0, clustering = 0, cut = 0, refinement = 0, fitting = 0;
  double
  total() const
  {
    return knn + normals + orientation + curvatures + weights + primitive_normals + clustering +
           cut + refinement + fitting;
  }
};

/// The per-point geometry of a cloud, in the normalised frame.
struct PointGeometry
{
  NormalisedFrame frame;
  PointData data;                        ///< positions, oriented normals, curvatures, weights
  std::vector<double> plane_residuals;   ///< local plane RMS per point (frame units)
  std::vector<double> quadric_residuals; ///< local quadric RMS per point (noise_estimation.h)
  NeighbourGraph graph;                  ///< U
  /// Median distance to the k_graph-th neighbour (frame units): the sampling scale.
  double spacing = 0;
  /// Median local quadric residual: the noise level of the cloud, relative to the diagonal.
  double noise_level = 0;
  /// The normals were estimated (not given): only those are replaced by the primitives'.
  bool normals_estimated = false;
  /// The normals as estimated (or given), kept when the provisional primitives' normals
  /// replace them in `data` on a noisy cloud: the boundary cuts (boundary_smoothing) compare
  /// them with the final primitives'. Empty otherwise (then `data.normals` are those).
  std::vector<Eigen::Vector3d> measured_normals;
};

/// A k-NN search of the framed positions: the table of their k nearest neighbours.
using KnnSearch = std::function<KnnTable(std::size_t k)>;

/// A cloud as the stages take it: the frame of its bounding box, its points in that frame
/// and in processingOrder (spatial_order.h), and the input index of each.
struct FramedCloud
{
  NormalisedFrame frame;
  std::vector<PointIndex> input_index;
  std::vector<Eigen::Vector3d> positions;
};
FramedCloud
frameForProcessing(const std::vector<Eigen::Vector3d>& input_positions);

/// The options of a segment's fit as the final segmentation makes it: the enabled types, the
/// residual floor and the polish.
SegmentFitOptions
segmentFitOptions(const SegmentationParameters& params);

/// Columns of the k-NN table computePointGeometry reads: max(k_graph, k_normals).
std::size_t
knnColumns(const SegmentationParameters& params);

/// Computes normals (unless `input_normals` are given: then they are used as they are),
/// orients them, and computes curvatures, weights and U from a k-NN table of the framed
/// positions. On a noisy cloud (kWideNormalsMinNoise) with params.k_normals_wide set, a
/// second, wider table is asked of `wide_search` (or, if it is empty, of computeKnnTable)
/// for the wide normals, and released before this returns. The normals from the primitives
/// (params.primitive_normal_passes) are a second step, adoptProvisionalPrimitiveNormals, run
/// once the table is released. `framed_positions` must already be in `frame`. \throws
/// std::invalid_argument on bad parameters or too few points.
PointGeometry
computePointGeometry(std::vector<Eigen::Vector3d> framed_positions,
                     const NormalisedFrame& frame, const KnnTable& table,
                     const SegmentationParameters& params,
                     const std::vector<Eigen::Vector3d>* input_normals = nullptr,
                     StageTimings* timings = nullptr, const KnnSearch& wide_search = {});

/// How many provisional segmentations adoptProvisionalPrimitiveNormals makes: none for given
/// normals or primitive_normal_passes 0; otherwise primitive_normal_passes, and one more on a
/// dense noisy cloud (noise level above kDenseNoiseRatio of the spacing, D43), capped at
/// kMaxPrimitiveNormalPasses.
int
provisionalPassCount(const PointGeometry& geometry, const SegmentationParameters& params);

/// The size of the subsample the provisional segmentations run on (0: every point):
/// provisional_points, or provisional_points_clean when the cloud is clean and that is
/// smaller; every point of a cloud no larger.
std::size_t
provisionalSubsampleSize(const PointGeometry& geometry, const SegmentationParameters& params);

/// Replaces estimated normals by those of provisional segmentations' primitives
/// (primitive_normals.h): provisionalPassCount times, a tree, the inlier-test cut
/// whatever params.cut says, then adoptPrimitiveNormals. Nothing when the normals were given.
/// Call it after the k-NN table is released: a pass holds a tree and a cut, as much memory as
/// the clustering that follows.
/// \param progress optional, called with the fraction done, from 0 to 1, only when a pass
///        runs.
void
adoptProvisionalPrimitiveNormals(PointGeometry& geometry, const SegmentationParameters& params,
                                 StageTimings* timings = nullptr,
                                 const std::function<void(double)>& progress = {});

/// Algorithm 1 on the geometry with the parameters' primitives and floor.
ClusterTree
clusterPoints(const PointGeometry& geometry, const SegmentationParameters& params,
              const std::function<void(std::size_t, std::size_t)>& progress = {});

/// Cut, refinement and final fits. Segment primitives stay in the frame (see
/// NormalisedFrame::toInput).
Segmentation
segmentTree(const ClusterTree& tree, const PointGeometry& geometry,
            const SegmentationParameters& params, StageTimings* timings = nullptr);

/// Everything, with the core's own k-NN search (an R-tree): for tests, tools and users
/// without PCL. Input positions in any frame; the result's primitives are in the input frame.
/// The stages run on the points in processingOrder (spatial_order.h): the geometry and the
/// tree are indexed in that order, the segmentation in the input's.
struct PipelineResult
{
  /// Input index of every point of the geometry and the tree.
  std::vector<PointIndex> input_index;
  PointGeometry geometry;    ///< point p is input point input_index[p]
  ClusterTree tree;          ///< leaf p is input point input_index[p]
  Segmentation segmentation; ///< input indices; primitives in the input frame
  StageTimings timings;
};
PipelineResult
runSegmentationPipeline(const std::vector<Eigen::Vector3d>& input_positions,
                        const SegmentationParameters& params,
                        const std::vector<Eigen::Vector3d>* input_normals = nullptr);

/// Checks the parameters; throws std::invalid_argument naming the first bad one.
void
validateParameters(const SegmentationParameters& params);

} // namespace hps
