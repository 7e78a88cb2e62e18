#include <pcl_hierarchical_seg/generator/frame.h>
#include <pcl_hierarchical_seg/generator/region2d.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hps::generator {

namespace {
double
distanceToSegment(const Eigen::Vector2d& q, const Eigen::Vector2d& a, const Eigen::Vector2d& b)
{
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (q - (a + t * ab)).norm();
}

double
polygonSignedArea(const Polygon2d& p)
{
  double twice = 0;
  const std::size_t n = p.vertices.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = p.vertices[i];
    const Eigen::Vector2d& b = p.vertices[(i + 1) % n];
    twice += a.x() * b.y() - b.x() * a.y();
  }
  return twice / 2;
}

struct AreaOf
{
  double
  operator()(const Circle2d& c) const
  {
    return kPi * c.radius * c.radius;
  }
  double
  operator()(const Polygon2d& p) const
  {
    return std::abs(polygonSignedArea(p));
  }
  double
  operator()(const Stadium2d& s) const
  {
    return kPi * s.radius * s.radius + 2 * s.radius * (s.end_b - s.end_a).norm();
  }
};

struct SignedDistanceTo
{
  const Eigen::Vector2d& q;
  double
  operator()(const Circle2d& c) const
  {
    return (q - c.center).norm() - c.radius;
  }
  double
  operator()(const Polygon2d& p) const
  {
    double d = std::numeric_limits<double>::infinity();
    const std::size_t n = p.vertices.size();
    for (std::size_t i = 0; i < n; ++i)
      d = std::min(d, distanceToSegment(q, p.vertices[i], p.vertices[(i + 1) % n]));
    return insidePolygon(p, q) ? -d : d;
  }
  double
  operator()(const Stadium2d& s) const
  {
    return distanceToSegment(q, s.end_a, s.end_b) - s.radius;
  }
};

/// Strictly inside; cheaper than the signed distance, which sampling does not need.
struct StrictlyInside
{
  const Eigen::Vector2d& q;
  bool
  operator()(const Circle2d& c) const
  {
    return (q - c.center).squaredNorm() < c.radius * c.radius;
  }
  bool
  operator()(const Polygon2d& p) const
  {
    return insidePolygon(p, q);
  }
  bool
  operator()(const Stadium2d& s) const
  {
    return distanceToSegment(q, s.end_a, s.end_b) < s.radius;
  }
};

struct BoundsOf
{
  Eigen::Vector4d
  operator()(const Circle2d& c) const
  {
    return Eigen::Vector4d(c.center.x() - c.radius, c.center.y() - c.radius,
                           c.center.x() + c.radius, c.center.y() + c.radius);
  }
  Eigen::Vector4d
  operator()(const Polygon2d& p) const
  {
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector2d hi = -lo;
    for (const Eigen::Vector2d& v : p.vertices) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    return Eigen::Vector4d(lo.x(), lo.y(), hi.x(), hi.y());
  }
  Eigen::Vector4d
  operator()(const Stadium2d& s) const
  {
    const Eigen::Vector2d lo = s.end_a.cwiseMin(s.end_b).array() - s.radius;
    const Eigen::Vector2d hi = s.end_a.cwiseMax(s.end_b).array() + s.radius;
    return Eigen::Vector4d(lo.x(), lo.y(), hi.x(), hi.y());
  }
};
} // namespace

double
shapeArea(const Shape2d& shape)
{
  return std::visit(AreaOf{}, shape);
}

double
signedDistance(const Shape2d& shape, const Eigen::Vector2d& q)
{
  return std::visit(SignedDistanceTo{ q }, shape);
}

Eigen::Vector4d
shapeBounds(const Shape2d& shape)
{
  return std::visit(BoundsOf{}, shape);
}

Polygon2d
rectangle(double x_min, double y_min, double x_max, double y_max)
{
  return Polygon2d{ { Eigen::Vector2d(x_min, y_min), Eigen::Vector2d(x_max, y_min),
                      Eigen::Vector2d(x_max, y_max), Eigen::Vector2d(x_min, y_max) } };
}

bool
insidePolygon(const Polygon2d& polygon, const Eigen::Vector2d& q)
{
  bool inside = false;
  const std::size_t n = polygon.vertices.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = polygon.vertices[i];
    const Eigen::Vector2d& b = polygon.vertices[j];
    if ((a.y() > q.y()) != (b.y() > q.y()) &&
        q.x() < (b.x() - a.x()) * (q.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

double
Region2d::area() const
{
  double a = shapeArea(outer);
  for (const Shape2d& h : holes)
    a -= shapeArea(h);
  return a;
}

bool
Region2d::contains(const Eigen::Vector2d& q, double tolerance) const
{
  if (signedDistance(outer, q) > tolerance)
    return false;
  for (const Shape2d& h : holes)
    if (signedDistance(h, q) < -tolerance)
      return false;
  return true;
}

Eigen::Vector2d
Region2d::sample(Random& random) const
{
  const Eigen::Vector4d b = shapeBounds(outer);
  // Even a thin annulus fills a few percent of its bounds; a million misses means the region
  // has no area (a modelling error), not bad luck.
  for (int attempt = 0; attempt < 1000000; ++attempt) {
    const Eigen::Vector2d q(random.uniform(b(0), b(2)), random.uniform(b(1), b(3)));
    if (!std::visit(StrictlyInside{ q }, outer))
      continue;
    bool in_hole = false;
    for (const Shape2d& h : holes)
      in_hole = in_hole || std::visit(StrictlyInside{ q }, h);
    if (!in_hole)
      return q;
  }
  throw std::logic_error("Region2d::sample: the region has no area");
}

} // namespace hps::generator
