#pragma once
// Labelled samples of two faces meeting along an edge, for the tests of the boundary passes
// (Algorithm 2, label smoothing).
#include <pcl_hierarchical_seg/core/neighbour_graph.h>
#include <pcl_hierarchical_seg/core/point_subset.h>
#include <pcl_hierarchical_seg/core/primitive.h>

#include <cmath>
#include <cstdint>
#include <optional>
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

/// The true primitives of roundedEdge(radius): top plane, fillet (its radius off by
/// `fillet_bias`, as a fit's can be), side plane.
inline std::vector<std::optional<hps::Primitive>>
roundedEdgePrimitives(double radius, double fillet_bias = 0)
{
  hps::Plane top, side;
  top.normal = Eigen::Vector3d::UnitZ();
  top.d = 0;
  side.normal = Eigen::Vector3d::UnitX();
  side.d = -radius;
  hps::Cylinder fillet;
  fillet.axis_point = Eigen::Vector3d(0, 0, -radius);
  fillet.axis_dir = Eigen::Vector3d::UnitY();
  fillet.radius = radius + fillet_bias;
  return { hps::Primitive(top), hps::Primitive(fillet), hps::Primitive(side) };
}

/// How many points are off their true face.
inline std::size_t
wrongLabels(const std::vector<std::uint32_t>& labels, const std::vector<std::uint32_t>& truth)
{
  std::size_t wrong = 0;
  for (std::size_t p = 0; p < labels.size(); ++p)
    wrong += labels[p] != truth[p];
  return wrong;
}

/// `relabel(data, graph, labels)` run on the edge's points taken in `order` (a permutation),
/// starting from `start` (in the edge's order); its labels put back in the edge's order. The
/// tests that the input's order changes nothing compare two orders' results.
template <class Relabel>
std::vector<std::uint32_t>
relabelledInOrder(const Roof& edge, const std::vector<std::uint32_t>& start,
                  const std::vector<std::size_t>& order, Relabel relabel)
{
  hps::PointData data;
  std::vector<std::uint32_t> labels;
  for (const std::size_t i : order) {
    data.positions.push_back(edge.data.positions[i]);
    labels.push_back(start[i]);
  }
  const hps::NeighbourGraph graph = tenNeighbourGraph(data.positions);
  relabel(data, graph, labels);
  std::vector<std::uint32_t> in_edge_order(order.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    in_edge_order[order[k]] = labels[k];
  return in_edge_order;
}

} // namespace hps_test
