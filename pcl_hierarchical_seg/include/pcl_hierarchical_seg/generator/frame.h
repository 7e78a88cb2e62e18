#pragma once
/// \file frame.h
/// \brief Orthonormal frames in which the generator's patches and parts are laid out.

#include <Eigen/Core>

namespace hps::generator {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2 * kPi;

/// Degrees to radians (the model tables are written in degrees, as drawings are).
constexpr double
degrees(double deg)
{
  return deg * kPi / 180.0;
}

/// An origin and three orthonormal axes (the columns of `axes`). The patches only project onto
/// the axes, so a mirrored (left-handed) frame is as good as a right-handed one; that lets a
/// part place, say, a corner octant with axes (+-x, +-y, +-z) directly.
struct Frame
{
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();

  Eigen::Vector3d
  x() const
  {
    return axes.col(0);
  }
  Eigen::Vector3d
  y() const
  {
    return axes.col(1);
  }
  Eigen::Vector3d
  z() const
  {
    return axes.col(2);
  }
  /// The point with coordinates `local` in this frame.
  Eigen::Vector3d
  toWorld(const Eigen::Vector3d& local) const
  {
    return origin + axes * local;
  }
  /// The coordinates of p in this frame.
  Eigen::Vector3d
  toLocal(const Eigen::Vector3d& p) const
  {
    return axes.transpose() * (p - origin);
  }
  /// The same axes, moved to `local` (coordinates in this frame).
  Frame
  movedTo(const Eigen::Vector3d& local) const
  {
    Frame f = *this;
    f.origin = toWorld(local);
    return f;
  }

  /// The frame with the given origin and the parent's axes.
  static Frame
  at(const Eigen::Vector3d& origin);
  /// The frame with the given axes; throws std::logic_error unless they are orthonormal.
  static Frame
  fromAxes(const Eigen::Vector3d& origin, const Eigen::Vector3d& x, const Eigen::Vector3d& y,
           const Eigen::Vector3d& z);
  /// A right-handed frame whose z is `z` (normalised) and whose x is `x_hint` made orthogonal
  /// to it; throws std::logic_error when the two are parallel.
  static Frame
  withZ(const Eigen::Vector3d& origin, const Eigen::Vector3d& z, const Eigen::Vector3d& x_hint);
};

} // namespace hps::generator
