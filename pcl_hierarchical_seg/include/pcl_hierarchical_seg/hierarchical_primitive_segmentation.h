#pragma once
/// \file hierarchical_primitive_segmentation.h
/// \brief pcl::HierarchicalPrimitiveSegmentation: the paper's method ("Hierarchical Structure
/// Recovery of Point-Sampled Surfaces") behind the interface of pcl::RegionGrowing.

#include <pcl_hierarchical_seg/segmentation_result.h>

#include <pcl/PointIndices.h>
#include <pcl/memory.h>
#include <pcl/pcl_base.h>
#include <pcl/pcl_macros.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/search.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pcl {

/// Segments a point cloud into patches of planes, spheres, cylinders, cones and tori.
///
/// The k-NN table comes from setSearchMethod() (default: FLANN's kd-tree, as in
/// pcl::search::KdTree, asked in blocks of queries), then the core
/// (namespace hps) estimates and orients the normals (unless setInputNormals() gives them),
/// computes curvatures, builds the cluster tree of Algorithm 1, cuts it (CutMethod), runs
/// Algorithm 2 and fits each segment's primitive. Computation is in double, in a frame
/// centred on the bounding box of the segmented points in units of its diagonal, so the
/// result does not depend on the cloud's position or unit; every relative quantity (epsilon,
/// rms) is relative to that diagonal.
///
/// Points that are not finite (or whose normal is not, or is zero) are skipped: they get no
/// segment. Outputs keep the input's numbering: clusters hold indices into the input cloud,
/// the labelled and coloured clouds have one point per input point.
///
/// The geometry and the tree are kept between calls: extract() again after changing only
/// the cut or refinement parameters (epsilon, cut method, segment count, inlier test,
/// refinement, min_segment_points) re-cuts the same tree without redoing the k-NN search,
/// normals or Algorithm 1. setInputCloud, setIndices, setSearchMethod, setInputNormals and the
/// geometry parameters (k_graph, k_normals, normal weighting, splat weights, sharpening,
/// primitive normal passes) recompute everything; the clustering parameters (primitive
/// types, cost floor, lazy updates, sample size, normal length, superpoints) recompute the
/// tree. With primitive normals (the default) the clustering, inlier-test and refinement
/// parameters shape the normals too, so they recompute everything; epsilon, the cut method
/// and the segment count still re-cut the same tree. Changing a cloud or an index
/// vector in place is not seen: call setInputCloud / setIndices again.
///
/// Not thread-safe: one object per thread (each run uses getNumberOfThreads() threads).
///
/// \code
/// pcl::HierarchicalPrimitiveSegmentation<pcl::PointXYZ> seg;
/// seg.setInputCloud(cloud);
/// std::vector<pcl::PointIndices> segments;
/// seg.extract(segments);                     // largest segment first
/// for (const auto& p : seg.getSegmentPrimitives())
///   std::cout << hps::toString(p.type) << " " << p.size << "\n";
/// \endcode
template <typename PointT, typename NormalT = pcl::Normal>
class HierarchicalPrimitiveSegmentation : public pcl::PCLBase<PointT>
{
public:
  using Ptr = shared_ptr<HierarchicalPrimitiveSegmentation<PointT, NormalT>>;
  using ConstPtr = shared_ptr<const HierarchicalPrimitiveSegmentation<PointT, NormalT>>;
  using PointCloud = pcl::PointCloud<PointT>;
  using PointCloudConstPtr = typename PointCloud::ConstPtr;
  using Normals = pcl::PointCloud<NormalT>;
  using NormalsConstPtr = typename Normals::ConstPtr;
  using Search = pcl::search::Search<PointT>;
  using SearchPtr = typename Search::Ptr;
  using PointIndicesConstPtr = typename pcl::PCLBase<PointT>::PointIndicesConstPtr;
  using ProgressCallback = SegmentationProgressCallback;

  using pcl::PCLBase<PointT>::input_;
  using pcl::PCLBase<PointT>::indices_;
  using pcl::PCLBase<PointT>::initCompute;
  using pcl::PCLBase<PointT>::deinitCompute;

  HierarchicalPrimitiveSegmentation() = default;
  ~HierarchicalPrimitiveSegmentation() override = default;

  /// \name Inputs (each invalidates the cached geometry and tree)
  /// \{
  void
  setInputCloud(const PointCloudConstPtr& cloud) override;
  void
  setIndices(const IndicesPtr& indices) override;
  void
  setIndices(const IndicesConstPtr& indices) override;
  void
  setIndices(const PointIndicesConstPtr& indices) override;
  void
  setIndices(std::size_t row_start, std::size_t col_start, std::size_t nb_rows,
             std::size_t nb_cols) override;
  /// The k-NN search; it is bound to the input cloud (setInputCloud with the valid indexed
  /// points) at each geometry computation, as RegionGrowing does, and asked one query at a
  /// time. Default (null): the kd-tree pcl::KdTreeFLANN builds, of the class's own, over a
  /// copy of those points in Z-order, asked a block of queries a call: the same neighbours
  /// as a pcl::search::KdTree gives, over twice as fast at 1M points (PCL's interface opens
  /// an OpenMP region a query; DECISIONS D52). Set a search only for another structure
  /// (an octree, an organized cloud's neighbours). Its queries must be safe to run
  /// concurrently.
  void
  setSearchMethod(const SearchPtr& search);
  SearchPtr
  getSearchMethod() const
  {
    return search_;
  }
  /// Normals, one per input point, used as given (their orientation too); null (default):
  /// estimated and oriented by the core. Points whose normal is not finite or is zero are
  /// skipped.
  void
  setInputNormals(const NormalsConstPtr& normals);
  NormalsConstPtr
  getInputNormals() const
  {
    return normals_;
  }
  /// \}

  /// \name Parameters (validated: PCL_ERROR on a bad value, and extract() then fails)
  /// \{
  void
  setParameters(const hps::SegmentationParameters& params);
  const hps::SegmentationParameters&
  getParameters() const
  {
    return params_;
  }
  /// Neighbours of the connectivity graph U (paper: 10).
  void
  setGraphNeighbours(std::size_t k)
  {
    setParameter(&hps::SegmentationParameters::k_graph, k, "setGraphNeighbours");
  }
  std::size_t
  getGraphNeighbours() const
  {
    return params_.k_graph;
  }
  /// Neighbours for normals and curvatures (paper: 20 clean, up to 40 noisy).
  void
  setNormalNeighbours(std::size_t k)
  {
    setParameter(&hps::SegmentationParameters::k_normals, k, "setNormalNeighbours");
  }
  std::size_t
  getNormalNeighbours() const
  {
    return params_.k_normals;
  }
  /// Neighbours of the wide normals of noisy clouds (0 or not above the normal neighbours:
  /// off; hps::SegmentationParameters::k_normals_wide).
  void
  setWideNormalNeighbours(std::size_t k)
  {
    setParameter(&hps::SegmentationParameters::k_normals_wide, k, "setWideNormalNeighbours");
  }
  std::size_t
  getWideNormalNeighbours() const
  {
    return params_.k_normals_wide;
  }
  /// Dense noisy clouds: one round of spread normals per this noise-to-spacing ratio
  /// (0: off; hps::SegmentationParameters::normal_spread_ratio).
  void
  setNormalSpreadRatio(double ratio)
  {
    setParameter(&hps::SegmentationParameters::normal_spread_ratio, ratio,
                 "setNormalSpreadRatio");
  }
  double
  getNormalSpreadRatio() const
  {
    return params_.normal_spread_ratio;
  }
  /// Relative RMS threshold of the two epsilon cuts (paper: 0.01 of the diagonal).
  void
  setEpsilon(double epsilon)
  {
    setParameter(&hps::SegmentationParameters::epsilon, epsilon, "setEpsilon");
  }
  double
  getEpsilon() const
  {
    return params_.epsilon;
  }
  void
  setCutMethod(hps::CutMethod method)
  {
    params_.cut = method; // valid with any segment count until extract() checks the pair
  }
  hps::CutMethod
  getCutMethod() const
  {
    return params_.cut;
  }
  /// Segments of CutMethod::SegmentCount (>= 1).
  void
  setSegmentCount(std::size_t count)
  {
    setParameter(&hps::SegmentationParameters::segment_count, count, "setSegmentCount");
  }
  std::size_t
  getSegmentCount() const
  {
    return params_.segment_count;
  }
  /// The primitive types the clustering and the fits may use (hps::maskOf bits).
  void
  setPrimitiveTypes(hps::PrimitiveMask mask)
  {
    setParameter(&hps::SegmentationParameters::primitives, mask, "setPrimitiveTypes");
  }
  void
  setPrimitiveTypes(const std::vector<hps::PrimitiveType>& types);
  hps::PrimitiveMask
  getPrimitiveTypes() const
  {
    return params_.primitives;
  }
  /// Weight points by splat area, for uneven sampling (paper section 4).
  void
  setSplatWeighting(bool on)
  {
    params_.splat_weights = on;
  }
  bool
  getSplatWeighting() const
  {
    return params_.splat_weights;
  }
  /// Provisional segmentations whose primitives give the estimated normals before the tree
  /// is built (hps::SegmentationParameters::primitive_normal_passes; default 1, 0: off).
  void
  setPrimitiveNormalPasses(int passes)
  {
    params_.primitive_normal_passes = passes;
  }
  int
  getPrimitiveNormalPasses() const
  {
    return params_.primitive_normal_passes;
  }
  /// Clouds of more points than this make their provisional segmentations on an even
  /// subsample of this many, spread back and refined on every point
  /// (hps::SegmentationParameters::provisional_points; default 100,000; 0: every point).
  void
  setProvisionalPoints(std::size_t points)
  {
    setParameter(&hps::SegmentationParameters::provisional_points, points,
                 "setProvisionalPoints");
  }
  std::size_t
  getProvisionalPoints() const
  {
    return params_.provisional_points;
  }
  /// The same for a clean cloud (measured noise at most 0.02 of the point spacing), when
  /// smaller (hps::SegmentationParameters::provisional_points_clean; default 30,000; 0: as
  /// setProvisionalPoints).
  void
  setProvisionalPointsClean(std::size_t points)
  {
    setParameter(&hps::SegmentationParameters::provisional_points_clean, points,
                 "setProvisionalPointsClean");
  }
  std::size_t
  getProvisionalPointsClean() const
  {
    return params_.provisional_points_clean;
  }
  /// Algorithm 2 on the cut segments.
  void
  setRefinement(bool on)
  {
    params_.refine = on;
  }
  bool
  getRefinement() const
  {
    return params_.refine;
  }
  /// Rounds of Algorithm 2 at most (paper: 4).
  void
  setRefinementRounds(int rounds)
  {
    setParameter(&hps::SegmentationParameters::refinement_rounds, rounds,
                 "setRefinementRounds");
  }
  int
  getRefinementRounds() const
  {
    return params_.refinement_rounds;
  }
  /// Algorithm 2 moves a point only to a primitive closer than its own by this many RMS
  /// residuals of the two segments (default 1; 0: the nearest, as printed).
  void
  setRefinementMargin(double residuals)
  {
    setParameter(&hps::SegmentationParameters::refinement_margin, residuals,
                 "setRefinementMargin");
  }
  double
  getRefinementMargin() const
  {
    return params_.refinement_margin;
  }
  /// On noisy clouds, after Algorithm 2, the boundaries are placed by graph cuts
  /// (core/label_smoothing.h: the points' distances and normals against the segments'
  /// primitives): the price of a k-NN arc between two segments, in units of a point's data
  /// terms (default 0.25; 0: off).
  void
  setBoundarySmoothing(double arc_price)
  {
    setParameter(&hps::SegmentationParameters::boundary_smoothing, arc_price,
                 "setBoundarySmoothing");
  }
  double
  getBoundarySmoothing() const
  {
    return params_.boundary_smoothing;
  }
  /// On noisy clouds, the boundary of a tangent join (a pipe's leg and its bend, a fillet and
  /// its face) goes to the middle of the band where the two primitives lie within the noise
  /// of each other (core/tangent_boundaries.h; default on).
  void
  setTangentBoundaries(bool on)
  {
    params_.tangent_boundaries = on;
  }
  bool
  getTangentBoundaries() const
  {
    return params_.tangent_boundaries;
  }
  /// On noisy clouds, a cylinder, cone or torus segment is split into the two or three
  /// faces of its profile's straight pieces (a bevel and its land, a countersink and its
  /// bore) when they describe it better (core/segment_splitting.h; default on).
  void
  setProfileSplits(bool on)
  {
    params_.profile_splits = on;
  }
  bool
  getProfileSplits() const
  {
    return params_.profile_splits;
  }
  /// Segments with fewer points dissolve into their neighbours (0: keep all).
  void
  setMinSegmentPoints(std::size_t points)
  {
    params_.min_segment_points = points;
  }
  std::size_t
  getMinSegmentPoints() const
  {
    return params_.min_segment_points;
  }
  /// OpenMP threads of every stage; <= 0: all cores. The result does not depend on it.
  void
  setNumberOfThreads(int threads)
  {
    params_.threads = threads;
  }
  int
  getNumberOfThreads() const
  {
    return params_.threads;
  }
  /// Called with the stage ("knn", "geometry", "clustering", "segmentation") and the
  /// fraction done, from the calling thread.
  void
  setProgressCallback(ProgressCallback callback)
  {
    progress_ = std::move(callback);
  }
  const ProgressCallback&
  getProgressCallback() const
  {
    return progress_;
  }
  /// \}

  /// Segments the cloud: one PointIndices per segment, largest first, indices into the input
  /// cloud in ascending order. On misuse (no or empty cloud, fewer than 10 valid points, k
  /// not smaller than the valid point count, bad parameters, normals of another size,
  /// indices out of range) prints PCL_ERROR and leaves `clusters` and every result empty.
  virtual void
  extract(std::vector<pcl::PointIndices>& clusters);

  /// Re-cuts into `count` segments (CutMethod::SegmentCount, kept in the parameters) and
  /// extracts; cheap once the tree exists.
  std::vector<pcl::PointIndices>
  cutBySegmentCount(std::size_t count);

  /// The points of a tree node (a region of section 6.1) after a LOCAL Algorithm 2: the node
  /// becomes one cluster, and only it and the current segments adjacent to it take part, so
  /// its boundary snaps to its primitive. Ascending input indices. The current segmentation
  /// is not changed. False (and PCL_ERROR) without a result or for an unknown node.
  bool
  refineSelection(hps::NodeId node, pcl::Indices& indices) const;

  /// The points of a tree node as ascending input indices (no refinement); false for an
  /// unknown node or without a tree.
  bool
  segmentAtNode(hps::NodeId node, pcl::Indices& indices) const
  {
    return state_.nodeIndices(node, indices);
  }
  /// The leaf of an input point (start of a leaf-to-root walk, ClusterTree::pathToRoot), or
  /// hps::kNoNode for a skipped point or without a tree.
  hps::NodeId
  getLeafOfPoint(pcl::index_t index) const
  {
    return state_.leafOf(index);
  }
  /// The segment holding an input point (as RegionGrowing::getSegmentFromPoint, from the last
  /// extract()); empty when the point has none.
  void
  getSegmentFromPoint(pcl::index_t index, pcl::PointIndices& segment) const;

  /// \name Results of the last extract() (empty after a failure)
  /// \{
  /// Per segment, in the order of extract()'s clusters.
  const std::vector<SegmentPrimitive>&
  getSegmentPrimitives() const
  {
    return state_.primitives();
  }
  /// The tree of Algorithm 1 over the valid points (tree point p is input point
  /// getTreePointIndices()[p]); primitives in the frame (getFrame()).
  const hps::ClusterTree&
  getHierarchy() const
  {
    return state_.tree();
  }
  /// Input-cloud index of every tree point. Not ascending: the tree's points are the valid
  /// points in a spatial (Z-) order, which keeps the stages' neighbour reads in cache.
  const pcl::Indices&
  getTreePointIndices() const
  {
    return state_.rows();
  }
  /// The tree point of an input point (getTreePointIndices()[p] == index), or -1 for a
  /// skipped or not indexed point, or before the first extract().
  std::int64_t
  getTreePointOfIndex(pcl::index_t index) const
  {
    return state_.treePointOf(index);
  }
  /// Framed positions, oriented normals, curvatures (1/frame unit), U, noise level.
  const hps::PointGeometry&
  getPointGeometry() const
  {
    return state_.geometry();
  }
  /// The frame the core computed in (NormalisedFrame::toInput maps back).
  const hps::NormalisedFrame&
  getFrame() const
  {
    return state_.frame();
  }
  /// The core's segmentation: labels in tree point order, primitives in the frame.
  const hps::Segmentation&
  getSegmentation() const
  {
    return state_.segmentation();
  }
  /// Segment label per input point; hps::kUnlabelled (4294967295) for skipped points.
  const std::vector<std::uint32_t>&
  getPointLabels() const
  {
    return state_.labels();
  }
  /// One point per input point (same width, height, header), coloured by segment with
  /// segmentColour(): pcl::GlasbeyLUT, BLACK for points without a segment. Null without a
  /// result (as RegionGrowing).
  pcl::PointCloud<pcl::PointXYZRGB>::Ptr
  getColoredCloud() const;
  /// One point per input point: its x y z and its segment label (hps::kUnlabelled for
  /// skipped points). Null without a result.
  pcl::PointCloud<pcl::PointXYZL>::Ptr
  getLabelledCloud() const;
  /// Seconds per stage of the last extract(); stages it did not have to redo are 0.
  const hps::StageTimings&
  getTimings() const
  {
    return state_.timings();
  }
  /// How many times the geometry (k-NN, normals, curvatures) / the tree were computed.
  std::size_t
  getGeometryComputationCount() const
  {
    return state_.geometryCount();
  }
  std::size_t
  getTreeBuildCount() const
  {
    return state_.treeCount();
  }
  /// \}

protected:
  /// Gathers the valid points of the input into the state; false after PCL_ERROR.
  bool
  gatherPoints();

  /// One point per input point with its x y z, set_label(point, label) doing the rest; null
  /// without a result.
  template <typename PointOutT, typename SetLabel>
  typename pcl::PointCloud<PointOutT>::Ptr
  perInputPoint(SetLabel set_label) const;

  template <typename Member, typename Value>
  void
  setParameter(Member hps::SegmentationParameters::*member, Value value, const char* setter)
  {
    params_.*member = value;
    hps::SegmentationParameters probe; // the value alone, against the defaults
    probe.*member = value;
    checkSegmentationParameters(probe, "HierarchicalPrimitiveSegmentation", setter);
  }

  SearchPtr search_;
  NormalsConstPtr normals_;
  hps::SegmentationParameters params_;
  ProgressCallback progress_;
  HierarchicalSegmentationState state_;

public:
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};

} // namespace pcl

#ifdef PCL_NO_PRECOMPILE
#include <pcl_hierarchical_seg/impl/hierarchical_primitive_segmentation.hpp>
#endif
