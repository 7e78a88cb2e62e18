#pragma once
/// \file primitive_segment_filter.h
/// \brief pcl::PrimitiveSegmentFilter: keeps (or removes) the points of the segments of chosen
/// primitive types, e.g. "drop every plane" in a processing chain.

#include <pcl_hierarchical_seg/hierarchical_primitive_segmentation.h>

#include <pcl/filters/filter_indices.h>

#include <vector>

namespace pcl {

/// A pcl::FilterIndices over pcl::HierarchicalPrimitiveSegmentation: segments the input
/// (setInputCloud / setIndices) and keeps the points of the segments whose fitted primitive
/// type is in getPrimitiveTypes() and that have at least getMinSegmentSize() points.
///
/// - setNegative(true) keeps the complement: the segmented points of every other segment.
/// - Only points that received a segment can be kept: NaN/Inf points (and points skipped
///   for a bad input normal) are never kept, in either mode; like pcl::PassThrough, they are
///   in getRemovedIndices(), which is always the complement of the output within the
///   indices (when extract_removed_indices is on).
/// - A segment that no primitive fits matches no type.
/// - The output follows the order of the indices; filter(PointCloud&) honours
///   setKeepOrganized() / setUserFilterValue() (pcl::FilterIndices).
/// - The segmentation is kept between calls: filtering the same input again with other
///   types, sizes or negation does not segment again; changing its cut parameters
///   (getSegmentation()->setEpsilon(...)) only re-cuts the tree.
/// - On failure (see HierarchicalPrimitiveSegmentation::extract) PCL_ERROR, and the output and
///   the removed indices are empty.
///
/// \code
/// pcl::PrimitiveSegmentFilter<pcl::PointXYZ> no_planes(true);
/// no_planes.setInputCloud(cloud);
/// no_planes.setPrimitiveTypes(hps::maskOf(hps::PrimitiveType::Plane));
/// no_planes.setNegative(true);  // remove the planes, keep the rest
/// pcl::PointCloud<pcl::PointXYZ> rest;
/// no_planes.filter(rest);
/// \endcode
template <typename PointT>
class PrimitiveSegmentFilter : public FilterIndices<PointT>
{
public:
  using Ptr = shared_ptr<PrimitiveSegmentFilter<PointT>>;
  using ConstPtr = shared_ptr<const PrimitiveSegmentFilter<PointT>>;
  using PointCloud = typename FilterIndices<PointT>::PointCloud;
  using PointCloudConstPtr = typename PointCloud::ConstPtr;
  using Segmentation = HierarchicalPrimitiveSegmentation<PointT, pcl::Normal>;
  using SegmentationPtr = typename Segmentation::Ptr;

  /// \param extract_removed_indices whether getRemovedIndices() is filled.
  explicit PrimitiveSegmentFilter(bool extract_removed_indices = false);

  void
  setInputCloud(const PointCloudConstPtr& cloud) override;

  /// The types whose segments are kept (hps::maskOf bits; default: none, so set them).
  void
  setPrimitiveTypes(hps::PrimitiveMask mask)
  {
    types_ = mask;
  }
  void
  setPrimitiveTypes(const std::vector<hps::PrimitiveType>& types);
  hps::PrimitiveMask
  getPrimitiveTypes() const
  {
    return types_;
  }
  /// Segments with fewer points are not kept (default 0).
  void
  setMinSegmentSize(std::size_t size)
  {
    min_segment_size_ = size;
  }
  std::size_t
  getMinSegmentSize() const
  {
    return min_segment_size_;
  }
  /// The segmentation to run (its parameters, search, normals); the filter sets its input
  /// cloud and indices. Default: one of its own with the default parameters. Null is refused.
  void
  setSegmentation(const SegmentationPtr& segmentation);
  SegmentationPtr
  getSegmentation() const
  {
    return segmentation_;
  }
  /// Shorthands for getSegmentation()->setParameters / getParameters.
  void
  setSegmentationParameters(const hps::SegmentationParameters& params)
  {
    segmentation_->setParameters(params);
  }
  const hps::SegmentationParameters&
  getSegmentationParameters() const
  {
    return segmentation_->getParameters();
  }

protected:
  using FilterIndices<PointT>::applyFilter;
  using FilterIndices<PointT>::indices_;
  using FilterIndices<PointT>::input_;
  using FilterIndices<PointT>::negative_;
  using FilterIndices<PointT>::removed_indices_;
  using FilterIndices<PointT>::extract_removed_indices_;
  using Filter<PointT>::filter_name_;

  void
  applyFilter(Indices& indices) override;

private:
  SegmentationPtr segmentation_;
  hps::PrimitiveMask types_ = 0;
  std::size_t min_segment_size_ = 0;
  /// What the segmentation was last given, so that it is only invalidated on a change.
  PointCloudConstPtr given_cloud_;
  IndicesConstPtr given_indices_;
  bool cloud_changed_ = true;
};

} // namespace pcl

#ifdef PCL_NO_PRECOMPILE
#include <pcl_hierarchical_seg/impl/primitive_segment_filter.hpp>
#endif
