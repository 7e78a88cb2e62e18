#include <pcl_hierarchical_seg/impl/primitive_segment_filter.hpp>
#include <pcl_hierarchical_seg/primitive_segment_filter.h>

#include <pcl/point_types.h>

// The point types of HierarchicalPrimitiveSegmentation
// (hierarchical_primitive_segmentation.cpp).
PCL_INSTANTIATE_PrimitiveSegmentFilter(pcl::PointXYZ);
PCL_INSTANTIATE_PrimitiveSegmentFilter(pcl::PointXYZRGB);
PCL_INSTANTIATE_PrimitiveSegmentFilter(pcl::PointXYZRGBA);
PCL_INSTANTIATE_PrimitiveSegmentFilter(pcl::PointXYZI);
PCL_INSTANTIATE_PrimitiveSegmentFilter(pcl::PointNormal);
PCL_INSTANTIATE_PrimitiveSegmentFilter(pcl::PointXYZRGBNormal);
PCL_INSTANTIATE_PrimitiveSegmentFilter(pcl::PointXYZINormal);
