#include <pcl_hierarchical_seg/core/cluster_statistics.h>

#include <Eigen/Eigenvalues>

#include <algorithm>

namespace hps {

std::vector<std::uint64_t>
placeKeys(const std::vector<Eigen::Vector3d>& positions)
{
  std::vector<std::uint64_t> keys(positions.size(), 0);
  if (positions.empty())
    return keys;
  Eigen::Vector3d lo = positions.front(), hi = positions.front();
  for (const Eigen::Vector3d& p : positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double diagonal = (hi - lo).norm();
  const double scale = diagonal > 0 ? static_cast<double>(1u << 20) / diagonal : 0.0;
  constexpr std::uint64_t kMax = (1u << 20) - 1;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const Eigen::Vector3d q = (positions[i] - lo) * scale;
    std::uint64_t key = 0;
    for (int c = 0; c < 3; ++c)
      key = (key << 20) |
            std::min<std::uint64_t>(kMax, static_cast<std::uint64_t>(std::max(0.0, q(c))));
    keys[i] = key;
  }
  return keys;
}

std::uint64_t
sampleRank(std::uint64_t place_key)
{
  std::uint64_t z = place_key + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

PlaneMoments
PlaneMoments::ofPoint(const Eigen::Vector3d& p, double w, const Eigen::Vector3d& n)
{
  PlaneMoments m;
  m.weight = w;
  m.reference = p;
  m.normals = w * n * n.transpose();
  return m;
}

PlaneMoments
PlaneMoments::merged(const PlaneMoments& o) const
{
  PlaneMoments m = *this;
  m.absorb(o);
  return m;
}

void
PlaneMoments::absorb(const PlaneMoments& o)
{
  // Shift the other's moments to this reference: with t = o.reference - reference,
  // sum w (p - r)(p - r)^T = S2 + S1 t^T + t S1^T + W t t^T. t is about the clusters' size,
  // so nothing cancels.
  const Eigen::Vector3d t = o.reference - reference;
  weight += o.weight;
  first += o.first + o.weight * t;
  second += o.second + o.first * t.transpose() + t * o.first.transpose() +
            o.weight * t * t.transpose();
  normals += o.normals;
}

Eigen::Matrix3d
PlaneMoments::scatter() const
{
  return second - first * first.transpose() / weight;
}

double
PlaneMoments::planeResidual() const
{
  if (!(weight > 0))
    return 0;
  const Eigen::Matrix3d cov = scatter();
  // Closed form: only the least eigenvalue is needed, and its absolute error (~1e-16 of the
  // largest) is far below any cost floor.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov, Eigen::EigenvaluesOnly);
  return std::max(0.0, eig.eigenvalues()(0));
}

double
PlaneMoments::planeResidual(double normal_weight) const
{
  if (!(normal_weight > 0))
    return planeResidual();
  if (!(weight > 0))
    return 0;
  const Eigen::Matrix3d cov = scatter();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov);
  const Eigen::Vector3d n = eig.eigenvectors().col(0);
  const double bend = std::max(0.0, weight - n.dot(normals * n)); // sum w (1 - (n_i . n)^2)
  return std::max(0.0, eig.eigenvalues()(0)) + normal_weight * bend;
}

Plane
PlaneMoments::plane(const Eigen::Vector3d& normal_hint) const
{
  Plane out;
  if (!(weight > 0))
    return out;
  const Eigen::Vector3d mean = first / weight;
  const Eigen::Matrix3d cov = second - first * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Vector3d n = eig.eigenvectors().col(0);
  if (n.dot(normal_hint) < 0)
    n = -n;
  out.normal = n;
  out.d = -n.dot(reference + mean);
  return out;
}

void
mergeSamples(const std::vector<PointIndex>& a, const std::vector<PointIndex>& b,
             const std::vector<std::uint64_t>& rank, std::size_t capacity,
             std::vector<PointIndex>& out)
{
  out.clear();
  std::size_t i = 0, j = 0;
  while (out.size() < capacity && (i < a.size() || j < b.size())) {
    if (j == b.size() || (i < a.size() && rank[a[i]] < rank[b[j]]))
      out.push_back(a[i++]);
    else
      out.push_back(b[j++]);
  }
}

} // namespace hps
