#pragma once
/// \file segmentation_result.h
/// \brief The non-template part of pcl::HierarchicalPrimitiveSegmentation: the per-segment
/// result, the segment colours, and the state that runs the core's stages on gathered points
/// and keeps their results so that re-cutting the tree is cheap.
///
/// The template class only gathers the valid points of a cloud (and their normals) into Eigen
/// arrays and runs the k-NN search; everything else happens here, compiled once.

#include <pcl_hierarchical_seg/core/segmentation_pipeline.h>

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/point_types.h>
#include <pcl/types.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace pcl {

/// One segment's primitive, as HierarchicalPrimitiveSegmentation::getSegmentPrimitives()
/// reports it.
struct SegmentPrimitive
{
  /// The fitted type; Plane (with empty coefficients) when `fitted` is false.
  hps::PrimitiveType type = hps::PrimitiveType::Plane;
  /// In the input cloud's units and PCL's layouts (primitive_coefficients.h); empty when no
  /// primitive fits the segment.
  pcl::ModelCoefficients coefficients;
  /// RMS distance of the segment's points to the primitive, relative to the bounding-box
  /// diagonal of the segmented points (0 when not fitted).
  double rms = 0;
  /// Number of points.
  std::size_t size = 0;
  /// Whether a primitive fits the segment (false e.g. for collinear points).
  bool fitted = false;
};

/// The colour of a segment: pcl::GlasbeyLUT::at(label % GlasbeyLUT::size()), so colours are
/// stable from run to run; black (0, 0, 0, which the LUT does not contain) for
/// hps::kUnlabelled.
pcl::RGB
segmentColour(std::uint32_t label);

/// Runs hps::validateParameters; on failure prints
/// PCL_ERROR("[pcl::<class_name>::<method>] invalid parameter: ...") and returns false.
bool
checkSegmentationParameters(const hps::SegmentationParameters& params, const char* class_name,
                            const char* method);

/// Signature of progress reports: the stage ("knn", "geometry", "clustering",
/// "segmentation") and the fraction of it done, in [0, 1].
using SegmentationProgressCallback =
    std::function<void(const std::string& stage, double fraction)>;

/// The stages of the method on the valid points of one cloud, with their cached results.
///
/// The geometry (k-NN table, normals, curvatures, U) depends on the points and the geometry
/// parameters, the tree on the geometry and the clustering parameters; run() recomputes only
/// what the parameters or points invalidated, so a change of the cut parameters costs only
/// the cut, Algorithm 2 and the fits. Not thread-safe: one object per thread.
class HierarchicalSegmentationState
{
public:
  /// The k-NN table of the points `rows` (input-cloud indices) with `k` columns, distances
  /// in the input's units (hps::computeKnnTable).
  using KnnFunction = std::function<hps::KnnTable(const pcl::Indices& rows, std::size_t k)>;

  /// Fewest valid points extract() accepts.
  static constexpr std::size_t kMinimumPoints = 10;

  /// The points changed (cloud, indices, normals or search): the next run() recomputes all.
  void
  invalidate();
  /// Whether setPoints() must be called before run().
  bool
  needsPoints() const
  {
    return !points_set_;
  }
  /// The valid points: `rows` their input-cloud indices (ascending, distinct), `positions`
  /// in input units, `normals` (input normals, one per row) or empty to estimate them. The
  /// tree's points are these in hps::processingOrder (rows()).
  void
  setPoints(std::size_t input_size, pcl::Indices rows, std::vector<Eigen::Vector3d> positions,
            std::vector<Eigen::Vector3d> normals);

  /// Runs the stages that are out of date and fills `clusters` (input indices, largest
  /// segment first). On failure prints PCL_ERROR prefixed with `caller`, clears the results
  /// and `clusters`, and returns false.
  bool
  run(const hps::SegmentationParameters& params, const KnnFunction& knn,
      const SegmentationProgressCallback& progress, const char* caller,
      std::vector<pcl::PointIndices>& clusters);

  /// Drops the results (not the cached geometry).
  void
  clearResults();

  /// Whether run() last succeeded.
  bool
  hasResult() const
  {
    return has_result_;
  }
  const hps::NormalisedFrame&
  frame() const
  {
    return geometry_.frame;
  }
  const hps::PointGeometry&
  geometry() const
  {
    return geometry_;
  }
  const hps::ClusterTree&
  tree() const
  {
    return tree_;
  }
  /// Labels in tree point order; primitives in the frame.
  const hps::Segmentation&
  segmentation() const
  {
    return segmentation_;
  }
  /// Input-cloud index of every tree point (the points in processingOrder, not ascending).
  const pcl::Indices&
  rows() const
  {
    return rows_;
  }
  /// Segment label of every input point (hps::kUnlabelled for skipped or unassigned ones).
  const std::vector<std::uint32_t>&
  labels() const
  {
    return labels_;
  }
  const std::vector<SegmentPrimitive>&
  primitives() const
  {
    return primitives_;
  }
  const hps::StageTimings&
  timings() const
  {
    return timings_;
  }
  /// How many times the geometry / the tree were computed since construction.
  std::size_t
  geometryCount() const
  {
    return geometry_count_;
  }
  std::size_t
  treeCount() const
  {
    return tree_count_;
  }

  /// The input indices (ascending) of a tree node's points; false, and `indices` empty,
  /// when there is no tree or no such node.
  bool
  nodeIndices(hps::NodeId node, pcl::Indices& indices) const;
  /// The tree node of an input point's leaf, or hps::kNoNode.
  hps::NodeId
  leafOf(pcl::index_t input_index) const;
  /// The tree point of an input point (rows()[p] == input_index), or -1 for a point that is
  /// not in the tree (skipped, not indexed, out of range).
  std::int64_t
  treePointOf(pcl::index_t input_index) const;
  /// The node's points after a local Algorithm 2 (see
  /// HierarchicalPrimitiveSegmentation::refineSelection), as ascending input indices.
  bool
  refineSelection(hps::NodeId node, const hps::SegmentationParameters& params,
                  const char* caller, pcl::Indices& indices) const;

private:
  void
  computeGeometry(const hps::SegmentationParameters& params, const KnnFunction& knn,
                  const SegmentationProgressCallback& progress);
  void
  collectResults(std::vector<pcl::PointIndices>& clusters);

  bool points_set_ = false;
  bool geometry_valid_ = false;
  bool tree_valid_ = false;
  bool has_result_ = false;
  std::size_t input_size_ = 0;
  pcl::Indices rows_;
  std::vector<pcl::index_t> tree_point_of_; ///< inverse of rows_ over the input, -1: none
  std::vector<Eigen::Vector3d> framed_;  ///< the points in frame_ until the geometry holds them
  std::vector<Eigen::Vector3d> normals_; ///< input normals (empty: estimated)
  hps::NormalisedFrame frame_;
  hps::SegmentationParameters geometry_params_, tree_params_; ///< what the cache was made with
  hps::PointGeometry geometry_;
  hps::ClusterTree tree_;
  hps::Segmentation segmentation_;
  std::vector<std::uint32_t> labels_;
  std::vector<SegmentPrimitive> primitives_;
  hps::StageTimings timings_;
  std::size_t geometry_count_ = 0, tree_count_ = 0;
};

} // namespace pcl
