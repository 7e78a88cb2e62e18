// solveIfRegular (core/regular_solve.h): the Cholesky path must give the eigen-decomposition's
// solution, and refuse exactly the matrices the decomposition refuses.
#include <pcl_hierarchical_seg/core/regular_solve.h>

#include <gtest/gtest.h>

#include <random>

namespace {

template <int N>
bool
solveByDecomposition(const Eigen::Matrix<double, N, N>& m, const Eigen::Matrix<double, N, 1>& b,
                     double min_ratio, Eigen::Matrix<double, N, 1>& x)
{
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> eig(m);
  if (!(eig.eigenvalues()(0) > min_ratio * eig.eigenvalues()(N - 1)))
    return false;
  x = eig.eigenvectors() *
      ((eig.eigenvectors().transpose() * b).cwiseQuotient(eig.eigenvalues()));
  return true;
}

/// A random symmetric matrix with eigenvalues spread over [smallest, 1].
template <int N>
Eigen::Matrix<double, N, N>
withSmallestEigenvalue(double smallest, std::mt19937& random)
{
  std::normal_distribution<double> normal;
  Eigen::Matrix<double, N, N> a;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j)
      a(i, j) = normal(random);
  const Eigen::HouseholderQR<Eigen::Matrix<double, N, N>> qr(a);
  const Eigen::Matrix<double, N, N> q = qr.householderQ();
  Eigen::Matrix<double, N, 1> values;
  for (int i = 0; i < N; ++i)
    values(i) = smallest + (1 - smallest) * i / (N - 1.0);
  return q * values.asDiagonal() * q.transpose();
}

template <int N>
void
checkAgainstDecomposition(double min_ratio)
{
  std::mt19937 random(7);
  std::normal_distribution<double> normal;
  int solved = 0, refused = 0;
  // Well conditioned, near the threshold on either side, singular and indefinite.
  for (const double smallest : { 0.3, 1e-3, 1e-6, 10 * min_ratio, 0.1 * min_ratio, 0.0, -0.1 })
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::Matrix<double, N, N> m = withSmallestEigenvalue<N>(smallest, random);
      Eigen::Matrix<double, N, 1> b;
      for (int i = 0; i < N; ++i)
        b(i) = normal(random);
      Eigen::Matrix<double, N, 1> fast = Eigen::Matrix<double, N, 1>::Zero(), reference = fast;
      const bool ok = hps::solveIfRegular<N>(m, b, min_ratio, fast);
      ASSERT_EQ(ok, solveByDecomposition<N>(m, b, min_ratio, reference))
          << "smallest eigenvalue " << smallest;
      if (!ok) {
        ++refused;
        continue;
      }
      ++solved;
      // Both solve m x = b; their difference is round-off amplified by the condition.
      const double tolerance = 1e-12 / std::max(smallest, 1e-300) * reference.norm() + 1e-12;
      EXPECT_LE((fast - reference).norm(), tolerance) << "smallest eigenvalue " << smallest;
      if (smallest >= 1e-3) {
        EXPECT_LE((m * fast - b).norm(), 1e-10 * b.norm());
      }
    }
  EXPECT_GT(solved, 0);
  EXPECT_GT(refused, 0);
}

} // namespace

TEST(RegularSolve, FiveByFiveAgreesWithTheDecompositionAtTheCurvatureFitsThreshold)
{
  checkAgainstDecomposition<5>(1e-9);
}

TEST(RegularSolve, FourByFourAgreesWithTheDecompositionAtTheSphereFitsThreshold)
{
  checkAgainstDecomposition<4>(1e-13);
}
