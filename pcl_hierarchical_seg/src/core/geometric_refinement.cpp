#include <pcl_hierarchical_seg/core/geometric_refinement.h>
#include <pcl_hierarchical_seg/core/linear_algebra.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <cmath>
#include <vector>

namespace hps {

namespace {
using Vector7d = Eigen::Matrix<double, 7, 1>;

/// Small updates of a primitive's parameters around its current value. Directions are
/// perturbed in the plane orthogonal to them (two parameters), so that the axis stays unit
/// and no parameter is redundant.
struct LocalFrame
{
  Eigen::Vector3d e1, e2;
  explicit LocalFrame(const Eigen::Vector3d& axis) :
    e1(anyPerpendicular(axis)), e2(axis.cross(anyPerpendicular(axis)).normalized())
  {}
  Eigen::Vector3d
  turn(const Eigen::Vector3d& axis, double a, double b) const
  {
    return (axis + a * e1 + b * e2).normalized();
  }
};

} // namespace

Primitive
applyParameterUpdate(const Primitive& p, const Eigen::Matrix<double, 7, 1>& delta)
{
  struct Apply
  {
    const Vector7d& d;
    Primitive
    operator()(const Plane& s) const
    {
      return s;
    }
    Primitive
    operator()(Sphere s) const
    {
      s.center += d.head<3>();
      s.radius += d(3);
      return s;
    }
    Primitive
    operator()(Cylinder s) const
    {
      const LocalFrame f(s.axis_dir);
      s.axis_point += d(0) * f.e1 + d(1) * f.e2;
      s.axis_dir = f.turn(s.axis_dir, d(2), d(3));
      s.radius += d(4);
      return s;
    }
    Primitive
    operator()(Cone s) const
    {
      const LocalFrame f(s.axis_dir);
      s.apex += d.head<3>();
      s.axis_dir = f.turn(s.axis_dir, d(3), d(4));
      s.half_angle += d(5);
      return s;
    }
    Primitive
    operator()(Torus s) const
    {
      const LocalFrame f(s.axis_dir);
      s.center += d.head<3>();
      s.axis_dir = f.turn(s.axis_dir, d(3), d(4));
      s.major_radius += d(5);
      s.minor_radius += d(6);
      return s;
    }
  };
  return std::visit(Apply{ delta }, p);
}

DistanceGradient::DistanceGradient(const Primitive& primitive) :
  primitive_(primitive), type_(typeOf(primitive))
{
  struct Axis
  {
    Eigen::Vector3d
    operator()(const Plane& s) const
    {
      return s.normal;
    }
    Eigen::Vector3d
    operator()(const Sphere&) const
    {
      return Eigen::Vector3d::UnitZ();
    }
    Eigen::Vector3d
    operator()(const Cylinder& s) const
    {
      return s.axis_dir;
    }
    Eigen::Vector3d
    operator()(const Cone& s) const
    {
      return s.axis_dir;
    }
    Eigen::Vector3d
    operator()(const Torus& s) const
    {
      return s.axis_dir;
    }
  };
  const LocalFrame f(std::visit(Axis{}, primitive));
  e1_ = f.e1;
  e2_ = f.e2;
  if (const Cone* c = std::get_if<Cone>(&primitive)) {
    sin_ = std::sin(c->half_angle);
    cos_ = std::cos(c->half_angle);
  }
}

double
DistanceGradient::operator()(const Eigen::Vector3d& p, Eigen::Matrix<double, 7, 1>& g) const
{
  // Each distance is that to the nearest point of a curve or surface that the parameters
  // move; the nearest point's own position on it is stationary, so only how the parameters
  // move that point counts (the envelope theorem). A turn of the axis by a towards e1 moves
  // a vector x by -a (x . e1) axis to first order, as applyParameterUpdate's turn does.
  g.setZero();
  switch (type_) {
  case PrimitiveType::Plane:
    return std::get<Plane>(primitive_).signedDistance(p);
  case PrimitiveType::Sphere: {
    const Sphere& s = std::get<Sphere>(primitive_);
    const Eigen::Vector3d v = p - s.center;
    const double len = v.norm();
    if (len > 0)
      g.head<3>() = -v / len;
    g(3) = -1;
    return len - s.radius;
  }
  case PrimitiveType::Cylinder: {
    const Cylinder& s = std::get<Cylinder>(primitive_);
    const Meridian m = meridianOf(p - s.axis_point, s.axis_dir);
    g(0) = -m.radial.dot(e1_);
    g(1) = -m.radial.dot(e2_);
    g(2) = -m.h * m.radial.dot(e1_);
    g(3) = -m.h * m.radial.dot(e2_);
    g(4) = -1;
    return m.rho - s.radius;
  }
  case PrimitiveType::Cone: {
    const Cone& s = std::get<Cone>(primitive_);
    const Eigen::Vector3d v = p - s.apex;
    const Meridian m = meridianOf(v, s.axis_dir);
    const double along = m.rho * sin_ + m.h * cos_;
    if (along <= 0) { // behind the apex: the distance to the apex
      const double len = v.norm();
      if (len > 0)
        g.head<3>() = -v / len;
      return len;
    }
    g.head<3>() = -(cos_ * m.radial - sin_ * s.axis_dir);
    g(3) = -along * m.radial.dot(e1_);
    g(4) = -along * m.radial.dot(e2_);
    g(5) = -along;
    return m.rho * cos_ - m.h * sin_;
  }
  case PrimitiveType::Torus: {
    const Torus& s = std::get<Torus>(primitive_);
    const Meridian m = meridianOf(p - s.center, s.axis_dir);
    // The point of the circular axis Torus::signedDistance measures from.
    const CircularAxisFoot foot = circularAxisFoot(s, m);
    const double side = foot.side, len = foot.distance;
    const Eigen::Vector3d q = p - (s.center + side * s.major_radius * m.radial);
    const Eigen::Vector3d n = len > 0 ? Eigen::Vector3d(q / len) : s.axis_dir;
    g.head<3>() = -n;
    const double tilt = side * s.major_radius * n.dot(s.axis_dir);
    g(3) = tilt * m.radial.dot(e1_);
    g(4) = tilt * m.radial.dot(e2_);
    g(5) = -side * n.dot(m.radial);
    g(6) = -1;
    return len - s.minor_radius;
  }
  }
  return 0;
}

namespace {

/// Parameters that keep the primitive meaningful (positive radii, a proper cone angle).
bool
isValid(const Primitive& p)
{
  struct Check
  {
    bool
    operator()(const Plane&) const
    {
      return true;
    }
    bool
    operator()(const Sphere& s) const
    {
      return s.radius > 0 && s.center.allFinite();
    }
    bool
    operator()(const Cylinder& s) const
    {
      return s.radius > 0 && s.axis_point.allFinite() && s.axis_dir.allFinite();
    }
    bool
    operator()(const Cone& s) const
    {
      return s.half_angle > 0 && s.half_angle < EIGEN_PI / 2 && s.apex.allFinite() &&
             s.axis_dir.allFinite();
    }
    bool
    operator()(const Torus& s) const
    {
      return s.minor_radius > 0 && s.major_radius > s.minor_radius && s.center.allFinite() &&
             s.axis_dir.allFinite();
    }
  };
  return std::visit(Check{}, p);
}

} // namespace

double
refineGeometrically(Primitive& primitive, const PointSubset& points,
                    const GeometricRefinementOptions& options)
{
  double full = weightedSquaredResidual(primitive, points);
  const PrimitiveType type = typeOf(primitive);
  if (type == PrimitiveType::Plane || points.size < minimumPoints(type))
    return full;
  const int dof = parameterCount(type);

  // The points that drive the iterations: an even stride, deterministic.
  const std::size_t stride = std::max<std::size_t>(1, points.size / options.max_points);
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < points.size; i += stride)
    rows.push_back(i);
  // Coincident points (nothing to fit) keep their primitive.
  if (!(rmsExtent(points) > 0))
    return full;

  auto cost = [&](const Primitive& p) {
    const PrimitiveEvaluator at(p);
    double c = 0;
    for (std::size_t i : rows) {
      const double d = at.distance(points.position(i));
      c += points.weight(i) * d * d;
    }
    return c;
  };

  Primitive current = primitive;
  double current_cost = cost(current);
  double lambda = 1e-3;
  for (int iter = 0; iter < options.max_iterations; ++iter) {
    // The normal equations of the weighted residuals sqrt(w) d, from the analytic gradient
    // (forward differences cost a distance per parameter and point, and their round-off
    // depended on the input's scale and offset).
    const DistanceGradient gradient_at(current);
    Eigen::Matrix<double, 7, 7> normal_matrix = Eigen::Matrix<double, 7, 7>::Zero();
    Vector7d gradient_sum = Vector7d::Zero();
    Vector7d g;
    for (std::size_t i : rows) {
      const double d = gradient_at(points.position(i), g);
      const double w = points.weight(i);
      const Vector7d wg = w * g;
      // The whole fixed-size product: unrolled and vectorised, it costs less than a loop over
      // the lower triangle of the type's own size.
      normal_matrix.noalias() += wg * g.transpose();
      gradient_sum += d * wg;
    }
    const Eigen::MatrixXd jtj = normal_matrix.topLeftCorner(dof, dof);
    const Eigen::VectorXd jtr = gradient_sum.head(dof);
    bool accepted = false;
    for (int attempt = 0; attempt < 10 && !accepted; ++attempt) {
      Eigen::MatrixXd damped = jtj;
      damped.diagonal() += lambda * jtj.diagonal().cwiseMax(1e-30);
      const Eigen::VectorXd step = damped.ldlt().solve(-jtr);
      Vector7d delta = Vector7d::Zero();
      delta.head(dof) = step;
      const Primitive candidate = applyParameterUpdate(current, delta);
      if (!step.allFinite() || !isValid(candidate)) {
        lambda *= 10;
        continue;
      }
      const double c = cost(candidate);
      // Only a gain well above round-off counts: a step that wins by a few ulps would be
      // taken or refused on the input's scale and offset, and the trajectory with it.
      if (c < current_cost * (1 - 1e-12)) {
        const double gain = (current_cost - c) / std::max(current_cost, 1e-300);
        current = candidate;
        current_cost = c;
        lambda = std::max(lambda / 10, 1e-12);
        accepted = true;
        if (gain < options.relative_tolerance)
          iter = options.max_iterations;
      } else {
        lambda *= 10;
      }
    }
    if (!accepted)
      break;
  }
  const double refined = weightedSquaredResidual(current, points);
  if (refined < full) {
    primitive = current;
    full = refined;
  }
  return full;
}

} // namespace hps
