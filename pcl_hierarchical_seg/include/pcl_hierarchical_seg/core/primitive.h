#pragma once
/// \file primitive.h
/// \brief The five primitive types behind one interface: fit, distance, projection, normal,
/// residual.

#include <pcl_hierarchical_seg/core/cone.h>
#include <pcl_hierarchical_seg/core/cylinder.h>
#include <pcl_hierarchical_seg/core/plane.h>
#include <pcl_hierarchical_seg/core/sphere.h>
#include <pcl_hierarchical_seg/core/torus.h>

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>

namespace hps {

/// Primitive type codes, as written to files (the `type` field): 0 plane, 1 sphere,
/// 2 cylinder, 3 cone, 4 torus.
enum class PrimitiveType : std::uint8_t
{
  Plane = 0,
  Sphere = 1,
  Cylinder = 2,
  Cone = 3,
  Torus = 4,
};

constexpr int kPrimitiveTypeCount = 5;

/// A set of primitive types, one bit per PrimitiveType.
using PrimitiveMask = std::uint8_t;
constexpr PrimitiveMask kAllPrimitives = 0x1F;

constexpr PrimitiveMask
maskOf(PrimitiveType type)
{
  return static_cast<PrimitiveMask>(1u << static_cast<unsigned>(type));
}

/// "plane", "sphere", "cylinder", "cone", "torus".
const char*
toString(PrimitiveType type);
/// The inverse of toString; nullopt for an unknown name.
std::optional<PrimitiveType>
primitiveTypeFromString(const std::string& name);

/// One fitted primitive of any type.
using Primitive = std::variant<Plane, Sphere, Cylinder, Cone, Torus>;

PrimitiveType
typeOf(const Primitive& primitive);

/// Fewest points that can determine a primitive of this type (in general position).
std::size_t
minimumPoints(PrimitiveType type);

/// Degrees of freedom of a type: 3 plane, 4 sphere, 5 cylinder, 6 cone, 7 torus.
int
parameterCount(PrimitiveType type);

/// Distance from p to the surface, positive on the side normalAt() points to.
double
signedDistance(const Primitive& primitive, const Eigen::Vector3d& p);
/// Euclidean distance from p to the primitive's surface.
double
distance(const Primitive& primitive, const Eigen::Vector3d& p);
/// The point of the primitive's surface closest to p.
Eigen::Vector3d
project(const Primitive& primitive, const Eigen::Vector3d& p);
/// The primitive's unit normal at the projection of p (outward for closed shapes).
Eigen::Vector3d
normalAt(const Primitive& primitive, const Eigen::Vector3d& p);

/// One primitive evaluated at many points, with the same values as signedDistance(),
/// distance() and normalAt(): a cone's sine and cosine of its half-angle are computed once,
/// not at every point. Holds a reference: the primitive must outlive it.
class PrimitiveEvaluator
{
public:
  explicit PrimitiveEvaluator(const Primitive& primitive) :
    primitive_(primitive), cone_(std::get_if<Cone>(&primitive))
  {
    if (cone_) {
      sin_ = std::sin(cone_->half_angle);
      cos_ = std::cos(cone_->half_angle);
    }
  }
  double
  signedDistance(const Eigen::Vector3d& p) const
  {
    return cone_ ? cone_->signedDistance(p, sin_, cos_) : hps::signedDistance(primitive_, p);
  }
  double
  distance(const Eigen::Vector3d& p) const
  {
    return cone_ ? std::abs(cone_->signedDistance(p, sin_, cos_))
                 : hps::distance(primitive_, p);
  }
  Eigen::Vector3d
  normalAt(const Eigen::Vector3d& p) const
  {
    return cone_ ? cone_->normalAt(p, sin_, cos_) : hps::normalAt(primitive_, p);
  }

private:
  const Primitive& primitive_;
  const Cone* cone_;
  double sin_ = 0, cos_ = 1;
};

/// sum_i w_i d(p_i, primitive)^2: the weighted sum of squared geometric residuals.
double
weightedSquaredResidual(const Primitive& primitive, const PointSubset& points);

/// sum_i w_i (1 - (n_i . normalAt(primitive, p_i))^2): how much the point normals disagree
/// with the primitive's (unsigned; 0 without normals).
double
weightedNormalResidual(const Primitive& primitive, const PointSubset& points);

/// sum_i w_i over the subset.
double
weightSum(const PointSubset& points);

/// RMS distance of the points from their weighted centroid: the subset's size (0 when it
/// has no weight).
double
rmsExtent(const PointSubset& points);

/// Fits a primitive of the given type; on Ok, `primitive` holds it.
FitStatus
fitPrimitive(PrimitiveType type, const PointSubset& points, Primitive& primitive);

/// A fitted primitive with its weighted sum of squared geometric residuals.
struct PrimitiveFit
{
  FitStatus status = FitStatus::Degenerate;
  Primitive primitive;
  double residual = 0.0; ///< sum_i w_i d_i^2, valid when status == Ok
  bool
  ok() const
  {
    return status == FitStatus::Ok;
  }
  PrimitiveType
  type() const
  {
    return typeOf(primitive);
  }
};

/// Fits the type and measures its residual.
PrimitiveFit
fitWithResidual(PrimitiveType type, const PointSubset& points);

} // namespace hps
