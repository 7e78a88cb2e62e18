#include <pcl_hierarchical_seg/impl/signed_principal_curvatures.hpp>
#include <pcl_hierarchical_seg/signed_principal_curvatures.h>

// The (input, normals) pairs users of the module are expected to have (kept small: build time).
template class pcl::SignedPrincipalCurvaturesEstimation<pcl::PointXYZ, pcl::Normal>;
template class pcl::SignedPrincipalCurvaturesEstimation<pcl::PointNormal, pcl::PointNormal>;
template class pcl::SignedPrincipalCurvaturesEstimation<pcl::PointXYZRGBNormal,
                                                        pcl::PointXYZRGBNormal>;
