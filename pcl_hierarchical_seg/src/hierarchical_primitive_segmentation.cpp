#include <pcl_hierarchical_seg/hierarchical_primitive_segmentation.h>
#include <pcl_hierarchical_seg/impl/hierarchical_primitive_segmentation.hpp>
// neighbour_search.cpp instantiates hps::computeKnnTable for five of the seven types below;
// the definition lets the other two (PointXYZRGBA, PointXYZINormal) be instantiated here.
#include <pcl_hierarchical_seg/impl/neighbour_search.hpp>

#include <pcl/point_types.h>

// The point types users of the module are expected to have (not PCL's whole list: build time).
PCL_INSTANTIATE_HierarchicalPrimitiveSegmentation(pcl::PointXYZ);
PCL_INSTANTIATE_HierarchicalPrimitiveSegmentation(pcl::PointXYZRGB);
PCL_INSTANTIATE_HierarchicalPrimitiveSegmentation(pcl::PointXYZRGBA);
PCL_INSTANTIATE_HierarchicalPrimitiveSegmentation(pcl::PointXYZI);
PCL_INSTANTIATE_HierarchicalPrimitiveSegmentation(pcl::PointNormal);
PCL_INSTANTIATE_HierarchicalPrimitiveSegmentation(pcl::PointXYZRGBNormal);
PCL_INSTANTIATE_HierarchicalPrimitiveSegmentation(pcl::PointXYZINormal);
