#include <pcl_hierarchical_seg/core/spatial_order.h>
#include <pcl_hierarchical_seg/io/config.h>
#include <pcl_hierarchical_seg/primitive_coefficients.h>
#include <pcl_hierarchical_seg/segmentation_result.h>

#include <pcl/common/colors.h>
#include <pcl/console/print.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <stdexcept>

namespace pcl {

namespace {
/// Seconds since `start`.
double
secondsSince(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// The parameters clusterPoints reads.
bool
sameTreeParameters(const hps::SegmentationParameters& a, const hps::SegmentationParameters& b)
{
  return a.primitives == b.primitives && a.cost_floor == b.cost_floor &&
         a.lazy_updates == b.lazy_updates && a.sample_size == b.sample_size &&
         a.normal_length == b.normal_length && a.superpoint_radius == b.superpoint_radius &&
         a.superpoint_normal_step == b.superpoint_normal_step &&
         a.superpoint_size == b.superpoint_size && a.superpoint_planes == b.superpoint_planes;
}

/// Everything a provisional segmentation of the primitive normals reads: every parameter
/// (the field table of io/config.h, so a new one cannot be forgotten) except those of the
/// final cut alone (the provisional cut is the inlier test without the refinement margin,
/// adoptProvisionalPrimitiveNormals) and the thread count.
bool
sameProvisionalParameters(hps::SegmentationParameters a, hps::SegmentationParameters b)
{
  for (hps::SegmentationParameters* p : { &a, &b }) {
    p->cut = hps::CutMethod::InlierTest;
    p->epsilon = 0;
    p->segment_count = 0;
    p->refinement_margin = 0;
    p->threads = 0;
  }
  return hps::listParameters(a) == hps::listParameters(b);
}

/// The parameters computePointGeometry and adoptProvisionalPrimitiveNormals read (threads do
/// not change their result).
bool
sameGeometryParameters(const hps::SegmentationParameters& a,
                       const hps::SegmentationParameters& b)
{
  if (a.primitive_normal_passes > 0 || b.primitive_normal_passes > 0)
    return sameProvisionalParameters(a, b);
  return a.k_graph == b.k_graph && a.k_normals == b.k_normals &&
         a.k_normals_wide == b.k_normals_wide &&
         a.normal_spread_ratio == b.normal_spread_ratio &&
         a.normal_weighting == b.normal_weighting && a.splat_weights == b.splat_weights &&
         a.sharpen_normals == b.sharpen_normals;
}

void
report(const SegmentationProgressCallback& progress, const char* stage, double fraction)
{
  if (progress)
    progress(stage, fraction);
}
} // namespace

pcl::RGB
segmentColour(std::uint32_t label)
{
  if (label == hps::kUnlabelled)
    return pcl::RGB(0, 0, 0);
  return pcl::GlasbeyLUT::at(label % pcl::GlasbeyLUT::size());
}

bool
checkSegmentationParameters(const hps::SegmentationParameters& params, const char* class_name,
                            const char* method)
{
  try {
    hps::validateParameters(params);
  } catch (const std::invalid_argument& e) {
    PCL_ERROR("[pcl::%s::%s] %s\n", class_name, method, e.what());
    return false;
  }
  return true;
}

void
HierarchicalSegmentationState::invalidate()
{
  points_set_ = geometry_valid_ = tree_valid_ = false;
  rows_.clear();
  tree_point_of_.clear();
  framed_.clear();
  normals_.clear();
  geometry_ = hps::PointGeometry();
  tree_ = hps::ClusterTree();
  clearResults();
}

void
HierarchicalSegmentationState::setPoints(std::size_t input_size, pcl::Indices rows,
                                         std::vector<Eigen::Vector3d> positions,
                                         std::vector<Eigen::Vector3d> normals)
{
  invalidate();
  input_size_ = input_size;
  // The core computes around the bounding-box centre in units of its diagonal (positions far
  // from the origin or in any unit give the same framed points), and on the points in its
  // processing order: tree point p is row input_index[p].
  hps::FramedCloud cloud = hps::frameForProcessing(positions);
  frame_ = cloud.frame;
  framed_ = std::move(cloud.positions);
  rows_ = hps::gatherInOrder(rows, cloud.input_index);
  normals_ = hps::gatherInOrder(normals, cloud.input_index);
  tree_point_of_.assign(input_size, -1);
  for (std::size_t p = 0; p < rows_.size(); ++p)
    tree_point_of_[static_cast<std::size_t>(rows_[p])] = static_cast<pcl::index_t>(p);
  points_set_ = true;
}

void
HierarchicalSegmentationState::clearResults()
{
  has_result_ = false;
  segmentation_ = hps::Segmentation();
  labels_.clear();
  primitives_.clear();
}

void
HierarchicalSegmentationState::computeGeometry(const hps::SegmentationParameters& params,
                                               const KnnFunction& knn,
                                               const SegmentationProgressCallback& progress)
{
  // Once a geometry exists it holds the framed points unchanged, so they are not kept twice
  // (24 B a point): taken back from it for a new one, dropped when it is made.
  if (framed_.empty())
    framed_ = std::move(geometry_.data.positions);
  geometry_ = hps::PointGeometry();
  {
    const auto start = std::chrono::steady_clock::now();
    report(progress, "knn", 0);
    // The search ranked in the input's units; the core reads frame units. The distances are
    // recomputed from the framed points in double rather than rescaled, so they are the same
    // whatever the input's scale and offset.
    const auto framedSearch = [&](std::size_t k) {
      hps::KnnTable table = knn(rows_, k);
      for (std::size_t i = 0; i < table.size(); ++i)
        for (std::size_t c = 0; c < table.k; ++c)
          table.sq_distances[i * table.k + c] =
              static_cast<float>((framed_[i] - framed_[table.row(i)[c]]).squaredNorm());
      return table;
    };
    const hps::KnnTable table = framedSearch(hps::knnColumns(params));
    timings_.knn = secondsSince(start);
    report(progress, "knn", 1);
    report(progress, "geometry", 0);
    geometry_ = hps::computePointGeometry(framed_, frame_, table, params,
                                          normals_.empty() ? nullptr : &normals_, &timings_,
                                          framedSearch);
  }
  std::vector<Eigen::Vector3d>().swap(framed_);
  report(progress, "geometry", 1);
  // After the table is gone: a pass holds a tree and a cut (segmentation_pipeline.h). The
  // stage is reported only when a pass runs.
  hps::adoptProvisionalPrimitiveNormals(geometry_, params, &timings_, [&](double fraction) {
    report(progress, "primitive_normals", fraction);
  });
}

bool
HierarchicalSegmentationState::run(const hps::SegmentationParameters& params,
                                   const KnnFunction& knn,
                                   const SegmentationProgressCallback& progress,
                                   const char* caller, std::vector<pcl::PointIndices>& clusters)
{
  clusters.clear();
  timings_ = hps::StageTimings();
  const auto fail = [&](const std::string& why) {
    PCL_ERROR("[%s] %s\n", caller, why.c_str());
    clearResults();
    return false;
  };
  try {
    hps::validateParameters(params);
  } catch (const std::invalid_argument& e) {
    return fail(e.what());
  }
  if (!points_set_)
    return fail("no input points (call setInputCloud)");
  if (input_size_ == 0)
    return fail("the input cloud is empty");
  if (rows_.size() < kMinimumPoints)
    return fail(std::to_string(rows_.size()) + " valid (finite, indexed) points of " +
                std::to_string(input_size_) + "; at least " + std::to_string(kMinimumPoints) +
                " are needed");
  const std::size_t k = hps::knnColumns(params);
  if (k >= rows_.size())
    return fail("k_graph and k_normals (" + std::to_string(k) +
                ") must be smaller than the number of valid points (" +
                std::to_string(rows_.size()) + ")");

  try {
    if (!geometry_valid_ || !sameGeometryParameters(params, geometry_params_)) {
      geometry_valid_ = tree_valid_ = false;
      computeGeometry(params, knn, progress);
      geometry_params_ = params;
      geometry_valid_ = true;
      ++geometry_count_;
    }
    if (!tree_valid_ || !sameTreeParameters(params, tree_params_)) {
      tree_valid_ = false;
      const auto start = std::chrono::steady_clock::now();
      report(progress, "clustering", 0);
      tree_ = hps::clusterPoints(geometry_, params, [&](std::size_t done, std::size_t total) {
        report(progress, "clustering", total ? static_cast<double>(done) / total : 1.0);
      });
      timings_.clustering = secondsSince(start);
      report(progress, "clustering", 1);
      tree_params_ = params;
      tree_valid_ = true;
      ++tree_count_;
    }
    report(progress, "segmentation", 0);
    segmentation_ = hps::segmentTree(tree_, geometry_, params, &timings_);
    report(progress, "segmentation", 1);
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  collectResults(clusters);
  has_result_ = true;
  return true;
}

void
HierarchicalSegmentationState::collectResults(std::vector<pcl::PointIndices>& clusters)
{
  labels_.assign(input_size_, hps::kUnlabelled);
  for (std::size_t p = 0; p < rows_.size(); ++p)
    labels_[static_cast<std::size_t>(rows_[p])] = segmentation_.labels[p];
  clusters.assign(segmentation_.segments.size(), pcl::PointIndices());
  primitives_.assign(segmentation_.segments.size(), SegmentPrimitive());
  for (std::size_t s = 0; s < segmentation_.segments.size(); ++s) {
    const hps::Segment& segment = segmentation_.segments[s];
    auto& out = clusters[s].indices;
    out.reserve(segment.points.size());
    for (const hps::PointIndex p : segment.points)
      out.push_back(rows_[p]);
    std::sort(out.begin(), out.end()); // tree points are in processing order
    SegmentPrimitive& primitive = primitives_[s];
    primitive.size = segment.points.size();
    if (segment.fit.ok()) {
      primitive.type = segment.fit.type();
      primitive.coefficients = hps::toModelCoefficients(frame_.toInput(segment.fit.primitive));
      primitive.rms = segment.relative_rms;
      primitive.fitted = true;
    }
  }
}

bool
HierarchicalSegmentationState::nodeIndices(hps::NodeId node, pcl::Indices& indices) const
{
  indices.clear();
  if (!tree_valid_ || node >= tree_.nodeCount())
    return false;
  for (const hps::PointIndex p : tree_.points(node))
    indices.push_back(rows_[p]);
  std::sort(indices.begin(), indices.end());
  return true;
}

hps::NodeId
HierarchicalSegmentationState::leafOf(pcl::index_t input_index) const
{
  const std::int64_t p = treePointOf(input_index);
  if (!tree_valid_ || p < 0)
    return hps::kNoNode;
  return tree_.leafOf(static_cast<hps::PointIndex>(p));
}

std::int64_t
HierarchicalSegmentationState::treePointOf(pcl::index_t input_index) const
{
  if (input_index < 0 || static_cast<std::size_t>(input_index) >= tree_point_of_.size())
    return -1;
  return tree_point_of_[static_cast<std::size_t>(input_index)];
}

bool
HierarchicalSegmentationState::refineSelection(hps::NodeId node,
                                               const hps::SegmentationParameters& params,
                                               const char* caller, pcl::Indices& indices) const
{
  indices.clear();
  if (!has_result_) {
    PCL_ERROR("[%s] no segmentation yet (call extract first)\n", caller);
    return false;
  }
  if (node >= tree_.nodeCount()) {
    PCL_ERROR("[%s] node %u does not exist (the tree has %zu nodes)\n", caller, node,
              tree_.nodeCount());
    return false;
  }
  // The selection becomes a label of its own; only it and the current segments adjacent to
  // it take part in Algorithm 2 (the local variant, boundary_refinement.h).
  std::vector<std::uint32_t> labels = segmentation_.labels;
  const auto selected = static_cast<std::uint32_t>(segmentation_.segments.size());
  for (const hps::PointIndex p : tree_.points(node))
    labels[p] = selected;
  std::vector<bool> movable(selected + 1, false);
  movable[selected] = true;
  for (const std::uint32_t l : hps::adjacentLabels(geometry_.graph, labels, selected))
    movable[l] = true;
  hps::BoundaryRefinementOptions options;
  options.max_rounds = std::max(params.refinement_rounds, 1);
  options.fit = hps::segmentFitOptions(params);
  // Closed forms only: a wheel step in the viewer must answer at once (segmentTree's rounds
  // polish theirs, refinementOptions in segmentation_pipeline.cpp).
  options.fit.geometric_refinement = false;
  options.threads = params.threads;
  try {
    hps::refineBoundaries(geometry_.data, geometry_.graph, labels, options, &movable);
  } catch (const std::exception& e) {
    PCL_ERROR("[%s] %s\n", caller, e.what());
    return false;
  }
  for (std::size_t p = 0; p < labels.size(); ++p)
    if (labels[p] == selected)
      indices.push_back(rows_[p]);
  std::sort(indices.begin(), indices.end());
  return true;
}

} // namespace pcl
