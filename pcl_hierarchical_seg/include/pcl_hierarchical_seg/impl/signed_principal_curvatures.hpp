#pragma once

#include <pcl_hierarchical_seg/signed_principal_curvatures.h>

#include <pcl/common/point_tests.h>

#include <algorithm>
#include <limits>
#include <omp.h>

template <typename PointInT, typename PointNT, typename PointOutT>
void
pcl::SignedPrincipalCurvaturesEstimation<PointInT, PointNT, PointOutT>::setNumberOfThreads(
    unsigned int threads)
{
  threads_ = threads == 0 ? static_cast<unsigned int>(omp_get_max_threads()) : threads;
}

template <typename PointInT, typename PointNT, typename PointOutT>
bool
pcl::SignedPrincipalCurvaturesEstimation<PointInT, PointNT, PointOutT>::computePointCurvatures(
    const pcl::PointCloud<PointInT>& surface, const Eigen::Vector3d& p,
    const Eigen::Vector3d& n, const pcl::Indices& neighbours,
    const std::vector<float>& sq_distances, hps::PrincipalCurvatureEstimate& out) const
{
  const double h2 =
      sq_distances.empty() ? 0.0 : *std::max_element(sq_distances.begin(), sq_distances.end());
  hps::ShapeOperatorFit fit(p, n, correct_tilt_);
  for (std::size_t c = 0; c < neighbours.size(); ++c) {
    const PointInT& q = surface[neighbours[c]];
    if (pcl::isFinite(q))
      fit.add(Eigen::Vector3d(q.x, q.y, q.z),
              hps::curvatureWeight(weighting_, sq_distances[c], h2));
  }
  return fit.solve(out);
}

template <typename PointInT, typename PointNT, typename PointOutT>
void
pcl::SignedPrincipalCurvaturesEstimation<PointInT, PointNT, PointOutT>::computeFeature(
    PointCloudOut& output)
{
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(indices_->size());
  bool dense = true;
#pragma omp parallel num_threads(static_cast <int>(threads_)) reduction(&& : dense)
  {
    pcl::Indices nn;
    std::vector<float> nn_d2;
#pragma omp for schedule(static)
    for (std::ptrdiff_t ii = 0; ii < count; ++ii) {
      const auto index = (*indices_)[static_cast<std::size_t>(ii)];
      PointOutT& result = output[static_cast<std::size_t>(ii)];
      hps::PrincipalCurvatureEstimate est;
      bool ok = pcl::isFinite((*input_)[index]) &&
                this->searchForNeighbors(index, search_parameter_, nn, nn_d2) > 0;
      Eigen::Vector3d normal = Eigen::Vector3d::Zero();
      if (ok) {
        // The query's normal: its own when the surface is the input, else its nearest surface
        // neighbour's.
        const auto nearest = static_cast<std::size_t>(
            std::min_element(nn_d2.begin(), nn_d2.end()) - nn_d2.begin());
        const PointNT& pn = (*normals_)[fake_surface_ ? index : nn[nearest]];
        normal = Eigen::Vector3d(pn.normal_x, pn.normal_y, pn.normal_z);
        ok = normal.allFinite() && normal.squaredNorm() > 0;
      }
      const PointInT& q = (*input_)[index];
      ok = ok && computePointCurvatures(*surface_, Eigen::Vector3d(q.x, q.y, q.z), normal, nn,
                                        nn_d2, est);
      if (!ok) {
        result.principal_curvature_x = result.principal_curvature_y =
            result.principal_curvature_z = result.pc1 = result.pc2 = nan;
        dense = false;
        continue;
      }
      // PCL's order: pc1 >= pc2, principal_curvature along pc1.
      result.pc1 = static_cast<float>(est.k2);
      result.pc2 = static_cast<float>(est.k1);
      result.principal_curvature_x = static_cast<float>(est.dir2.x());
      result.principal_curvature_y = static_cast<float>(est.dir2.y());
      result.principal_curvature_z = static_cast<float>(est.dir2.z());
    }
  }
  output.is_dense = dense;
}
