#pragma once
/// \file primitive_sampling.h
/// \brief Test-only samplers: points with exact normals (and curvatures) on posed primitives.
///
/// Sampling is uniform in each primitive's parameters (not in area): the fit tests need exact
/// points, not a density. Curvatures follow the core's convention (positive where the surface
/// bends away from the outward normal).

#include <pcl_hierarchical_seg/core/primitive.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <random>

namespace hps_test {

constexpr double kPi = 3.14159265358979323846;

using Eigen::Vector2d;
using Eigen::Vector3d;

/// A random rigid pose: rotation from a uniform random quaternion, translation in a box.
struct Pose
{
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Vector3d translation = Vector3d::Zero();

  Vector3d
  apply(const Vector3d& p) const
  {
    return rotation * p + translation;
  }
  Vector3d
  rotate(const Vector3d& v) const
  {
    return rotation * v;
  }
};

inline Pose
randomPose(std::mt19937_64& rng, double translation_range)
{
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(-translation_range, translation_range);
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  q.normalize();
  Pose pose;
  pose.rotation = q.toRotationMatrix();
  pose.translation = Vector3d(u(rng), u(rng), u(rng));
  return pose;
}

/// Points, exact unit normals (outward unless a sampler says otherwise) and curvatures.
struct Sample
{
  hps::PointData data;
  void
  add(const Vector3d& p, const Vector3d& n, const Vector2d& k = Vector2d::Zero())
  {
    data.positions.push_back(p);
    data.normals.push_back(n.normalized());
    data.curvatures.push_back(Vector2d(std::min(k.x(), k.y()), std::max(k.x(), k.y())));
  }
  /// Adds isotropic Gaussian noise of the given sigma to the positions only.
  void
  addNoise(double sigma, std::mt19937_64& rng)
  {
    std::normal_distribution<double> g(0, sigma);
    for (Vector3d& p : data.positions)
      p += Vector3d(g(rng), g(rng), g(rng));
  }
  hps::PointSubset
  all() const
  {
    return hps::PointSubset::all(data);
  }
};

inline double
uniform(std::mt19937_64& rng, double lo, double hi)
{
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

/// A square patch of side `size` of the plane z = 0, posed.
inline Sample
samplePlane(const Pose& pose, double size, int n, std::mt19937_64& rng)
{
  Sample s;
  for (int i = 0; i < n; ++i)
    s.add(pose.apply(Vector3d(uniform(rng, -size / 2, size / 2),
                              uniform(rng, -size / 2, size / 2), 0)),
          pose.rotate(Vector3d::UnitZ()));
  return s;
}

/// A zone of the sphere of radius r at the origin, polar angle in [theta0, theta1].
inline Sample
sampleSphere(const Pose& pose, double r, double theta0, double theta1, int n,
             std::mt19937_64& rng)
{
  Sample s;
  for (int i = 0; i < n; ++i) {
    const double t = uniform(rng, theta0, theta1), phi = uniform(rng, 0, 2 * kPi);
    const Vector3d d(std::sin(t) * std::cos(phi), std::sin(t) * std::sin(phi), std::cos(t));
    s.add(pose.apply(r * d), pose.rotate(d), Vector2d(1 / r, 1 / r));
  }
  return s;
}

/// The cylinder of radius r around the z axis, z in [0, height], angle in [0, arc].
inline Sample
sampleCylinder(const Pose& pose, double r, double height, double arc, int n,
               std::mt19937_64& rng)
{
  Sample s;
  for (int i = 0; i < n; ++i) {
    const double phi = uniform(rng, 0, arc), z = uniform(rng, 0, height);
    const Vector3d d(std::cos(phi), std::sin(phi), 0);
    s.add(pose.apply(r * d + Vector3d(0, 0, z)), pose.rotate(d), Vector2d(1 / r, 0));
  }
  return s;
}

/// The cone with apex at the origin opening along +z at half-angle `angle`, heights
/// (along the axis) in [h0, h1], angle around the axis in [0, arc].
inline Sample
sampleCone(const Pose& pose, double angle, double h0, double h1, double arc, int n,
           std::mt19937_64& rng)
{
  Sample s;
  for (int i = 0; i < n; ++i) {
    const double phi = uniform(rng, 0, arc), h = uniform(rng, h0, h1);
    const Vector3d radial(std::cos(phi), std::sin(phi), 0);
    const double rho = h * std::tan(angle);
    const Vector3d normal = std::cos(angle) * radial - std::sin(angle) * Vector3d::UnitZ();
    // Normal curvature of the circle of latitude: cos(angle) / rho; the ruling is straight.
    s.add(pose.apply(rho * radial + Vector3d(0, 0, h)), pose.rotate(normal),
          Vector2d(std::cos(angle) / rho, 0));
  }
  return s;
}

/// The torus around the z axis with major radius R and minor radius r; u is the angle
/// around the axis in [0, u_arc], v the angle on the tube in [v0, v1] (v = 0 on the outer
/// equator, pi on the inner one). Normals point away from the tube's centre circle unless
/// `inward` (a concave fillet, seen from the solid that surrounds the tube).
inline Sample
sampleTorus(const Pose& pose, double R, double r, double u_arc, double v0, double v1, int n,
            std::mt19937_64& rng, bool inward = false)
{
  Sample s;
  for (int i = 0; i < n; ++i) {
    const double u = uniform(rng, 0, u_arc), v = uniform(rng, v0, v1);
    const Vector3d radial(std::cos(u), std::sin(u), 0);
    const Vector3d normal = std::cos(v) * radial + std::sin(v) * Vector3d::UnitZ();
    const Vector3d p = R * radial + r * normal;
    // Principal curvatures with the outward normal: 1/r along the tube, and
    // cos(v) / (R + r cos(v)) around the axis; an inward normal flips both signs.
    const double sign = inward ? -1.0 : 1.0;
    const Vector2d k(sign / r, sign * std::cos(v) / (R + r * std::cos(v)));
    s.add(pose.apply(p), pose.rotate(inward ? Vector3d(-normal) : normal), k);
  }
  return s;
}

} // namespace hps_test
