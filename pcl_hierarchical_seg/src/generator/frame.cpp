#include <pcl_hierarchical_seg/generator/frame.h>

#include <Eigen/Geometry>

#include <stdexcept>

namespace hps::generator {

Frame
Frame::at(const Eigen::Vector3d& origin)
{
  Frame f;
  f.origin = origin;
  return f;
}

Frame
Frame::fromAxes(const Eigen::Vector3d& origin, const Eigen::Vector3d& x,
                const Eigen::Vector3d& y, const Eigen::Vector3d& z)
{
  Frame f;
  f.origin = origin;
  f.axes.col(0) = x;
  f.axes.col(1) = y;
  f.axes.col(2) = z;
  if (!(f.axes.transpose() * f.axes).isIdentity(1e-12))
    throw std::logic_error("Frame::fromAxes: the axes are not orthonormal");
  return f;
}

Frame
Frame::withZ(const Eigen::Vector3d& origin, const Eigen::Vector3d& z,
             const Eigen::Vector3d& x_hint)
{
  const Eigen::Vector3d zu = z.normalized();
  Eigen::Vector3d xu = x_hint - x_hint.dot(zu) * zu;
  if (!(xu.norm() > 1e-9 * x_hint.norm()))
    throw std::logic_error("Frame::withZ: the x hint is parallel to z");
  xu.normalize();
  return fromAxes(origin, xu, zu.cross(xu), zu);
}

} // namespace hps::generator
