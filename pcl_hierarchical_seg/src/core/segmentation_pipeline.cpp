#include <pcl_hierarchical_seg/core/normal_orientation.h>
#include <pcl_hierarchical_seg/core/segmentation_pipeline.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>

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

double
median(std::vector<double> v)
{
  if (v.empty())
    return 0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}
} // namespace

const char*
toString(CutMethod method)
{
  switch (method) {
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
}

PointGeometry
computePointGeometry(std::vector<Eigen::Vector3d> framed_positions,
                     const NormalisedFrame& frame, const KnnTable& table,
                     const SegmentationParameters& params,
                     const std::vector<Eigen::Vector3d>* input_normals, StageTimings* timings)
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
  g.plane_residuals = std::move(estimate.plane_residuals);
  g.noise_level = median(g.plane_residuals);
  g.graph = symmetricKnnGraph(table, table.columnsFor(params.k_graph));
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
    t.normals += lap(clock);
    orientNormals(g.data.positions, g.graph, g.data.normals);
    t.orientation += lap(clock);
  }

  CurvatureEstimationParams cp;
  cp.k = table.columnsFor(params.k_normals);
  cp.threads = params.threads;
  g.data.curvatures =
      estimateCurvatures(g.data.positions, g.data.normals, table, cp).curvatures;
  t.curvatures += lap(clock);
  (void)params.splat_weights; // splat weights: wired in once the estimator lands
  t.weights += lap(clock);
  return g;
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
  options.sample_size = params.sample_size;
  options.threads = params.threads;
  options.progress = progress;
  return buildClusterTree(geometry.data, geometry.graph, options);
}

Segmentation
segmentTree(const ClusterTree& tree, const PointGeometry& geometry,
            const SegmentationParameters& params, StageTimings* timings)
{
  validateParameters(params);
  StageTimings local;
  StageTimings& t = timings ? *timings : local;
  auto clock = std::chrono::steady_clock::now();
  std::vector<NodeId> cut;
  switch (params.cut) {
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
  t.cut += lap(clock);

  SegmentFitOptions fit;
  fit.primitives = params.primitives;
  fit.selection.residual_floor = params.cost_floor;
  fit.geometric_refinement = params.geometric_polish;
  if (params.refine && params.refinement_rounds > 0) {
    BoundaryRefinementOptions ro;
    ro.max_rounds = params.refinement_rounds;
    ro.fit = fit;
    ro.fit.geometric_refinement = false; // the rounds only need distances; polish once, below
    ro.threads = params.threads;
    const std::vector<std::uint32_t> before = labels;
    refineBoundaries(geometry.data, geometry.graph, labels, ro);
    // A segment that gained or lost points is no longer the tree node it was cut as.
    for (std::size_t p = 0; p < labels.size(); ++p)
      if (labels[p] != before[p]) {
        cut[before[p]] = kNoNode;
        if (labels[p] < cut.size())
          cut[labels[p]] = kNoNode;
      }
  }
  t.refinement += lap(clock);
  Segmentation seg = makeSegmentation(geometry.data, labels, fit, 1.0, cut, params.threads);
  t.fitting += lap(clock);
  return seg;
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
  const NormalisedFrame frame = NormalisedFrame::of(input_positions);
  std::vector<Eigen::Vector3d> framed(input_positions.size());
  for (std::size_t i = 0; i < framed.size(); ++i)
    framed[i] = frame.toFrame(input_positions[i]);
  const KnnTable table =
      computeKnnTable(framed, std::max(params.k_graph, params.k_normals), params.threads);
  r.timings.knn = lap(clock);
  r.geometry =
      computePointGeometry(std::move(framed), frame, table, params, input_normals, &r.timings);
  clock = std::chrono::steady_clock::now();
  r.tree = clusterPoints(r.geometry, params);
  r.timings.clustering = lap(clock);
  r.segmentation = segmentTree(r.tree, r.geometry, params, &r.timings);
  for (Segment& s : r.segmentation.segments)
    if (s.fit.ok()) {
      s.fit.primitive = frame.toInput(s.fit.primitive);
      s.fit.residual = frame.residualToInput(s.fit.residual);
    }
  return r;
}

} // namespace hps
