#pragma once
/// \file region2d.h
/// \brief Planar trimming regions: an outer shape minus holes (circles, polygons, slots).
///
/// A planar face of a part is its plane trimmed to one of these regions, in the face's own 2D
/// coordinates: a rectangle with bolt holes, an annulus, a hexagon with a bore, a profile
/// polygon, a plate face with a slot.

#include <pcl_hierarchical_seg/generator/random.h>

#include <Eigen/Core>

#include <variant>
#include <vector>

namespace hps::generator {

/// The disc |q - center| <= radius.
struct Circle2d
{
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius = 1;
};

/// A simple polygon (no self-intersection), vertices in either orientation.
struct Polygon2d
{
  std::vector<Eigen::Vector2d> vertices;
};

/// A slot (stadium): the points within `radius` of the segment from end_a to end_b.
struct Stadium2d
{
  Eigen::Vector2d end_a = Eigen::Vector2d::Zero();
  Eigen::Vector2d end_b = Eigen::Vector2d::UnitX();
  double radius = 1;
};

using Shape2d = std::variant<Circle2d, Polygon2d, Stadium2d>;

/// Area of a shape (shoelace for polygons).
double
shapeArea(const Shape2d& shape);
/// Signed Euclidean distance from q to the shape's boundary: negative inside.
double
signedDistance(const Shape2d& shape, const Eigen::Vector2d& q);
/// Axis-aligned bounds of a shape: (min x, min y, max x, max y).
Eigen::Vector4d
shapeBounds(const Shape2d& shape);
/// The rectangle [x_min, x_max] x [y_min, y_max] as a counter-clockwise polygon.
Polygon2d
rectangle(double x_min, double y_min, double x_max, double y_max);
/// Even-odd point-in-polygon test (the boundary itself is not defined either way).
bool
insidePolygon(const Polygon2d& polygon, const Eigen::Vector2d& q);

/// An outer shape minus holes. The holes must lie inside the outer shape and must not overlap
/// one another, so that the area is the outer area minus the hole areas (the tests check every
/// model's faces against a Monte Carlo estimate).
struct Region2d
{
  Shape2d outer;
  std::vector<Shape2d> holes;

  /// Exact area.
  double
  area() const;
  /// True when q is in the region, allowing `tolerance` (a length) across its boundary.
  bool
  contains(const Eigen::Vector2d& q, double tolerance = 0) const;
  /// A point uniformly distributed over the region (rejection from the outer bounds, so the
  /// density is exactly uniform). Throws std::logic_error for a region with no area.
  Eigen::Vector2d
  sample(Random& random) const;
};

} // namespace hps::generator
