#include <pcl_hierarchical_seg/core/curvature_estimation.h>
#include <pcl_hierarchical_seg/core/linear_algebra.h>
#include <pcl_hierarchical_seg/core/regular_solve.h>

#include <Eigen/Eigenvalues>

#include <cmath>

namespace hps {

double
curvatureWeight(CurvatureWeighting weighting, double d2, double h2)
{
  if (!(h2 > 0))
    return 1.0;
  switch (weighting) {
  case CurvatureWeighting::Gaussian:
    return std::exp(-d2 / h2);
  case CurvatureWeighting::InverseNoiseVariance:
    return (d2 / h2) * (d2 / h2);
  case CurvatureWeighting::Uniform:
    break;
  }
  return 1.0;
}

ShapeOperatorFit::ShapeOperatorFit(const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                                   bool correct_tilt) :
  p_(p),
  n_(n.normalized()), correct_tilt_(correct_tilt)
{
  e1_ = anyPerpendicular(n_);
  e2_ = n_.cross(e1_);
}

void
ShapeOperatorFit::add(const Eigen::Vector3d& q, double w)
{
  const Eigen::Vector3d d = q - p_;
  const double d2 = d.squaredNorm();
  const double u = e1_.dot(d), v = e2_.dot(d);
  const double t2 = u * u + v * v;
  // A duplicate of p, or a neighbour straight above it: no tangent direction to attach to.
  if (!(d2 > 0) || !(t2 > 1e-12 * d2))
    return;
  // Sign: positive where the surface bends away from n (see the file comment).
  const double kappa = -2.0 * n_.dot(d) / d2;
  const double t = std::sqrt(t2);
  const double cu = u / t, cv = v / t, sj = t / d2;
  Vector5d phi;
  phi << cu * cu, 2 * cu * cv, cv * cv, cu * sj, cv * sj;
  normal_matrix_.noalias() += w * phi * phi.transpose();
  rhs_ += w * kappa * phi;
  ++count_;
}

bool
ShapeOperatorFit::solve(PrincipalCurvatureEstimate& out) const
{
  const int unknowns = correct_tilt_ ? 5 : 3;
  if (count_ < static_cast<std::size_t>(unknowns))
    return false;
  // Jacobi scaling makes the rank test scale-free: the tilt columns carry 1/length.
  Vector5d scale = Vector5d::Ones();
  for (int c = 0; c < unknowns; ++c) {
    if (!(normal_matrix_(c, c) > 0))
      return false;
    scale(c) = 1 / std::sqrt(normal_matrix_(c, c));
  }
  const Matrix5d m = scale.asDiagonal() * normal_matrix_ * scale.asDiagonal();
  const Vector5d b = scale.cwiseProduct(rhs_);
  Vector5d x = Vector5d::Zero();
  if (correct_tilt_) {
    if (!solveIfRegular<5>(m, b, 1e-9, x))
      return false;
  } else {
    const SymmetricEigen3 eig = symmetricEigen3(m.topLeftCorner<3, 3>());
    // Three distinct tangent directions (modulo sign) make the matrix regular; fewer leave a
    // combination of a, b, c undetermined.
    if (!(eig.values(0) > 1e-9 * eig.values(2)))
      return false;
    x.head<3>() =
        eig.vectors * ((eig.vectors.transpose() * b.head<3>()).cwiseQuotient(eig.values));
  }
  x = scale.cwiseProduct(x);
  Eigen::Matrix2d s;
  s << x(0), x(1), x(1), x(2);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> se(s);
  out.k1 = se.eigenvalues()(0);
  out.k2 = se.eigenvalues()(1);
  const Eigen::Vector2d v1 = se.eigenvectors().col(0);
  out.dir1 = (v1.x() * e1_ + v1.y() * e2_).normalized();
  out.dir2 = n_.cross(out.dir1);
  return std::isfinite(out.k1) && std::isfinite(out.k2);
}

CurvatureEstimate
estimateCurvatures(const std::vector<Eigen::Vector3d>& positions,
                   const std::vector<Eigen::Vector3d>& normals, const KnnTable& table,
                   const CurvatureEstimationParams& params)
{
  requireTableOf(table, positions, "estimateCurvatures");
  requireNormals(normals, positions.size(), "estimateCurvatures");
  const std::size_t n = positions.size();
  const std::size_t k = n > 1 ? table.columnsFor(params.k) : 0;

  CurvatureEstimate out;
  out.curvatures.resize(n);
  if (params.directions)
    out.min_directions.resize(n);
  out.degenerate = countInParallel(n, params.threads, [&](std::size_t i) {
    const PointIndex* row = table.row(i);
    const float* d2 = table.sqDistanceRow(i);
    const double h2 = k > 0 ? static_cast<double>(d2[k - 1]) : 0.0;
    ShapeOperatorFit fit(positions[i], normals[i], params.correct_tilt);
    for (std::size_t c = 0; c < k; ++c)
      fit.add(positions[row[c]], curvatureWeight(params.weighting, d2[c], h2));
    PrincipalCurvatureEstimate est;
    const bool solved = fit.solve(est);
    if (!solved) {
      est = PrincipalCurvatureEstimate();
      est.dir1 = anyPerpendicular(normals[i].normalized());
    }
    out.curvatures[i] = Eigen::Vector2d(est.k1, est.k2);
    if (params.directions)
      out.min_directions[i] = est.dir1;
    return !solved;
  });
  return out;
}

} // namespace hps
