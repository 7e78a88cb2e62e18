#include <pcl_hierarchical_seg/impl/neighbour_search.hpp>
#include <pcl_hierarchical_seg/neighbour_search.h>

#include <pcl/point_types.h>

// The point types users of the module are expected to have (not PCL's whole list: build time).
#define HPS_INSTANTIATE_COMPUTE_KNN_TABLE(T)                                                   \
  template hps::KnnTable hps::computeKnnTable<T>(const pcl::PointCloud<T>&,                    \
                                                 const pcl::Indices&, std::size_t,             \
                                                 typename pcl::search::Search<T>::Ptr, int);
HPS_INSTANTIATE_COMPUTE_KNN_TABLE(pcl::PointXYZ)
HPS_INSTANTIATE_COMPUTE_KNN_TABLE(pcl::PointXYZRGB)
HPS_INSTANTIATE_COMPUTE_KNN_TABLE(pcl::PointXYZI)
HPS_INSTANTIATE_COMPUTE_KNN_TABLE(pcl::PointNormal)
HPS_INSTANTIATE_COMPUTE_KNN_TABLE(pcl::PointXYZRGBNormal)
