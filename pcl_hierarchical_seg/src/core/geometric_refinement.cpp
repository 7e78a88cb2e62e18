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

/// The primitive moved by the parameter update delta (its first parameterCount() entries).
Primitive
applyUpdate(const Primitive& p, const Vector7d& delta)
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

/// Whether entry j of a type's update is an angle (unitless) rather than a length.
bool
isAngle(PrimitiveType type, int j)
{
  switch (type) {
  case PrimitiveType::Cylinder:
    return j == 2 || j == 3;
  case PrimitiveType::Cone:
    return j >= 3 && j <= 5;
  case PrimitiveType::Torus:
    return j == 3 || j == 4;
  default:
    return false;
  }
}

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
  double extent2 = 0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t i : rows)
    mean += points.position(i);
  mean /= static_cast<double>(rows.size());
  for (std::size_t i : rows)
    extent2 += (points.position(i) - mean).squaredNorm();
  const double extent = std::sqrt(extent2 / static_cast<double>(rows.size()));
  if (!(extent > 0))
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
  std::vector<double> r(rows.size());
  Eigen::MatrixXd jac(rows.size(), dof);
  for (int iter = 0; iter < options.max_iterations; ++iter) {
    const PrimitiveEvaluator at_current(current);
    for (std::size_t k = 0; k < rows.size(); ++k)
      r[k] = std::sqrt(points.weight(rows[k])) *
             at_current.signedDistance(points.position(rows[k]));
    // Forward differences with steps of 1e-5 of the extent (lengths) or of a radian. Smaller
    // steps (1e-7 until the normals came from the primitives) leave round-off of about
    // 1e-9 in the Jacobian, which differs with the input's scale and offset; on an
    // ill-conditioned fit (a torus on a cylinder-like band) it grew to 1e-7 in the result
    // and tipped a type choice (Models/Invariance: stepped_shaft scaled by 1000). The
    // truncation error of the larger step is smooth in the input and only slows the
    // convergence a little; the residual itself is always exact.
    for (int j = 0; j < dof; ++j) {
      const double h = isAngle(type, j) ? 1e-5 : 1e-5 * extent;
      Vector7d delta = Vector7d::Zero();
      delta(j) = h;
      const Primitive moved = applyUpdate(current, delta);
      const PrimitiveEvaluator at_moved(moved);
      for (std::size_t k = 0; k < rows.size(); ++k)
        jac(k, j) = (std::sqrt(points.weight(rows[k])) *
                         at_moved.signedDistance(points.position(rows[k])) -
                     r[k]) /
                    h;
    }
    const Eigen::Map<const Eigen::VectorXd> rv(r.data(), static_cast<Eigen::Index>(r.size()));
    const Eigen::MatrixXd jtj = jac.transpose() * jac;
    const Eigen::VectorXd jtr = jac.transpose() * rv;
    bool accepted = false;
    for (int attempt = 0; attempt < 10 && !accepted; ++attempt) {
      Eigen::MatrixXd damped = jtj;
      damped.diagonal() += lambda * jtj.diagonal().cwiseMax(1e-30);
      const Eigen::VectorXd step = damped.ldlt().solve(-jtr);
      Vector7d delta = Vector7d::Zero();
      delta.head(dof) = step;
      const Primitive candidate = applyUpdate(current, delta);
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
