#pragma once
// Labelled samples of two faces meeting along an edge, for the tests of the boundary passes
// (Algorithm 2, label smoothing).
#include <pcl_hierarchical_seg/core/neighbour_graph.h>
#include <pcl_hierarchical_seg/core/point_subset.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "primitive_sampling.h"

namespace hps_test {

/// U of the boundary tests: the symmetric graph of every point's 10 nearest neighbours.
inline hps::NeighbourGraph
tenNeighbourGraph(const std::vector<Eigen::Vector3d>& positions)
{
  return hps::symmetricKnnGraph(hps::bruteForceKnnTable(positions, 10), 10);
}

/// Points and the face each was sampled on.
struct Roof
{
  hps::PointData data;
  std::vector<std::uint32_t> truth;
};

/// A rounded edge: the plane z = 0 (x < 0) turns down through a quarter cylinder of radius
/// `radius` about the y axis line (0, y, -radius) into the plane x = radius (z < -radius),
/// each face `length` wide, with Gaussian noise of sigma along the surface normal. Labels:
/// 0 top plane, 1 fillet, 2 side plane. Points at an even density.
inline Roof
roundedEdge(std::mt19937_64& rng, double radius, double length, double sigma, int per_unit)
{
  Roof r;
  std::normal_distribution<double> noise(0.0, sigma);
  const double fillet = radius * kPi / 2; // arc length of the quarter cylinder
  const double total = 2 * length + fillet;
  const int n = static_cast<int>(per_unit * total * 2); // y spans [0, 2]
  for (int i = 0; i < n; ++i) {
    const double s = uniform(rng, 0, total), y = uniform(rng, 0, 2);
    Eigen::Vector3d p, normal;
    std::uint32_t label;
    if (s < length) {
      p = Eigen::Vector3d(s - length, y, 0);
      normal = Eigen::Vector3d::UnitZ();
      label = 0;
    } else if (s < length + fillet) {
      const double a = (s - length) / radius; // 0 at the top plane, pi/2 at the side
      normal = Eigen::Vector3d(std::sin(a), 0, std::cos(a));
      p = Eigen::Vector3d(0, y, -radius) + radius * normal;
      label = 1;
    } else {
      p = Eigen::Vector3d(radius, y, -radius - (s - length - fillet));
      normal = Eigen::Vector3d::UnitX();
      label = 2;
    }
    r.data.positions.push_back(p + noise(rng) * normal);
    r.data.normals.push_back(normal);
    r.truth.push_back(label);
  }
  return r;
}

} // namespace hps_test
