#pragma once

#include <pcl_hierarchical_seg/hierarchical_primitive_segmentation.h>
#include <pcl_hierarchical_seg/neighbour_search.h>

#include <pcl/common/point_tests.h>
#include <pcl/console/print.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <cmath>

namespace pcl {
namespace hierarchical_segmentation_detail {
constexpr const char* kExtract = "pcl::HierarchicalPrimitiveSegmentation::extract";
} // namespace hierarchical_segmentation_detail

template <typename PointT, typename NormalT>
void
HierarchicalPrimitiveSegmentation<PointT, NormalT>::setInputCloud(
    const PointCloudConstPtr& cloud)
{
  pcl::PCLBase<PointT>::setInputCloud(cloud);
  state_.invalidate();
}

template <typename PointT, typename NormalT>
void
HierarchicalPrimitiveSegmentation<PointT, NormalT>::setIndices(const IndicesPtr& indices)
{
  pcl::PCLBase<PointT>::setIndices(indices);
  state_.invalidate();
}

template <typename PointT, typename NormalT>
void
HierarchicalPrimitiveSegmentation<PointT, NormalT>::setIndices(const IndicesConstPtr& indices)
{
  pcl::PCLBase<PointT>::setIndices(indices);
  state_.invalidate();
}

template <typename PointT, typename NormalT>
void
HierarchicalPrimitiveSegmentation<PointT, NormalT>::setIndices(
    const PointIndicesConstPtr& indices)
{
  pcl::PCLBase<PointT>::setIndices(indices);
  state_.invalidate();
}

template <typename PointT, typename NormalT>
void
HierarchicalPrimitiveSegmentation<PointT, NormalT>::setIndices(std::size_t row_start,
                                                               std::size_t col_start,
                                                               std::size_t nb_rows,
                                                               std::size_t nb_cols)
{
  pcl::PCLBase<PointT>::setIndices(row_start, col_start, nb_rows, nb_cols);
  state_.invalidate();
}

template <typename PointT, typename NormalT>
void
HierarchicalPrimitiveSegmentation<PointT, NormalT>::setSearchMethod(const SearchPtr& search)
{
  search_ = search;
  state_.invalidate();
}

template <typename PointT, typename NormalT>
void
HierarchicalPrimitiveSegmentation<PointT, NormalT>::setInputNormals(
    const NormalsConstPtr& normals)
{
  normals_ = normals;
  state_.invalidate();
}

template <typename PointT, typename NormalT>
void
HierarchicalPrimitiveSegmentation<PointT, NormalT>::setParameters(
    const hps::SegmentationParameters& params)
{
  params_ = params;
  checkSegmentationParameters(params_, "HierarchicalPrimitiveSegmentation", "setParameters");
}

template <typename PointT, typename NormalT>
void
HierarchicalPrimitiveSegmentation<PointT, NormalT>::setPrimitiveTypes(
    const std::vector<hps::PrimitiveType>& types)
{
  hps::PrimitiveMask mask = 0;
  for (const hps::PrimitiveType t : types)
    mask |= hps::maskOf(t);
  setPrimitiveTypes(mask);
}

template <typename PointT, typename NormalT>
bool
HierarchicalPrimitiveSegmentation<PointT, NormalT>::gatherPoints()
{
  using hierarchical_segmentation_detail::kExtract;
  const PointCloud& cloud = *input_;
  if (normals_ && normals_->size() != cloud.size()) {
    PCL_ERROR("[%s] %zu normals for %zu points\n", kExtract, normals_->size(), cloud.size());
    return false;
  }
  // The valid points, ascending and distinct, so that the tree's point order does not
  // depend on the order of the given indices.
  pcl::Indices rows;
  rows.reserve(indices_->size());
  for (const auto i : *indices_) {
    if (i < 0 || static_cast<std::size_t>(i) >= cloud.size()) {
      PCL_ERROR("[%s] index %d is out of range (the cloud has %zu points)\n", kExtract,
                static_cast<int>(i), cloud.size());
      return false;
    }
    if (!pcl::isFinite(cloud[i]))
      continue;
    if (normals_) {
      const NormalT& n = (*normals_)[i];
      if (!std::isfinite(n.normal_x) || !std::isfinite(n.normal_y) ||
          !std::isfinite(n.normal_z) || (n.normal_x == 0 && n.normal_y == 0 && n.normal_z == 0))
        continue;
    }
    rows.push_back(i);
  }
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  std::vector<Eigen::Vector3d> positions(rows.size()), normals;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const PointT& p = cloud[rows[r]];
    positions[r] = Eigen::Vector3d(p.x, p.y, p.z);
  }
  if (normals_) {
    normals.resize(rows.size());
    for (std::size_t r = 0; r < rows.size(); ++r) {
      const NormalT& n = (*normals_)[rows[r]];
      normals[r] = Eigen::Vector3d(n.normal_x, n.normal_y, n.normal_z);
    }
  }
  state_.setPoints(cloud.size(), std::move(rows), std::move(positions), std::move(normals));
  return true;
}

template <typename PointT, typename NormalT>
void
HierarchicalPrimitiveSegmentation<PointT, NormalT>::extract(
    std::vector<pcl::PointIndices>& clusters)
{
  using hierarchical_segmentation_detail::kExtract;
  clusters.clear();
  if (!initCompute()) {
    PCL_ERROR("[%s] no input cloud (call setInputCloud)\n", kExtract);
    state_.clearResults();
    deinitCompute();
    return;
  }
  if (state_.needsPoints() && !gatherPoints()) {
    state_.invalidate();
    deinitCompute();
    return;
  }
  const auto knn = [this](const pcl::Indices& rows, std::size_t k) {
    // Without a search of the user's, computeKnnTable builds its own pcl::search::KdTree on
    // a copy of the rows in Z-order (neighbour_search.h); the table is the same.
    if (!search_)
      return hps::computeKnnTable<PointT>(*input_, rows, k, nullptr, params_.threads);
    search_->setInputCloud(input_, pcl::IndicesConstPtr(new pcl::Indices(rows)));
    return hps::computeKnnTable<PointT>(*input_, rows, k, search_, params_.threads);
  };
  state_.run(params_, knn, progress_, kExtract, clusters);
  deinitCompute();
}

template <typename PointT, typename NormalT>
std::vector<pcl::PointIndices>
HierarchicalPrimitiveSegmentation<PointT, NormalT>::cutBySegmentCount(std::size_t count)
{
  params_.cut = hps::CutMethod::SegmentCount;
  params_.segment_count = count;
  std::vector<pcl::PointIndices> clusters;
  extract(clusters);
  return clusters;
}

template <typename PointT, typename NormalT>
bool
HierarchicalPrimitiveSegmentation<PointT, NormalT>::refineSelection(hps::NodeId node,
                                                                    pcl::Indices& indices) const
{
  return state_.refineSelection(
      node, params_, "pcl::HierarchicalPrimitiveSegmentation::refineSelection", indices);
}

template <typename PointT, typename NormalT>
void
HierarchicalPrimitiveSegmentation<PointT, NormalT>::getSegmentFromPoint(
    pcl::index_t index, pcl::PointIndices& segment) const
{
  segment.indices.clear();
  const auto& labels = state_.labels();
  if (index < 0 || static_cast<std::size_t>(index) >= labels.size() ||
      labels[index] == hps::kUnlabelled)
    return;
  const std::uint32_t label = labels[index];
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (labels[i] == label)
      segment.indices.push_back(static_cast<pcl::index_t>(i));
}

template <typename PointT, typename NormalT>
pcl::PointCloud<pcl::PointXYZRGB>::Ptr
HierarchicalPrimitiveSegmentation<PointT, NormalT>::getColoredCloud() const
{
  return perInputPoint<pcl::PointXYZRGB>([](pcl::PointXYZRGB& q, std::uint32_t label) {
    const pcl::RGB c = segmentColour(label);
    q.r = c.r;
    q.g = c.g;
    q.b = c.b;
  });
}

template <typename PointT, typename NormalT>
pcl::PointCloud<pcl::PointXYZL>::Ptr
HierarchicalPrimitiveSegmentation<PointT, NormalT>::getLabelledCloud() const
{
  return perInputPoint<pcl::PointXYZL>(
      [](pcl::PointXYZL& q, std::uint32_t label) { q.label = label; });
}

template <typename PointT, typename NormalT>
template <typename PointOutT, typename SetLabel>
typename pcl::PointCloud<PointOutT>::Ptr
HierarchicalPrimitiveSegmentation<PointT, NormalT>::perInputPoint(SetLabel set_label) const
{
  const auto& labels = state_.labels();
  if (!state_.hasResult() || !input_ || labels.size() != input_->size())
    return nullptr;
  typename pcl::PointCloud<PointOutT>::Ptr out(new pcl::PointCloud<PointOutT>);
  out->header = input_->header;
  out->resize(input_->size());
  out->width = input_->width;
  out->height = input_->height;
  out->is_dense = input_->is_dense;
  for (std::size_t i = 0; i < input_->size(); ++i) {
    PointOutT& q = (*out)[i];
    q.x = (*input_)[i].x;
    q.y = (*input_)[i].y;
    q.z = (*input_)[i].z;
    set_label(q, labels[i]);
  }
  return out;
}

} // namespace pcl

#define PCL_INSTANTIATE_HierarchicalPrimitiveSegmentation(T)                                   \
  template class PCL_EXPORTS pcl::HierarchicalPrimitiveSegmentation<T, pcl::Normal>
