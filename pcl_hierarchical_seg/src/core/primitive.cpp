#include <pcl_hierarchical_seg/core/primitive.h>

#include <algorithm>

namespace hps {

namespace {
constexpr const char* kTypeNames[kPrimitiveTypeCount] = { "plane", "sphere", "cylinder", "cone",
                                                          "torus" };

template <typename Shape>
double
sumOfWeightedSquares(const Shape& shape, const PointSubset& points)
{
  double sum = 0;
  for (std::size_t i = 0; i < points.size; ++i) {
    const double d = shape.distance(points.position(i));
    sum += points.weight(i) * d * d;
  }
  return sum;
}
template <>
double
sumOfWeightedSquares(const Cone& shape, const PointSubset& points)
{
  const double sn = std::sin(shape.half_angle), cs = std::cos(shape.half_angle);
  double sum = 0;
  for (std::size_t i = 0; i < points.size; ++i) {
    const double d = std::abs(shape.signedDistance(points.position(i), sn, cs));
    sum += points.weight(i) * d * d;
  }
  return sum;
}
/// Runs one type's fit and stores the shape only when it succeeded.
template <typename Shape>
FitStatus
fitAs(FitStatus (*fit)(const PointSubset&, Shape&), const PointSubset& points,
      Primitive& primitive)
{
  Shape shape;
  const FitStatus status = fit(points, shape);
  if (status == FitStatus::Ok)
    primitive = shape;
  return status;
}
} // namespace

const char*
toString(PrimitiveType type)
{
  const auto i = static_cast<unsigned>(type);
  return i < kPrimitiveTypeCount ? kTypeNames[i] : "unknown";
}

std::optional<PrimitiveType>
primitiveTypeFromString(const std::string& name)
{
  for (int i = 0; i < kPrimitiveTypeCount; ++i)
    if (name == kTypeNames[i])
      return static_cast<PrimitiveType>(i);
  return std::nullopt;
}

PrimitiveType
typeOf(const Primitive& primitive)
{
  // The variant's alternatives are declared in PrimitiveType order.
  return static_cast<PrimitiveType>(primitive.index());
}

std::size_t
minimumPoints(PrimitiveType type)
{
  switch (type) {
  case PrimitiveType::Plane:
    return 3;
  case PrimitiveType::Sphere:
    return 4;
  case PrimitiveType::Cylinder:
    return 5;
  case PrimitiveType::Cone:
    return 6;
  case PrimitiveType::Torus:
    return 7;
  }
  return 7;
}

int
parameterCount(PrimitiveType type)
{
  return 3 + static_cast<int>(type); // the enum is ordered by parameter count
}

double
signedDistance(const Primitive& primitive, const Eigen::Vector3d& p)
{
  return std::visit([&](const auto& shape) { return shape.signedDistance(p); }, primitive);
}

double
distance(const Primitive& primitive, const Eigen::Vector3d& p)
{
  return std::visit([&](const auto& shape) { return shape.distance(p); }, primitive);
}

Eigen::Vector3d
project(const Primitive& primitive, const Eigen::Vector3d& p)
{
  return std::visit([&](const auto& shape) { return shape.project(p); }, primitive);
}

Eigen::Vector3d
normalAt(const Primitive& primitive, const Eigen::Vector3d& p)
{
  return std::visit([&](const auto& shape) { return shape.normalAt(p); }, primitive);
}

double
weightedSquaredResidual(const Primitive& primitive, const PointSubset& points)
{
  // One dispatch for the whole loop, not one a point.
  return std::visit([&](const auto& shape) { return sumOfWeightedSquares(shape, points); },
                    primitive);
}

double
weightedNormalResidual(const Primitive& primitive, const PointSubset& points)
{
  if (!points.hasNormals())
    return 0;
  const PrimitiveEvaluator at(primitive);
  double sum = 0;
  for (std::size_t i = 0; i < points.size; ++i) {
    const double c = at.normalAt(points.position(i)).dot(points.normal(i));
    sum += points.weight(i) * std::max(0.0, 1.0 - c * c);
  }
  return sum;
}

double
weightSum(const PointSubset& points)
{
  if (!points.weights)
    return static_cast<double>(points.size);
  double sum = 0;
  for (std::size_t i = 0; i < points.size; ++i)
    sum += points.weight(i);
  return sum;
}

double
rmsExtent(const PointSubset& points)
{
  double w = 0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < points.size; ++i) {
    w += points.weight(i);
    c += points.weight(i) * points.position(i);
  }
  if (!(w > 0))
    return 0;
  c /= w;
  double s = 0;
  for (std::size_t i = 0; i < points.size; ++i)
    s += points.weight(i) * (points.position(i) - c).squaredNorm();
  return std::sqrt(s / w);
}

FitStatus
fitPrimitive(PrimitiveType type, const PointSubset& points, Primitive& primitive)
{
  switch (type) {
  case PrimitiveType::Plane:
    return fitAs<Plane>(fitPlane, points, primitive);
  case PrimitiveType::Sphere:
    return fitAs<Sphere>(fitSphere, points, primitive);
  case PrimitiveType::Cylinder:
    return fitAs<Cylinder>(fitCylinder, points, primitive);
  case PrimitiveType::Cone:
    return fitAs<Cone>(fitCone, points, primitive);
  case PrimitiveType::Torus:
    return fitAs<Torus>(fitTorus, points, primitive);
  }
  return FitStatus::Degenerate;
}

PrimitiveFit
fitWithResidual(PrimitiveType type, const PointSubset& points)
{
  PrimitiveFit fit;
  fit.status = fitPrimitive(type, points, fit.primitive);
  if (fit.ok())
    fit.residual = weightedSquaredResidual(fit.primitive, points);
  return fit;
}

} // namespace hps
