#pragma once
/// \file curvature_estimation.h
/// \brief Signed principal curvatures per point (paper section 2.1, Weingarten map erratum in
/// PAPER_NOTES): a least-squares shape operator fitted to directional curvatures.
///
/// Sign convention (the team's, used by the torus fit): a curvature is POSITIVE where the
/// surface bends AWAY from the normal. A sphere of radius R with outward normals has
/// (1/R, 1/R), a cylinder with outward normals (1/R, 0), the inside of a tube seen with
/// normals towards its axis (-1/R, 0); the centre of curvature is at p - n / kappa. The
/// directional curvature is therefore kappa_ij = -2 <n_i, p_j - p_i> / |p_j - p_i|^2, the
/// negative of the paper's formula.

#include <pcl_hierarchical_seg/core/neighbour_graph.h>

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace hps {

/// The principal curvatures at one point, with their directions.
struct PrincipalCurvatureEstimate
{
  double k1 = 0; ///< minimum principal curvature (1/length, signed)
  double k2 = 0; ///< maximum principal curvature, k2 >= k1
  Eigen::Vector3d dir1 = Eigen::Vector3d::UnitX(); ///< unit tangent direction of k1
  Eigen::Vector3d dir2 = Eigen::Vector3d::UnitY(); ///< unit tangent direction of k2 (n x dir1)
};

/// Least-squares fit of the 2x2 symmetric shape operator S at a point p with unit normal n:
/// minimises sum_j w_j (t_j^T S t_j - kappa_j)^2 (Euler's formula) over the neighbours q_j,
/// with t_j the unit tangential part of q_j - p (in a tangent frame of n) and kappa_j =
/// -2 <n, q_j - p> / |q_j - p|^2. Accumulate with add(), then solve(). No heap allocation.
///
/// Tilt correction (on by default; a departure from [LP05] and the paper): an error delta (a
/// small tangent vector) in the normal adds -2 <delta, t_j> |t_j^tan| / |q_j - p|^2 to kappa_j,
/// a term odd in the direction that a lopsided neighbourhood does not average out: a PCA
/// normal 0.6 degrees off on a sphere sampled at h = 0.13 R moves kappa by ~0.16 / R. The
/// correction fits delta as two extra unknowns, which makes the curvatures nearly insensitive
/// to the normal's error at the price of needing 5 directions instead of 3.
class ShapeOperatorFit
{
public:
  /// \param p the point (length units). \param n its normal (any non-zero length).
  /// \param correct_tilt also fit the normal's tilt (see the class comment).
  ShapeOperatorFit(const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                   bool correct_tilt = true);

  /// Adds a neighbour q (length units) with weight w >= 0. Ignored when q coincides with p or
  /// lies on the normal line (no tangent direction), so duplicates are harmless.
  void
  add(const Eigen::Vector3d& q, double w = 1.0);

  /// Number of neighbours accepted so far.
  std::size_t
  count() const
  {
    return count_;
  }

  /// The eigenvalues (k1 <= k2) and eigenvectors of S. Returns false, leaving `out` unchanged,
  /// when the tangent directions do not determine the unknowns: fewer than 3 distinct
  /// directions modulo sign without tilt correction, fewer than 5 distinct directions with it
  /// (e.g. neighbours along one line).
  bool
  solve(PrincipalCurvatureEstimate& out) const;

private:
  using Vector5d = Eigen::Matrix<double, 5, 1>;
  using Matrix5d = Eigen::Matrix<double, 5, 5>;
  Eigen::Vector3d p_, n_, e1_, e2_;
  bool correct_tilt_;
  // Unknowns (a, b, c, g1, g2) with S = [a b; b c] and the tilt g; rows phi_j =
  // (u^2, 2 u v, v^2, u s_j, v s_j), (u, v) = t_j, s_j = |q_j - p|_tan / |q_j - p|^2.
  Matrix5d normal_matrix_ = Matrix5d::Zero(); // sum w phi phi^T
  Vector5d rhs_ = Vector5d::Zero();           // sum w kappa phi
  std::size_t count_ = 0;
};

/// Weights w_j of the directional curvatures.
enum class CurvatureWeighting
{
  Uniform,  ///< w = 1
  Gaussian, ///< w = exp(-|q - p|^2 / h^2), h = the distance to the farthest neighbour used
  /// w = |q - p|^4 / h^4: the inverse variance of kappa_j under position noise sigma (the
  /// chord formula divides a noise of ~sigma by |q - p|^2), so near neighbours, whose
  /// directional curvatures noise swamps, count little. For noisy scans.
  InverseNoiseVariance,
};

/// The weight of a neighbour at squared distance d2 (length^2) when the farthest neighbour
/// used is at squared distance h2; 1 when h2 = 0.
double
curvatureWeight(CurvatureWeighting weighting, double d2, double h2);

struct CurvatureEstimationParams
{
  /// Neighbours per point (the point itself not counted; the first k columns of the table).
  std::size_t k = 20;
  /// Default: noisy scans are the norm; on clean data the three weightings differ little.
  CurvatureWeighting weighting = CurvatureWeighting::InverseNoiseVariance;
  /// Fit the normal's tilt along with S (ShapeOperatorFit): keep it on for estimated normals.
  bool correct_tilt = true;
  /// Also return the direction of k1 per point.
  bool directions = false;
  /// OpenMP threads; <= 0 means omp_get_max_threads(). The result does not depend on it.
  int threads = 0;
};

struct CurvatureEstimate
{
  /// N signed principal curvatures (k1, k2), k1 <= k2, in 1/length (PointData::curvatures).
  std::vector<Eigen::Vector2d> curvatures;
  /// N unit directions of k1 (tangent to the normal) when asked for, else empty; the direction
  /// of k2 is n x dir1.
  std::vector<Eigen::Vector3d> min_directions;
  /// Points whose neighbours do not determine S (see ShapeOperatorFit::solve): they get (0, 0)
  /// (so a torus fit sees no curvature and says Degenerate rather than reading a NaN).
  std::size_t degenerate = 0;
};

/// Signed principal curvatures of every point from its k nearest neighbours.
/// \param positions N finite points (length units).
/// \param normals N finite non-zero normals, consistently oriented (normal_orientation.h): the
///        sign of the curvatures follows them.
/// \param table the k-NN table of `positions` (KnnTable::columnsFor(params.k) columns read).
/// \throws std::invalid_argument on mismatched sizes, a non-finite position or normal, a zero
///         normal, or a table with too few columns.
CurvatureEstimate
estimateCurvatures(const std::vector<Eigen::Vector3d>& positions,
                   const std::vector<Eigen::Vector3d>& normals, const KnnTable& table,
                   const CurvatureEstimationParams& params = CurvatureEstimationParams());

} // namespace hps
