#pragma once
/// \file regular_solve.h
/// \brief The solution of a small symmetric positive semi-definite system when the matrix is
/// regular enough: its smallest eigenvalue above a fraction of its largest.
///
/// The per-point curvature fits (5 x 5) and the sphere fits (4 x 4) solve such a system
/// millions of times on a large cloud and refuse a near-singular one. An eigen-decomposition
/// answers both at once, but its QR iterations were 4 % of the samples at 1M points. A
/// Cholesky factorisation bounds the eigenvalues from the inverse's Frobenius norm (the
/// smallest is at least its reciprocal; the largest at most the trace), which settles nearly
/// every case; only what the bound leaves open is decomposed, so the refusals are exactly the
/// decomposition's.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

namespace hps {

/// Solves m x = b and returns true when the smallest eigenvalue of the symmetric m exceeds
/// `min_ratio` times its largest; otherwise returns false and leaves x unspecified.
template <int N>
bool
solveIfRegular(const Eigen::Matrix<double, N, N>& m, const Eigen::Matrix<double, N, 1>& b,
               double min_ratio, Eigen::Matrix<double, N, 1>& x)
{
  using Matrix = Eigen::Matrix<double, N, N>;
  const Eigen::LLT<Matrix> llt(m);
  if (llt.info() == Eigen::Success) {
    const Matrix inverse = llt.solve(Matrix::Identity());
    // 1 / |m^-1|_F <= 1 / |m^-1|_2 = smallest eigenvalue; the trace >= the largest.
    if (1.0 / inverse.norm() > min_ratio * m.trace()) {
      x = llt.solve(b);
      return x.allFinite();
    }
  }
  const Eigen::SelfAdjointEigenSolver<Matrix> eig(m);
  const auto& values = eig.eigenvalues();
  if (!(values(0) > min_ratio * values(N - 1)))
    return false;
  x = eig.eigenvectors() * ((eig.eigenvectors().transpose() * b).cwiseQuotient(values));
  return true;
}

} // namespace hps
