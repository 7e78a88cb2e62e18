#pragma once
/// \file normal_estimation.h
/// \brief Unoriented normals by weighted PCA over the k nearest neighbours (paper section 2.1),
/// and the local plane residual that measures the noise of the cloud.

#include <pcl_hierarchical_seg/core/neighbour_graph.h>

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace hps {

/// The weights theta(t) of the covariance (paper section 2.1, after [DS05]).
enum class NormalWeighting
{
  /// theta = 1: plain PCA, the same as PCL's computePointNormal on the same neighbourhood.
  Uniform,
  /// theta(t) = exp(-t^2 / h^2), h = the distance to the point's farthest (k-th) neighbour.
  GaussianPerPoint,
  /// theta(t) = exp(-t^2 / h^2), h = the mean over the cloud of the per-point h.
  GaussianGlobal,
};

struct NormalEstimationParams
{
  /// Neighbours per point, the point itself not counted: the neighbourhood is the point and the
  /// first k columns of the table (paper: 20 for clean data, up to 40 for noisy data).
  std::size_t k = 20;
  /// widenNormals: the wider neighbourhood (the point and the first k_wide columns; 0 or
  /// <= k: off).
  std::size_t k_wide = 0;
  /// 1.2: on the generator's parts with 0.2 % noise, 1.35 lowered the mean mIoU (0.839
  /// against 0.847).
  double wide_ratio = 1.2;
  NormalWeighting weighting = NormalWeighting::GaussianPerPoint;
  /// OpenMP threads; <= 0 means omp_get_max_threads(). The result does not depend on it.
  int threads = 0;
};

struct NormalEstimate
{
  /// N unit normals, unoriented (their sign is arbitrary; see normal_orientation.h).
  std::vector<Eigen::Vector3d> normals;
  /// N weighted RMS distances (length units) of the neighbourhood to its least-squares plane,
  /// sqrt(lambda_min / sum of weights): about the noise sigma on a noisy plane, plus a
  /// curvature term on a curved surface (kappa h^2 / (4 sqrt 3) for a uniform disc of radius
  /// h).
  std::vector<double> plane_residuals;
  /// Points whose neighbourhood spans no plane (all neighbours coincident or collinear): their
  /// normal is any unit vector perpendicular to the line (deterministic) and their residual 0.
  std::size_t degenerate = 0;
};

/// Weighted PCA normal of every point: the eigenvector with the smallest eigenvalue of
/// C = sum_j theta(|p_j - p|) (p_j - c)(p_j - c)^T over the point and its k neighbours, with
/// c the theta-weighted centroid. The paper centres C at p itself; the centroid gives the
/// least-squares plane, whose residual is the noise measure, and the same normal on a
/// symmetric neighbourhood.
/// \param positions N finite points (length units), near the origin for precision.
/// \param table the k-NN table of `positions` (KnnTable::columnsFor(params.k) columns are
/// read). \param params neighbourhood size, weighting and threads. \throws
/// std::invalid_argument when the table does not match the positions, a position is not
///         finite, or the table has too few columns.
NormalEstimate
estimateNormals(const std::vector<Eigen::Vector3d>& positions, const KnnTable& table,
                const NormalEstimationParams& params = NormalEstimationParams());

/// Gives each point of `estimate` (estimateNormals with params.k) the normal of its
/// params.k_wide-neighbourhood plane where that plane's RMS residual is at most
/// params.wide_ratio times the k-neighbourhood's, i.e. where no edge or curvature enters the
/// wider one, so only the noise is averaged further. Points whose k residual is 0 (no plane,
/// or an exact one) keep theirs; the plane residuals stay the k-neighbourhood's.
/// \param wide_table the k-NN table of `positions` with at least k_wide columns (fewer on a
///        tiny cloud: KnnTable::columnsFor).
/// \return how many normals were replaced. \throws std::invalid_argument when the table or
///         the estimate is not of `positions`.
std::size_t
widenNormals(const std::vector<Eigen::Vector3d>& positions, const KnnTable& wide_table,
             const NormalEstimationParams& params, NormalEstimate& estimate);

/// Gives every point of `estimate` the normal of a neighbourhood grown over the k-NN table
/// instead of searched: `rounds` rounds in which each point's plane moments (weight, sum,
/// second moments) become the sum of its own and its params.k neighbours'. After h rounds a
/// point reached in h arcs or fewer counts once for each such path: a bump a few
/// neighbourhoods wide, centred on the point, with no second search and N k additions a
/// round. For dense noisy clouds, where k neighbours are too few against the noise (their
/// radius shrinks with the spacing, the noise does not): the tilt of a plane fitted under
/// noise sigma to m points spread over radius r is about sigma / (r sqrt(m)), and both r and
/// m grow with the rounds. One round is the plain (uniform) PCA of the k-neighbourhood. The
/// plane residuals stay the k-neighbourhood's. A point whose bump spans no plane keeps its
/// normal.
/// \return how many normals were replaced. \throws std::invalid_argument when the table or
///         the estimate is not of `positions`, or the table has too few columns.
std::size_t
spreadNormals(const std::vector<Eigen::Vector3d>& positions, const KnnTable& table,
              const NormalEstimationParams& params, int rounds, NormalEstimate& estimate);

} // namespace hps
