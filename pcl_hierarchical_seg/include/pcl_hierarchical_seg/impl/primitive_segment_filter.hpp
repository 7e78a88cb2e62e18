#pragma once

#include <pcl_hierarchical_seg/primitive_segment_filter.h>

#include <pcl/console/print.h>

namespace pcl {

template <typename PointT>
PrimitiveSegmentFilter<PointT>::PrimitiveSegmentFilter(bool extract_removed_indices) :
  FilterIndices<PointT>(extract_removed_indices), segmentation_(new Segmentation)
{
  filter_name_ = "PrimitiveSegmentFilter";
}

template <typename PointT>
void
PrimitiveSegmentFilter<PointT>::setInputCloud(const PointCloudConstPtr& cloud)
{
  FilterIndices<PointT>::setInputCloud(cloud);
  cloud_changed_ = true;
}

template <typename PointT>
void
PrimitiveSegmentFilter<PointT>::setPrimitiveTypes(const std::vector<hps::PrimitiveType>& types)
{
  types_ = 0;
  for (const hps::PrimitiveType t : types)
    types_ |= hps::maskOf(t);
}

template <typename PointT>
void
PrimitiveSegmentFilter<PointT>::setSegmentation(const SegmentationPtr& segmentation)
{
  if (!segmentation) {
    PCL_ERROR("[pcl::PrimitiveSegmentFilter::setSegmentation] the segmentation is null\n");
    return;
  }
  segmentation_ = segmentation;
  cloud_changed_ = true;
}

template <typename PointT>
void
PrimitiveSegmentFilter<PointT>::applyFilter(Indices& indices)
{
  indices.clear();
  removed_indices_->clear();
  if (cloud_changed_ || segmentation_->getInputCloud() != input_ || given_cloud_ != input_) {
    segmentation_->setInputCloud(input_);
    given_cloud_ = input_;
    given_indices_.reset();
    cloud_changed_ = false;
  }
  if (given_indices_ != indices_) {
    segmentation_->setIndices(indices_);
    given_indices_ = indices_;
  }
  std::vector<pcl::PointIndices> clusters;
  segmentation_->extract(clusters);
  const std::vector<std::uint32_t>& labels = segmentation_->getPointLabels();
  if (labels.size() != input_->size()) {
    PCL_ERROR("[pcl::PrimitiveSegmentFilter::applyFilter] the segmentation failed\n");
    return;
  }
  const std::vector<SegmentPrimitive>& primitives = segmentation_->getSegmentPrimitives();
  std::vector<bool> selected(primitives.size());
  for (std::size_t s = 0; s < primitives.size(); ++s)
    selected[s] = primitives[s].fitted && (types_ & hps::maskOf(primitives[s].type)) &&
                  primitives[s].size >= min_segment_size_;
  indices.reserve(indices_->size());
  for (const auto i : *indices_) {
    const std::uint32_t label = labels[static_cast<std::size_t>(i)];
    const bool keep = label != hps::kUnlabelled && selected[label] != negative_;
    if (keep)
      indices.push_back(i);
    else if (extract_removed_indices_)
      removed_indices_->push_back(i);
  }
}

} // namespace pcl

#define PCL_INSTANTIATE_PrimitiveSegmentFilter(T)                                              \
  template class PCL_EXPORTS pcl::PrimitiveSegmentFilter<T>
