#pragma once
/// \file signed_principal_curvatures.h
/// \brief A pcl::Feature that estimates SIGNED principal curvatures in 1/length with the core's
/// shape-operator fit (core/curvature_estimation.h), where PCL's PrincipalCurvaturesEstimation
/// returns unsigned, scale-free eigenvalues of the projected normals' covariance.

#include <pcl_hierarchical_seg/core/curvature_estimation.h>

#include <pcl/features/feature.h>
#include <pcl/point_types.h>

namespace pcl {

/// Signed principal curvatures of every point of setInputCloud() / setIndices(), from its
/// neighbours in the search surface (setSearchSurface(), default the input) found by
/// setKSearch() or setRadiusSearch() with setSearchMethod() (default a KdTree), and the normals
/// of setInputNormals(), one per surface point, consistently oriented.
///
/// Output per point (PointOutT has PrincipalCurvatures' fields): pc1 = the maximum curvature
/// k2, pc2 = the minimum k1 (PCL's order, pc1 >= pc2), principal_curvature = the unit direction
/// of pc1; in 1/length, POSITIVE where the surface bends AWAY from the normal (a sphere with
/// outward normals: pc1 = pc2 = 1/R; the team's convention, see curvature_estimation.h). A
/// point that is not finite, has a non-finite normal, or whose neighbours do not determine the
/// fit gets NaNs and makes the output not dense.
///
/// The query point's normal: normals[index] when the surface is the input; with a separate
/// surface, the normal of its nearest surface neighbour. The neighbours include the point
/// itself when it is in the surface; the fit ignores it (and any duplicate).
///
/// Thread-safe as PCL features are: one object per thread, or setNumberOfThreads() to let it
/// run its points in parallel (the result does not depend on it).
template <typename PointInT, typename PointNT, typename PointOutT = pcl::PrincipalCurvatures>
class SignedPrincipalCurvaturesEstimation
  : public FeatureFromNormals<PointInT, PointNT, PointOutT>
{
public:
  using Ptr = shared_ptr<SignedPrincipalCurvaturesEstimation<PointInT, PointNT, PointOutT>>;
  using ConstPtr =
      shared_ptr<const SignedPrincipalCurvaturesEstimation<PointInT, PointNT, PointOutT>>;
  using Feature<PointInT, PointOutT>::feature_name_;
  using Feature<PointInT, PointOutT>::getClassName;
  using Feature<PointInT, PointOutT>::indices_;
  using Feature<PointInT, PointOutT>::input_;
  using Feature<PointInT, PointOutT>::surface_;
  using Feature<PointInT, PointOutT>::search_parameter_;
  using Feature<PointInT, PointOutT>::fake_surface_;
  using FeatureFromNormals<PointInT, PointNT, PointOutT>::normals_;
  using PointCloudOut = typename Feature<PointInT, PointOutT>::PointCloudOut;

  /// \param threads see setNumberOfThreads.
  explicit SignedPrincipalCurvaturesEstimation(unsigned int threads = 1)
  {
    feature_name_ = "SignedPrincipalCurvaturesEstimation";
    setNumberOfThreads(threads);
  }

  /// OpenMP threads for compute(); 0 means omp_get_max_threads() (as NormalEstimationOMP).
  void
  setNumberOfThreads(unsigned int threads = 0);
  unsigned int
  getNumberOfThreads() const
  {
    return threads_;
  }

  /// Weights of the neighbours' directional curvatures (default InverseNoiseVariance).
  void
  setWeighting(hps::CurvatureWeighting weighting)
  {
    weighting_ = weighting;
  }
  hps::CurvatureWeighting
  getWeighting() const
  {
    return weighting_;
  }

  /// Fit the normals' tilt along with the curvatures (default true; see ShapeOperatorFit).
  void
  setTiltCorrection(bool correct)
  {
    correct_tilt_ = correct;
  }
  bool
  getTiltCorrection() const
  {
    return correct_tilt_;
  }

  /// The core fit at one point from its neighbours in `surface`.
  /// \param p the point, \param n its normal (non-zero), in the cloud's units.
  /// \param neighbours indices into `surface`, \param sq_distances their squared distances to
  /// p. \return false when the neighbours do not determine the fit.
  bool
  computePointCurvatures(const pcl::PointCloud<PointInT>& surface, const Eigen::Vector3d& p,
                         const Eigen::Vector3d& n, const pcl::Indices& neighbours,
                         const std::vector<float>& sq_distances,
                         hps::PrincipalCurvatureEstimate& out) const;

protected:
  void
  computeFeature(PointCloudOut& output) override;

private:
  unsigned int threads_ = 1;
  hps::CurvatureWeighting weighting_ = hps::CurvatureWeighting::InverseNoiseVariance;
  bool correct_tilt_ = true;
};

} // namespace pcl

#ifdef PCL_NO_PRECOMPILE
#include <pcl_hierarchical_seg/impl/signed_principal_curvatures.hpp>
#endif
