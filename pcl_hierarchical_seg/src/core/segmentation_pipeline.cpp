#include <pcl_hierarchical_seg/core/geometry_subsample.h>
#include <pcl_hierarchical_seg/core/inlier_test.h>
#include <pcl_hierarchical_seg/core/label_smoothing.h>
#include <pcl_hierarchical_seg/core/noise_estimation.h>
#include <pcl_hierarchical_seg/core/normal_orientation.h>
#include <pcl_hierarchical_seg/core/normal_sharpening.h>
#include <pcl_hierarchical_seg/core/primitive_normals.h>
#include <pcl_hierarchical_seg/core/segment_merging.h>
#include <pcl_hierarchical_seg/core/segment_splitting.h>
#include <pcl_hierarchical_seg/core/segmentation_pipeline.h>
#include <pcl_hierarchical_seg/core/spatial_order.h>
#include <pcl_hierarchical_seg/core/splat_weights.h>
#include <pcl_hierarchical_seg/core/superpoints.h>
#include <pcl_hierarchical_seg/core/tangent_boundaries.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

namespace hps {

namespace {
/// Seconds since `start`, and restarts it.
double
lap(std::chrono::steady_clock::time_point& start)
{
  const auto now = std::chrono::steady_clock::now();
  const double s = std::chrono::duration<double>(now - start).count();
  start = now;
  return s;
}

} // namespace

const char*
toString(CutMethod method)
{
  switch (method) {
  case CutMethod::InlierTest:
    return "inlier_test";
  case CutMethod::StopAtFirstViolation:
    return "stop_at_first_violation";
  case CutMethod::SkipViolatingMerges:
    return "skip_violating_merges";
  case CutMethod::SegmentCount:
    return "segment_count";
  }
  return "unknown";
}

void
validateParameters(const SegmentationParameters& p)
{
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("invalid parameter: " + what);
  };
  if (p.k_graph < 1)
    fail("k_graph must be >= 1");
  if (p.k_normals < 3)
    fail("k_normals must be >= 3");
  if (!(p.normal_spread_ratio >= 0) || !std::isfinite(p.normal_spread_ratio))
    fail("normal_spread_ratio must be finite and >= 0");
  if (p.primitives == 0 || (p.primitives & ~kAllPrimitives))
    fail("primitives must enable at least one of the five types");
  if (!(p.cost_floor >= 0))
    fail("cost_floor must be >= 0");
  if (!(p.epsilon >= 0))
    fail("epsilon must be >= 0");
  if (p.cut == CutMethod::SegmentCount && p.segment_count == 0)
    fail("segment_count must be >= 1 for the segment-count cut");
  if (p.refinement_rounds < 0)
    fail("refinement_rounds must be >= 0");
  if (!(p.refinement_margin >= 0) || !std::isfinite(p.refinement_margin))
    fail("refinement_margin must be finite and >= 0");
  if (!(p.boundary_smoothing >= 0) || !std::isfinite(p.boundary_smoothing))
    fail("boundary_smoothing must be finite and >= 0");
  if (!(p.distance_factor > 0) || !(p.distance_floor >= 0))
    fail("distance_factor must be > 0 and distance_floor >= 0");
  if (!(p.inlier_fraction > 0 && p.inlier_fraction <= 1) ||
      !(p.normal_fraction >= 0 && p.normal_fraction <= 1))
    fail("inlier_fraction must be in (0, 1] and normal_fraction in [0, 1]");
  if (!(p.max_normal_angle > 0 && p.max_normal_angle <= 90))
    fail("max_normal_angle must be in (0, 90] degrees");
  if (!(p.noise_level >= 0))
    fail("noise_level must be >= 0");
  if (!(p.refine_first_max_noise >= 0))
    fail("refine_first_max_noise must be >= 0");
  if (p.primitive_normal_passes < 0 || p.primitive_normal_passes > kMaxPrimitiveNormalPasses)
    fail("primitive_normal_passes must be in [0, " + std::to_string(kMaxPrimitiveNormalPasses) +
         "]");
  if (p.provisional_points == 1)
    fail("provisional_points must be 0 (all points) or at least 2");
  if (p.provisional_points_clean == 1)
    fail("provisional_points_clean must be 0 (as provisional_points) or at least 2");
}

FramedCloud
frameForProcessing(const std::vector<Eigen::Vector3d>& input_positions)
{
  FramedCloud c;
  c.frame = NormalisedFrame::of(input_positions);
  std::vector<Eigen::Vector3d> framed(input_positions.size());
  for (std::size_t i = 0; i < framed.size(); ++i)
    framed[i] = c.frame.toFrame(input_positions[i]);
  c.input_index = processingOrder(framed);
  c.positions = gatherInOrder(framed, c.input_index);
  return c;
}

std::size_t
knnColumns(const SegmentationParameters& params)
{
  return std::max(params.k_graph, params.k_normals);
}

SegmentFitOptions
segmentFitOptions(const SegmentationParameters& params)
{
  SegmentFitOptions fit;
  fit.primitives = params.primitives;
  fit.selection.residual_floor = params.cost_floor;
  fit.geometric_refinement = params.geometric_polish;
  return fit;
}

namespace {

BoundaryRefinementOptions
refinementOptions(const SegmentationParameters& params)
{
  BoundaryRefinementOptions ro;
  ro.max_rounds = params.refine ? params.refinement_rounds : 0;
  // Each round's primitives polished as the reported ones are: a closed form fitted to a
  // noisy fillet or a thin band misplaces the boundary by its own error (clean generator
  // parts 0.983 -> 0.993 mIoU, Fit4CAD 0.767 -> 0.782; docs/SEGMENTATION.md).
  ro.fit = segmentFitOptions(params);
  ro.margin_factor = params.refinement_margin;
  ro.threads = params.threads;
  // Algorithm 2, with fragments (segments too small to be a feature) dissolved into their
  // neighbours.
  ro.min_segment_points = params.min_segment_points;
  return ro;
}

/// The noise level of the cloud as a fraction of its point spacing (infinite without a
/// spacing): how dense a noisy cloud is.
double
noiseToSpacing(const PointGeometry& g, const SegmentationParameters& params);

/// segmentTree for a cloud whose noise-to-spacing ratio is `cloud_density` (a subsample's
/// segmentation stands for a denser cloud).
Segmentation
segmentTreeOfCloud(const ClusterTree& tree, const PointGeometry& geometry,
                   const SegmentationParameters& params, StageTimings* timings,
                   double cloud_density);

/// The provisional segmentation of a large cloud: made on an even subsample, its labels
/// spread to every point through U, then Algorithm 2 on every point moves the boundaries,
/// blurred by the subsample's coarser spacing, to the nearest primitive.
/// \param sub a subsample of g, its normals g's current ones
Segmentation
subsampledProvisionalSegmentation(const PointGeometry& g, const GeometrySubsample& sub,
                                  const SegmentationParameters& provisional,
                                  const std::function<void(std::size_t, std::size_t)>& progress)
{
  const ClusterTree tree = clusterPoints(sub.geometry, provisional, progress);
  const Segmentation coarse = segmentTreeOfCloud(tree, sub.geometry, provisional, nullptr,
                                                 noiseToSpacing(g, provisional));
  std::vector<std::uint32_t> labels = spreadLabels(g.graph, sub.chosen, coarse.labels);
  BoundaryRefinementOptions ro = refinementOptions(provisional);
  ro.max_rounds = std::max(ro.max_rounds, 1);
  refineBoundaries(g.data, g.graph, labels, ro);
  return makeSegmentation(g.data, labels, segmentFitOptions(provisional), 1.0, {},
                          provisional.threads);
}

} // namespace

int
spreadRounds(double noise, double spacing, double ratio)
{
  if (!(ratio > 0) || !(spacing > 0) || !(noise >= 2 * ratio * spacing))
    return 0;
  return static_cast<int>(
      std::min<double>(kMaxSpreadRounds, std::floor(noise / (ratio * spacing))));
}

PointGeometry
computePointGeometry(std::vector<Eigen::Vector3d> framed_positions,
                     const NormalisedFrame& frame, const KnnTable& table,
                     const SegmentationParameters& params,
                     const std::vector<Eigen::Vector3d>* input_normals, StageTimings* timings,
                     const KnnSearch& wide_search)
{
  validateParameters(params);
  StageTimings local;
  StageTimings& t = timings ? *timings : local;
  auto clock = std::chrono::steady_clock::now();
  PointGeometry g;
  g.frame = frame;
  g.data.positions = std::move(framed_positions);
  const std::size_t n = g.data.size();
  if (n == 0)
    throw std::invalid_argument("computePointGeometry: the cloud is empty");
  requireTableOf(table, g.data.positions, "computePointGeometry");

  // Normals: estimated by weighted PCA and oriented along a minimum spanning tree, or given.
  NormalEstimationParams np;
  np.k = table.columnsFor(params.k_normals);
  np.weighting = params.normal_weighting;
  np.threads = params.threads;
  NormalEstimate estimate = estimateNormals(g.data.positions, table, np);
  g.graph = symmetricKnnGraph(table, table.columnsFor(params.k_graph));
  g.spacing = medianNeighbourDistance(table, params.k_graph);
  // The noise level of the PCA normals, measured once for the wide or spread normals and
  // sharpening.
  double pca_noise = -1;
  // The PCA normals' quadric residuals, while the normals differ from them only where the
  // sharpening changes them (`sharpened`): the final residuals then recompute those points.
  std::vector<double> pca_residuals;
  std::vector<char> sharpened;
  int spread_rounds = 0; // 2 or more: the normals are spread, the noise level set here
  const bool wide = params.k_normals_wide > np.k && params.k_normals_wide < n;
  if (!input_normals && (wide || params.normal_spread_ratio > 0)) {
    pca_residuals = quadricResiduals(g.data.positions, estimate.normals, table,
                                     table.columnsFor(params.k_normals), params.threads);
    pca_noise = noiseLevel(pca_residuals);
    const double cloud_noise =
        params.normal_spread_ratio > 0
            ? denseNoiseLevel(g.data.positions, estimate.normals, pca_noise, g.spacing,
                              table.columnsFor(params.k_normals),
                              table.columnsFor(params.k_graph), params.threads)
            : pca_noise;
    spread_rounds = spreadRounds(cloud_noise, g.spacing, params.normal_spread_ratio);
    if (spread_rounds >= 2) {
      // The cloud's noise level is the PCA normals' (measured on a subsample where the
      // cloud is dense): measured with the spread normals it came out lower, 1.67e-3 for
      // 2.0e-3 on noisy stepped_shaft at 1,000,000 points, and the tolerances with it.
      g.quadric_residuals = std::move(pca_residuals);
      pca_residuals.clear();
      g.noise_level = pca_noise = cloud_noise;
      spreadNormals(g.data.positions, table, np, spread_rounds, estimate);
    } else if (wide && pca_noise > kWideNormalsMinNoise * g.spacing) {
      // Under noise a k_normals neighbourhood is too small to average it out (the denser the
      // cloud, the smaller the neighbourhood and the noisier the normal), but a wide one
      // blurs edges and curvature: a point takes the wide normal only where the wide
      // neighbourhood is as planar as its own. Only on noisy clouds: on clean ones the wide
      // normal changed segmentations it could not improve (cup_socket 1.000 -> 0.929).
      const KnnTable wide_table =
          wide_search
              ? wide_search(params.k_normals_wide)
              : computeKnnTable(g.data.positions, params.k_normals_wide, params.threads);
      NormalEstimationParams wp = np;
      wp.k_wide = params.k_normals_wide;
      widenNormals(g.data.positions, wide_table, wp, estimate);
      pca_noise = -1; // other normals, another noise level
      pca_residuals.clear();
    }
  }
  g.plane_residuals = std::move(estimate.plane_residuals);
  if (input_normals) {
    if (input_normals->size() != n)
      throw std::invalid_argument(
          "computePointGeometry: " + std::to_string(input_normals->size()) + " normals for " +
          std::to_string(n) + " points");
    requireNormals(*input_normals, n, "computePointGeometry");
    g.data.normals.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      g.data.normals[i] = (*input_normals)[i].normalized();
    t.normals += lap(clock);
  } else {
    g.data.normals = std::move(estimate.normals);
    g.normals_estimated = true;
    if (params.sharpen_normals) {
      // The tolerance needs the noise level, which needs normals: a first estimate from the
      // PCA normals is good enough (sharpening changes normals only near edges).
      const double noise =
          pca_noise >= 0 ? pca_noise
                         : noiseLevel(quadricResiduals(g.data.positions, g.data.normals, table,
                                                       table.columnsFor(params.k_normals),
                                                       params.threads));
      sharpenNormals(g.data.positions, g.data.normals, g.plane_residuals, table,
                     table.columnsFor(params.k_normals), std::max(2.0 * noise, 1e-6),
                     params.threads, pca_residuals.empty() ? nullptr : &sharpened);
    }
    t.normals += lap(clock);
    NormalOrientationParams orientation;
    orientation.threads = params.threads;
    orientNormals(g.data.positions, g.graph, g.data.normals, {}, orientation);
    t.orientation += lap(clock);
  }

  if (spread_rounds < 2) {
    // Orientation only flips normals, which leaves their residuals as they were.
    g.quadric_residuals =
        !pca_residuals.empty() && sharpened.size() == n
            ? updateQuadricResiduals(g.data.positions, g.data.normals, table,
                                     table.columnsFor(params.k_normals),
                                     std::move(pca_residuals), sharpened, params.threads)
            : quadricResiduals(g.data.positions, g.data.normals, table,
                               table.columnsFor(params.k_normals), params.threads);
    g.noise_level = noiseLevel(g.quadric_residuals);
    // On a dense noisy cloud the k_normals neighbourhoods are too small for the noise and the
    // quadrics follow it: measured again on a subsample sparse enough (at 300,000 points
    // with 0.2 % noise a single plane fell into 1,041 segments at half the true level).
    g.noise_level = denseNoiseLevel(g.data.positions, g.data.normals, g.noise_level, g.spacing,
                                    table.columnsFor(params.k_normals),
                                    table.columnsFor(params.k_graph), params.threads);
  }

  CurvatureEstimationParams cp;
  cp.k = table.columnsFor(params.k_normals);
  cp.threads = params.threads;
  g.data.curvatures =
      estimateCurvatures(g.data.positions, g.data.normals, table, cp).curvatures;
  t.curvatures += lap(clock);
  if (params.splat_weights) // splat areas (section 4), mean 1, for uneven sampling
    g.data.weights = splatWeights(table, table.columnsFor(params.k_normals));
  t.weights += lap(clock);
  return g;
}

int
provisionalPassCount(const PointGeometry& g, const SegmentationParameters& params)
{
  if (!g.normals_estimated || params.primitive_normal_passes == 0)
    return 0;
  // A dense noisy cloud takes one pass more: there the PCA normals are far from the truth,
  // and the first pass's primitives give the second a tree much nearer it (four noisy parts
  // at 300,000 points: 0.611 -> 0.678 mIoU).
  const bool dense_noise = g.noise_level > kDenseNoiseRatio * g.spacing;
  return std::min(kMaxPrimitiveNormalPasses,
                  params.primitive_normal_passes + (dense_noise ? 1 : 0));
}

std::size_t
provisionalSubsampleSize(const PointGeometry& g, const SegmentationParameters& params)
{
  std::size_t size = params.provisional_points;
  const bool clean = g.noise_level <= kCleanNoiseRatio * g.spacing;
  if (clean && params.provisional_points_clean > 0 &&
      (size == 0 || params.provisional_points_clean < size))
    size = params.provisional_points_clean;
  return size > 0 && g.data.size() > size ? size : 0;
}

namespace {
// The noise level the inlier tests and the boundary cuts use: given, or measured.
double
effectiveNoiseLevel(const PointGeometry& g, const SegmentationParameters& params)
{
  return params.noise_level > 0 ? params.noise_level : g.noise_level;
}

// The boundary cuts run on noisy clouds only (label_smoothing.h).
bool
boundaryCutsApply(const PointGeometry& g, const SegmentationParameters& params)
{
  return effectiveNoiseLevel(g, params) > kCleanNoiseRatio * g.spacing;
}

double
noiseToSpacing(const PointGeometry& g, const SegmentationParameters& params)
{
  return g.spacing > 0 ? effectiveNoiseLevel(g, params) / g.spacing
                       : std::numeric_limits<double>::infinity();
}

} // namespace

void
adoptProvisionalPrimitiveNormals(PointGeometry& g, const SegmentationParameters& params,
                                 StageTimings* timings,
                                 const std::function<void(double)>& progress)
{
  validateParameters(params);
  const int pass_count = provisionalPassCount(g, params);
  if (pass_count == 0)
    return;
  if (params.boundary_smoothing > 0 && boundaryCutsApply(g, params))
    g.measured_normals = g.data.normals;
  auto clock = std::chrono::steady_clock::now();
  // The provisional segmentations are always the inlier-test cut with its joins: the
  // epsilon and count cuts have no notion of noise, and the cut asked for reads the final
  // tree, so every cut the user asks for gains from the same normals.
  SegmentationParameters provisional = params;
  provisional.cut = CutMethod::InlierTest;
  // Algorithm 2 by the nearest primitive. With the margin here as well, the noisy parts
  // gained little more (0.844 mIoU against 0.841 with it in the final segmentation only),
  // Fit4CAD nothing (0.780 against 0.781), and a clean flange's bore came out in two halves
  // (0.884 against 0.994); docs/SEGMENTATION.md "A margin in Algorithm 2".
  provisional.refinement_margin = 0;
  // No graph cuts of the boundaries (boundary_smoothing): the provisional segmentations only
  // lend their primitives' normals. With the cuts here as well, the generator's noisy parts
  // measured alike (0.869 against 0.867 at 30,000 points, 0.891 against 0.886 at 100,000),
  // but the real scans came out more fragmented (the depth camera's curvsurf_sample with its
  // preset 20 segments against 13, the milk carton 113 against 104), for 0.3 s more at
  // 100,000 noisy points (docs/SEGMENTATION.md).
  provisional.boundary_smoothing = 0;
  // Nor the tangent boundaries. With them here as well the generator's noisy parts gained a
  // little more (30k 0.917 -> 0.918, 100k 0.923 -> 0.926: pipe_elbow's normals then come from
  // the right primitive on both sides of its joins), but the stereo mug scene's table, warped
  // within the noise of a cylinder of its own size, came out a cylinder of 116,841 points, and
  // the depth camera's curvsurf_sample and the milk carton in 5 segments more each.
  provisional.tangent_boundaries = false;
  const double passes = pass_count;
  // A large cloud's subsample is chosen, and its graph built, once: only its normals change
  // from pass to pass.
  std::optional<GeometrySubsample> sub;
  if (const std::size_t size = provisionalSubsampleSize(g, params))
    sub = subsampleGeometry(g, size, params.k_graph, params.threads);
  // Reported from 0 to 1, each pass's clustering as its first 60 % (about its share of the
  // time at 1M).
  const auto report = [&](int pass, double fraction) {
    if (progress)
      progress((pass + fraction) / passes);
  };
  report(0, 0.0);
  for (int pass = 0; pass < pass_count; ++pass) {
    const auto clustering_progress = [&](std::size_t done, std::size_t all) {
      report(pass, all ? 0.6 * static_cast<double>(done) / static_cast<double>(all) : 0.6);
    };
    Segmentation seg;
    if (sub) {
      takeNormals(*sub, g);
      seg = subsampledProvisionalSegmentation(g, *sub, provisional, clustering_progress);
    } else {
      seg = segmentTree(clusterPoints(g, provisional, clustering_progress), g, provisional);
    }
    report(pass, 0.6);
    // Three noise levels keep the points a face's primitive describes and leave those
    // across a blurred edge or off the surface with their own normals; on clean data the
    // noise level is near round-off, so a twentieth of the spacing (as for superpoints)
    // keeps the choice from depending on it (scale and offset invariance). The noise and
    // quadric residuals stay those of the estimated normals, so the inlier tests keep
    // their scale. A segment of under 100 points is often a fragment whose fit is a
    // guess (a 31-point sphere's centre moved by 2e-8 of the diagonal when the part was
    // scaled by 1000, and the tree with it): its points keep their own normals.
    adoptPrimitiveNormals(seg, g.data.positions, g.data.normals,
                          std::max(3.0 * g.noise_level, 0.05 * g.spacing), 100);
    report(pass, 1.0);
  }
  if (timings)
    timings->primitive_normals += lap(clock);
}

ClusterTree
clusterPoints(const PointGeometry& geometry, const SegmentationParameters& params,
              const std::function<void(std::size_t, std::size_t)>& progress)
{
  ClusteringOptions options;
  options.primitives = params.primitives;
  options.cost_floor_rms = params.cost_floor; // the frame's diagonal is 1
  options.bbox_diagonal = 1.0;
  options.lazy_updates = params.lazy_updates;
  options.normal_weight = std::pow(params.normal_length * geometry.spacing, 2);
  if (params.superpoint_radius > 0 && !geometry.data.normals.empty()) {
    SuperpointOptions so;
    so.max_radius = params.superpoint_radius * geometry.spacing;
    so.max_normal_step = params.superpoint_normal_step * 3.14159265358979323846 / 180.0;
    so.plane_tolerance = std::max(2.5 * geometry.noise_level, 0.05 * geometry.spacing);
    so.max_size = params.superpoint_size;
    so.threads = params.threads;
    options.superpoints = growSuperpoints(geometry.data.positions, geometry.data.normals,
                                          geometry.graph, geometry.plane_residuals, so);
  }
  options.planes_inside_superpoints = params.superpoint_planes;
  options.sample_size = params.sample_size;
  options.threads = params.threads;
  options.progress = progress;
  return buildClusterTree(geometry.data, geometry.graph, options);
}

namespace {

// A segment that gained or lost points is no longer the tree node it was cut as: the nodes
// (by label) of the labels any point left or joined are forgotten.
void
forgetMovedNodes(const std::vector<std::uint32_t>& before,
                 const std::vector<std::uint32_t>& after, std::vector<NodeId>& node_of_label)
{
  for (std::size_t p = 0; p < after.size(); ++p)
    if (after[p] != before[p])
      for (const std::uint32_t label : { before[p], after[p] })
        if (label < node_of_label.size())
          node_of_label[label] = kNoNode;
}

std::vector<NodeId>
nodesOf(const Segmentation& seg)
{
  std::vector<NodeId> nodes(seg.segments.size());
  for (std::size_t s = 0; s < seg.segments.size(); ++s)
    nodes[s] = seg.segments[s].node;
  return nodes;
}

// `seg` with its points relabelled `labels` by one of the passes below, refitted: a segment
// that kept its points keeps the tree node it was cut as; `types` as makeSegmentation's.
Segmentation
relabelled(const PointGeometry& geometry, const Segmentation& seg,
           const std::vector<std::uint32_t>& labels, const SegmentFitOptions& fit,
           const SegmentationParameters& params, const std::vector<PrimitiveMask>& types = {})
{
  std::vector<NodeId> nodes = nodesOf(seg);
  forgetMovedNodes(seg.labels, labels, nodes);
  return makeSegmentation(geometry.data, labels, fit, 1.0, nodes, params.threads, types);
}

// Each segment's primitive by label (nullopt where nothing fitted).
std::vector<std::optional<Primitive>>
primitivesOf(const Segmentation& seg)
{
  std::vector<std::optional<Primitive>> primitives(seg.segments.size());
  for (std::size_t s = 0; s < seg.segments.size(); ++s)
    if (seg.segments[s].fit.ok())
      primitives[s] = seg.segments[s].fit.primitive;
  return primitives;
}

// Each segment's own type by label (`all` where nothing fitted), for a refit that keeps them.
std::vector<PrimitiveMask>
ownTypes(const Segmentation& seg, PrimitiveMask all)
{
  std::vector<PrimitiveMask> types(seg.segments.size(), all);
  for (std::size_t s = 0; s < seg.segments.size(); ++s)
    if (seg.segments[s].fit.ok())
      types[s] = maskOf(seg.segments[s].fit.type());
  return types;
}

// tau of the cuts' angle term: twice the spread of the measured normals about their segments'
// primitives, from the median angle (for a Gaussian tilt of spread tau in two directions the
// angle is Rayleigh-distributed, median 1.1774 tau). The median is the faces' interiors; the
// band along a boundary, where the term matters, is blurred more: twice that measured best
// on the generator's ten weakest noisy parts (1.5 times: 0.792; twice: 0.794; a fixed 3, 5,
// 7, 10, 20 degrees: 0.791, 0.792, 0.794, 0.792, 0.783).
double
normalSpread(const PointData& data, const std::vector<Eigen::Vector3d>& normals,
             const Segmentation& seg)
{
  std::vector<double> angles;
  angles.reserve(normals.size());
  for (const Segment& s : seg.segments) {
    if (!s.fit.ok())
      continue;
    const PrimitiveEvaluator primitive(s.fit.primitive);
    for (const PointIndex p : s.points)
      angles.push_back(std::acos(
          std::min(1.0, std::abs(primitive.normalAt(data.positions[p]).dot(normals[p])))));
  }
  if (angles.empty())
    return 0.0;
  std::nth_element(angles.begin(), angles.begin() + angles.size() / 2, angles.end());
  return 2.0 * angles[angles.size() / 2] / 1.1774;
}

// Two rounds of label_smoothing.h's cuts, each on the primitives refitted after the last
// (measured on the generator's noisy parts: one round 0.764, two 0.770, three 0.765 on the
// ten below the floor; docs/SEGMENTATION.md). Clean clouds are left alone: there the
// nearest primitive is exact, and the noise level (round-off) would truncate every distance.
constexpr int kSmoothingRounds = 2;

Segmentation
smoothSegmentBoundaries(const PointGeometry& geometry, Segmentation seg,
                        const SegmentFitOptions& fit, const SegmentationParameters& params,
                        double noise_level)
{
  const std::vector<Eigen::Vector3d>& normals =
      geometry.measured_normals.empty() ? geometry.data.normals : geometry.measured_normals;
  LabelSmoothingOptions options;
  options.noise_level = noise_level;
  options.arc_price = params.boundary_smoothing;
  if (normals.size() == geometry.data.size())
    options.normals = &normals;
  for (int round = 0; round < kSmoothingRounds; ++round) {
    // Each round on the last round's segments: their primitives, RMS and normals' spread.
    if (options.normals)
      options.normal_sigma = normalSpread(geometry.data, normals, seg);
    options.label_noise_levels.assign(seg.segments.size(), 0.0);
    for (std::size_t s = 0; s < seg.segments.size(); ++s)
      options.label_noise_levels[s] = seg.segments[s].relative_rms; // of a unit diagonal
    std::vector<std::uint32_t> smoothed = seg.labels;
    if (smoothLabels(geometry.data, geometry.graph, primitivesOf(seg), smoothed, options)
            .moved == 0)
      break;
    seg = relabelled(geometry, seg, smoothed, fit, params);
  }
  // A cut can leave a segment a few points (its others went to a neighbour): fragments
  // dissolve as after Algorithm 2 (rounds 0: the dissolution only).
  const bool fragments =
      std::any_of(seg.segments.begin(), seg.segments.end(), [&](const Segment& s) {
        return s.points.size() < params.min_segment_points;
      });
  if (fragments) {
    BoundaryRefinementOptions ro = refinementOptions(params);
    ro.max_rounds = 0;
    std::vector<std::uint32_t> labels = seg.labels;
    refineBoundaries(geometry.data, geometry.graph, labels, ro);
    seg = relabelled(geometry, seg, labels, fit, params);
  }
  return seg;
}

// The smallest part a profile split may leave, whatever min_segment_points: below about
// two dozen points a part's fit is not worth the description length it saves.
constexpr std::size_t kMinSplitPart = 24;
// A profile split's parts must lie within this many *measured* noise levels (RMS) of their
// primitives: on the generator's noisy parts they lie within 1.2, on a depth scan whose
// preset noise level is three times the measured one the pieces of a warped face did not.
constexpr double kSplitPartNoiseRatio = 1.5;

// The final segments split along their profiles (segment_splitting.h), after the boundary
// cuts: the segments are cleaner there than the joins leave them (splitting after the joins
// as well: 30k 0.909, 100k 0.906, against 0.904 and 0.912 here alone, with more fragments on
// the dense parts), and a part keeps its profile's boundary (Algorithm 2, or it and the cuts,
// after the split measured no better).
Segmentation
splitSegmentsOnProfiles(const PointGeometry& geometry, Segmentation seg,
                        const SegmentFitOptions& fit, const SegmentationParameters& params,
                        const InlierTestOptions& test)
{
  ProfileSplitOptions options;
  options.min_part_points = std::max<std::size_t>(params.min_segment_points, kMinSplitPart);
  options.max_part_rms = kSplitPartNoiseRatio * geometry.noise_level;
  std::vector<std::uint32_t> labels = seg.labels;
  std::vector<PrimitiveMask> part_types;
  if (splitCompositeSegments(geometry.data, labels, test, options, &part_types) == 0)
    return seg;
  // The parts are fitted within the types they were judged as: fitted freely, the
  // countersinks' cone bands came out as spheres (the simplest type that explains a narrow
  // band; type accuracy of the ten weak noisy parts 0.938 -> 0.947, the same labels).
  return relabelled(geometry, seg, labels, fit, params, part_types);
}

// How many more of a union's points (a fraction of them) may have normals off its primitive
// than the two segments' own primitives have, in the relative joins around the profile splits:
// 0.05 and 0.1 measured alike on the noisy parts (30k, ten weakest: 0.856 both; 1: the same),
// 0.05 best on Fit4CAD (0.791, 0.1: 0.790, no limit: 0.783, PC113 0.902 -> 0.606 in 6
// segments).
constexpr double kJoinNormalMargin = 0.05;
// The relative joins and the tangent boundaries stop where the noise reaches this fraction
// of the point spacing (the spread normals' regime, D48, begins at 0.4 at the default ratio):
// on dense noisy clouds the segments of two faces of one primitive touch through stray arcs
// across the feature between them. capsule_pin at 300,000 points with 0.2 % noise (0.6 of the
// spacing): 0.713 -> 0.549, its two shank faces joined across the groove; at 30,000 and
// 100,000 points (0.2 and 0.34 of the spacing) the pass gains (docs/SEGMENTATION.md). The
// tangent boundaries there led to the same failure (below).
constexpr double kNoisyRepairsMaxNoiseRatio = 0.4;

// The joins once more on noisy clouds, around the profile splits, with the normals read
// relative to the parts (mergeNeighboursWithRelativeNormals). By then the pieces of a narrow
// face have their own right primitives but not the right normals: the normals the test reads
// are the provisional primitives', and where the provisional segmentation merged a narrow face
// into its neighbour its points kept the neighbour's (capsule_pin's groove wall: two planes
// within 1 degree of the true one, half of their points' normals more than 25 degrees off
// it), so no union of the pieces passes the absolute normal test. The relative one asks only
// that the union's primitive disagree with the normals little more than the pieces' own do,
// and the description length keeps apart what one primitive describes worse than two
// (docs/SEGMENTATION.md "Joins after the profile splits on noisy clouds").
Segmentation
joinWithRelativeNormals(const PointGeometry& geometry, Segmentation seg,
                        const SegmentFitOptions& fit, const SegmentationParameters& params,
                        const InlierTestOptions& test)
{
  std::vector<std::uint32_t> labels = seg.labels;
  if (mergeNeighboursWithRelativeNormals(geometry.data, geometry.graph, labels, test,
                                         kJoinNormalMargin, 3, params.threads) == 0)
    return seg;
  // A segment the joins did not touch keeps its type (a profile split's part was fitted
  // within the types it was judged as); a joined one is fitted freely. The joins keep the
  // labels of the segments they join into, so no label is new.
  std::vector<PrimitiveMask> types = ownTypes(seg, params.primitives);
  for (std::size_t p = 0; p < labels.size(); ++p)
    if (labels[p] != seg.labels[p] && labels[p] < types.size())
      types[labels[p]] = params.primitives;
  return relabelled(geometry, seg, labels, fit, params, types);
}

// Tangent joins' boundaries to the middle of their bands (tangent_boundaries.h), at the
// defaults there. Band widths of 0.3, 0.5, 0.7, 1 and 2 noise levels measured 0.915, 0.918,
// 0.916, 0.917, 0.915 on the generator's 21 noisy parts (30k, with the pass in the
// provisional segmentations too; pipe_elbow 0.865, 0.900, 0.894, 0.894, 0.868); tangency
// within 6, 10 or 17 degrees 0.917, 0.918, 0.918 (17: ball_stud 0.878 -> 0.875, and a
// crease's offset is no longer free of the noise).
Segmentation
placeTangentJoins(const PointGeometry& geometry, Segmentation seg, const SegmentFitOptions& fit,
                  const SegmentationParameters& params, double noise_level)
{
  TangentBoundaryOptions options;
  options.noise_level = noise_level;
  std::vector<std::uint32_t> labels = seg.labels;
  if (placeTangentBoundaries(geometry.data, geometry.graph, primitivesOf(seg), labels, options)
          .moved == 0)
    return seg;
  // The segments keep their types: only their boundaries moved.
  return relabelled(geometry, seg, labels, fit, params, ownTypes(seg, params.primitives));
}

Segmentation
segmentTreeOfCloud(const ClusterTree& tree, const PointGeometry& geometry,
                   const SegmentationParameters& params, StageTimings* timings,
                   double cloud_density)
{
  validateParameters(params);
  StageTimings local;
  StageTimings& t = timings ? *timings : local;
  auto clock = std::chrono::steady_clock::now();
  const SegmentFitOptions fit = segmentFitOptions(params);
  InlierTestOptions test;
  test.noise_level = effectiveNoiseLevel(geometry, params);
  test.distance_factor = params.distance_factor;
  test.distance_floor = params.distance_floor;
  test.inlier_fraction = params.inlier_fraction;
  test.max_normal_angle = params.max_normal_angle * 3.14159265358979323846 / 180.0;
  test.normal_fraction = params.normal_fraction;
  test.spine_fraction = params.spine_search ? test.spine_fraction : 0.0;
  test.use_description_length = params.segment_cost > 0;
  test.segment_cost = params.segment_cost;
  test.fit = fit;
  std::vector<NodeId> cut;
  switch (params.cut) {
  case CutMethod::InlierTest:
    cut = cutByInlierTest(tree, geometry.data, test, params.threads);
    break;
  case CutMethod::StopAtFirstViolation:
    cut = cutAtRelativeError(tree, params.epsilon, RelativeErrorCut::StopAtFirstViolation);
    break;
  case CutMethod::SkipViolatingMerges:
    cut = cutAtRelativeError(tree, params.epsilon, RelativeErrorCut::SkipViolatingMerges);
    break;
  case CutMethod::SegmentCount:
    cut = cutBySegmentCount(tree, params.segment_count);
    break;
  }
  std::vector<std::uint32_t> labels = labelsOfCut(tree, cut);
  const std::vector<std::uint32_t> cut_labels = labels;
  const BoundaryRefinementOptions ro = refinementOptions(params);
  const auto refine = [&]() { refineBoundaries(geometry.data, geometry.graph, labels, ro); };
  const bool joins = params.cut == CutMethod::InlierTest && params.merge_neighbours;
  const bool noisy = boundaryCutsApply(geometry, params); // the boundary cuts' test
  if (joins && test.noise_level < params.refine_first_max_noise) {
    // Straighten the boundaries first: a segment's neighbour's points on its border (the
    // early merges' legacy) would otherwise fail the union's inlier test.
    t.cut += lap(clock);
    refine();
    t.refinement += lap(clock);
  }
  if (joins)
    mergeExplainedNeighbours(geometry.data, geometry.graph, labels, test, 3, params.threads);
  t.cut += lap(clock);
  refine();
  t.refinement += lap(clock);
  // On a clean cloud Algorithm 2 places the final boundaries, and it straightens what the
  // joins above saw ragged: two pieces of one face, each with a neighbour's points along its
  // border, fail their union's test before it and pass after. So the joins run once more
  // (stepped_shaft, clean, 100,000 points: 12 segments, 0.943 -> its 10 faces, 1.000). On a
  // noisy cloud the boundary cuts below place them, and joins here measured no better there
  // (docs/SEGMENTATION.md "Joins after Algorithm 2").
  if (joins && !noisy)
    mergeExplainedNeighbours(geometry.data, geometry.graph, labels, test, 3, params.threads);
  forgetMovedNodes(cut_labels, labels, cut);
  t.cut += lap(clock);
  Segmentation seg = makeSegmentation(geometry.data, labels, fit, 1.0, cut, params.threads);
  t.fitting += lap(clock);
  if (params.boundary_smoothing > 0 && noisy) {
    seg = smoothSegmentBoundaries(geometry, std::move(seg), fit, params, test.noise_level);
    t.refinement += lap(clock);
  }
  // The repairs of noisy clouds below, not where the noise is dense
  // (kNoisyRepairsMaxNoiseRatio).
  const bool sparse_noisy = noisy && cloud_density < kNoisyRepairsMaxNoiseRatio;
  // The tangent boundaries: on dense noisy clouds (300,000 points, noise 0.6 of the spacing)
  // rounded_box rose 0.799 -> 0.859, but capsule_pin's two shank faces, one cylinder, were
  // joined across the groove (0.713 -> 0.506) and eight weak parts fell 0.854 -> 0.832.
  if (params.tangent_boundaries && sparse_noisy) {
    seg = placeTangentJoins(geometry, std::move(seg), fit, params, test.noise_level);
    t.refinement += lap(clock);
  }
  // Profile splits on noisy clouds only: their cause is the noise (a bevel and its land
  // within it of one cylinder); on clean clouds the cut separates such faces already.
  // The relative joins before the profile splits as well: a split then sees the whole of a
  // face its pieces hid (capsule_pin at 30,000 points 0.780 -> 0.809).
  const bool relative_joins = joins && sparse_noisy;
  if (relative_joins) {
    seg = joinWithRelativeNormals(geometry, std::move(seg), fit, params, test);
    t.cut += lap(clock);
  }
  if (params.cut == CutMethod::InlierTest && params.profile_splits && noisy) {
    seg = splitSegmentsOnProfiles(geometry, std::move(seg), fit, params, test);
    t.refinement += lap(clock);
  }
  if (relative_joins) {
    seg = joinWithRelativeNormals(geometry, std::move(seg), fit, params, test);
    t.cut += lap(clock);
  }
  return seg;
}

} // namespace

Segmentation
segmentTree(const ClusterTree& tree, const PointGeometry& geometry,
            const SegmentationParameters& params, StageTimings* timings)
{
  return segmentTreeOfCloud(tree, geometry, params, timings, noiseToSpacing(geometry, params));
}

PipelineResult
runSegmentationPipeline(const std::vector<Eigen::Vector3d>& input_positions,
                        const SegmentationParameters& params,
                        const std::vector<Eigen::Vector3d>* input_normals)
{
  validateParameters(params);
  if (input_positions.empty())
    throw std::invalid_argument("runSegmentationPipeline: the cloud is empty");
  PipelineResult r;
  auto clock = std::chrono::steady_clock::now();
  if (input_normals && input_normals->size() != input_positions.size())
    throw std::invalid_argument(
        "runSegmentationPipeline: " + std::to_string(input_normals->size()) + " normals for " +
        std::to_string(input_positions.size()) + " points");
  FramedCloud cloud = frameForProcessing(input_positions);
  const NormalisedFrame& frame = cloud.frame;
  r.input_index = std::move(cloud.input_index);
  {
    const std::vector<Eigen::Vector3d> normals =
        input_normals ? gatherInOrder(*input_normals, r.input_index)
                      : std::vector<Eigen::Vector3d>();
    const KnnTable table = computeKnnTable(cloud.positions, knnColumns(params), params.threads);
    r.timings.knn = lap(clock);
    r.geometry = computePointGeometry(std::move(cloud.positions), frame, table, params,
                                      input_normals ? &normals : nullptr, &r.timings);
  }
  adoptProvisionalPrimitiveNormals(r.geometry, params, &r.timings);
  clock = std::chrono::steady_clock::now();
  r.tree = clusterPoints(r.geometry, params);
  r.timings.clustering = lap(clock);
  r.segmentation = segmentTree(r.tree, r.geometry, params, &r.timings);
  mapToInputIndices(r.segmentation, r.input_index);
  for (Segment& s : r.segmentation.segments)
    if (s.fit.ok()) {
      s.fit.primitive = frame.toInput(s.fit.primitive);
      s.fit.residual = frame.residualToInput(s.fit.residual);
    }
  return r;
}

} // namespace hps
