#pragma once
/// \file linear_algebra.h
/// \brief Small fixed-size solvers shared by the fits: symmetric eigen-decomposition, the
/// weighted algebraic circle fit, and a perpendicular of a vector. No heap allocation.

#include <Eigen/Core>

namespace hps {

/// Eigen-decomposition of a symmetric 3x3 matrix, eigenvalues ascending, eigenvectors in
/// the columns in the same order (a right-handed orthonormal basis).
struct SymmetricEigen3
{
  Eigen::Vector3d values;
  Eigen::Matrix3d vectors;
};
SymmetricEigen3
symmetricEigen3(const Eigen::Matrix3d& m);

/// A unit vector perpendicular to the unit vector v (deterministic).
Eigen::Vector3d
anyPerpendicular(const Eigen::Vector3d& v);

/// Coordinates of a point in its meridian half-plane about an axis: the height h along the
/// unit axis, the distance rho from it and the unit radial direction (anyPerpendicular(axis)
/// on the axis itself), for the offset v of the point from a point of the axis.
struct Meridian
{
  double h, rho;
  Eigen::Vector3d radial;
};
/// Inline: the distances of cylinders, cones and tori call it for every point of every
/// residual sum (11 % of the samples at 100k as a call), and most of them never read
/// `radial`, whose division the compiler then drops.
inline Meridian
meridianOf(const Eigen::Vector3d& v, const Eigen::Vector3d& axis)
{
  Meridian m;
  m.h = v.dot(axis);
  const Eigen::Vector3d r = v - m.h * axis;
  m.rho = r.norm();
  m.radial = m.rho > 0 ? Eigen::Vector3d(r / m.rho) : anyPerpendicular(axis);
  return m;
}

/// Accumulates a weighted algebraic (Kasa) circle fit in 2-D: minimises
/// sum w (|q - c|^2 - r^2)^2 over centre c and radius r, the 2-D version of paper eq. (1)
/// with weights acting linearly. Add points relative to some origin near them (for
/// precision), then solve. Conditioning is judged in units of the points' spread, so the
/// answer does not depend on scale.
class CircleFit2
{
public:
  void
  add(const Eigen::Vector2d& q, double w);
  /// Fits; on success writes centre and radius in the coordinates the points were given in.
  /// Fails on fewer than 3 distinct points, collinear points, or a non-positive r^2.
  bool
  solve(Eigen::Vector2d& center, double& radius) const;

private:
  // Weighted moments of the points as given (callers pass them relative to their centroid,
  // so no cancellation arises).
  double sw_ = 0, sx_ = 0, sy_ = 0, sxx_ = 0, sxy_ = 0, syy_ = 0;
  double sxz_ = 0, syz_ = 0, sz_ = 0, szz_ = 0; // z = x^2 + y^2
  std::size_t count_ = 0;
};

} // namespace hps
