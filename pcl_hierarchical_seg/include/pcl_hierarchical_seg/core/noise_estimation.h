#pragma once
/// \file noise_estimation.h
/// \brief The noise level of a cloud, measured so that curvature does not count as noise.
///
/// The residual of a local plane fit grows with curvature (a thin pipe sampled without noise
/// has a large one), so it overstates the noise of curved parts. Here each neighbourhood is
/// fitted with a quadratic height field over the tangent plane, z = a x^2 + b xy + c y^2 +
/// d x + e y + f, which absorbs curvature; what remains is noise (and, at sharp edges, the
/// crease, which the median ignores).

#include <pcl_hierarchical_seg/core/neighbour_graph.h>

#include <Eigen/Core>

#include <vector>

namespace hps {

/// Per point, the RMS residual of the quadratic height field through it and its first k
/// neighbours, corrected for the six fitted parameters (so that for Gaussian noise of sigma
/// along the normal its expectation is about sigma). Points whose neighbourhood does not
/// determine the fit get NaN and are left out of noiseLevel().
/// \param positions N points; \param normals N unit normals (orientation irrelevant).
/// \param k neighbours per point, >= 7 (the first k columns of the table).
std::vector<double>
quadricResiduals(const std::vector<Eigen::Vector3d>& positions,
                 const std::vector<Eigen::Vector3d>& normals, const KnnTable& table,
                 std::size_t k, int threads = 0);

/// quadricResiduals after the normals changed at the points flagged in `changed` only, the
/// others being the same or opposite (their residuals are then the same to the last bit):
/// `previous` (quadricResiduals of the earlier normals, same table and k) with the flagged
/// points recomputed. The sharpened, oriented PCA normals change near edges only.
std::vector<double>
updateQuadricResiduals(const std::vector<Eigen::Vector3d>& positions,
                       const std::vector<Eigen::Vector3d>& normals, const KnnTable& table,
                       std::size_t k, std::vector<double> previous,
                       const std::vector<char>& changed, int threads = 0);

/// The cloud's noise level: the median of quadricResiduals (length units), 0 for an empty
/// or degenerate cloud.
double
noiseLevel(const std::vector<double>& quadric_residuals);

/// The noise-to-spacing ratio up to which noiseLevel() of k = 20 neighbourhoods is measured
/// at its level: above it the neighbourhood is too small for the noise, and the quadric
/// follows it (a noisy plane of 0.2 % noise: 0.0018 at 30,000 points, ratio 0.31; 0.0011 at
/// 300,000, ratio 0.44, half the truth).
constexpr double kDenseNoiseRatio = 0.36;

/// The noise level of a cloud measured on neighbourhoods wide enough for it: while the level
/// exceeds kDenseNoiseRatio of the spacing, it is measured again on an even subsample (a
/// Z-order stride) whose spacing is that much wider, with the points' own normals. On a
/// cloud at or under the ratio, `noise` is returned as it is.
/// \param noise, spacing the level measured on every point and the spacing (median distance
///        to the k_spacing-th neighbour), both in the units of `positions`
/// \param k neighbours of a quadric fit (as for `noise`); \param k_spacing as for `spacing`
double
denseNoiseLevel(const std::vector<Eigen::Vector3d>& positions,
                const std::vector<Eigen::Vector3d>& normals, double noise, double spacing,
                std::size_t k, std::size_t k_spacing, int threads = 0);

} // namespace hps
