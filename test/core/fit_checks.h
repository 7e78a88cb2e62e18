#pragma once
/// \file fit_checks.h
/// \brief Test-only comparisons of fitted and true parameters, and a brute-force distance
/// oracle over a primitive's parametrisation.

#include <pcl_hierarchical_seg/core/primitive.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <tuple>
#include <vector>

namespace hps_test {

/// Angle in radians between two lines (directions up to sign).
inline double
lineAngle(const Eigen::Vector3d& a, const Eigen::Vector3d& b)
{
  // atan2 of sine and cosine: acos loses half the digits near 0.
  const Eigen::Vector3d u = a.normalized(), v = b.normalized();
  return std::atan2(u.cross(v).norm(), std::abs(u.dot(v)));
}

/// Distance from point p to the line through q with unit direction d.
inline double
distanceToLine(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& d)
{
  const Eigen::Vector3d v = p - q;
  return (v - v.dot(d) * d).norm();
}

/// Per-point RMS of the geometric residual.
inline double
rmsResidual(const hps::Primitive& primitive, const hps::PointSubset& points)
{
  return std::sqrt(hps::weightedSquaredResidual(primitive, points) / hps::weightSum(points));
}

/// Distance from p to the surface (u, v) -> f(u, v) over the given rectangle: a grid search
/// followed by pattern search with shrinking steps. Slow and simple on purpose.
inline double
bruteForceDistance(const std::function<Eigen::Vector3d(double, double)>& f, double u0,
                   double u1, double v0, double v1, const Eigen::Vector3d& p)
{
  // Grid search, then pattern search with shrinking steps from the best few grid nodes (a
  // single start can stall where the parametrisation is singular, at a sphere's poles).
  const int grid = 200;
  std::vector<std::tuple<double, double, double>> nodes;
  for (int i = 0; i <= grid; ++i)
    for (int j = 0; j <= grid; ++j) {
      const double u = u0 + (u1 - u0) * i / grid, v = v0 + (v1 - v0) * j / grid;
      nodes.emplace_back((f(u, v) - p).norm(), u, v);
    }
  std::partial_sort(nodes.begin(), nodes.begin() + 8, nodes.end());
  double overall = std::numeric_limits<double>::infinity();
  for (int start = 0; start < 8; ++start) {
    auto [best, bu, bv] = nodes[start];
    double su = (u1 - u0) / grid, sv = (v1 - v0) / grid;
    for (int iter = 0; iter < 5000 && (su > 1e-15 || sv > 1e-15); ++iter) {
      bool moved = false;
      for (int du = -1; du <= 1; ++du)
        for (int dv = -1; dv <= 1; ++dv) {
          const double u = std::clamp(bu + du * su, u0, u1),
                       v = std::clamp(bv + dv * sv, v0, v1);
          const double d = (f(u, v) - p).norm();
          if (d < best) {
            best = d;
            bu = u;
            bv = v;
            moved = true;
          }
        }
      if (!moved) {
        su /= 2;
        sv /= 2;
      }
    }
    overall = std::min(overall, best);
  }
  return overall;
}

} // namespace hps_test
