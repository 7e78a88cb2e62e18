#include <pcl_hierarchical_seg/core/normalised_frame.h>

#include <cmath>
#include <limits>

namespace hps {

NormalisedFrame
NormalisedFrame::of(const std::vector<Eigen::Vector3d>& input_positions)
{
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(inf), hi = Eigen::Vector3d::Constant(-inf);
  for (const Eigen::Vector3d& p : input_positions)
    if (p.allFinite()) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  NormalisedFrame frame;
  if (!(lo.x() <= hi.x()))
    return frame; // no finite point
  frame.center = 0.5 * (lo + hi);
  const double diagonal = (hi - lo).norm();
  frame.scale = diagonal > 0 && std::isfinite(diagonal) ? diagonal : 1.0;
  return frame;
}

Primitive
NormalisedFrame::toInput(const Primitive& framed) const
{
  struct Map
  {
    const NormalisedFrame& f;
    Primitive
    operator()(Plane s) const
    {
      // n . (x - c) / s + d = 0  <=>  n . x + (s d - n . c) = 0
      s.d = f.scale * s.d - s.normal.dot(f.center);
      return s;
    }
    Primitive
    operator()(Sphere s) const
    {
      s.center = f.toInput(s.center);
      s.radius *= f.scale;
      return s;
    }
    Primitive
    operator()(Cylinder s) const
    {
      s.axis_point = f.toInput(s.axis_point);
      s.radius *= f.scale;
      return s;
    }
    Primitive
    operator()(Cone s) const
    {
      s.apex = f.toInput(s.apex);
      return s;
    }
    Primitive
    operator()(Torus s) const
    {
      s.center = f.toInput(s.center);
      s.major_radius *= f.scale;
      s.minor_radius *= f.scale;
      return s;
    }
  };
  return std::visit(Map{ *this }, framed);
}

} // namespace hps
