#pragma once
/// \file normalised_frame.h
/// \brief The frame the core computes in: centred on the bounding box, in units of its
/// diagonal.
///
/// Every threshold of the method is relative to the bounding-box diagonal (paper section
/// 3.2), so working in a frame where the diagonal is 1 makes the result independent of the
/// input's scale and position up to the float quantisation of the input itself, and keeps
/// the double arithmetic of small clusters far from the origin accurate.

#include <pcl_hierarchical_seg/core/primitive.h>

#include <vector>

namespace hps {

struct NormalisedFrame
{
  Eigen::Vector3d center = Eigen::Vector3d::Zero(); ///< in input coordinates
  double scale = 1.0; ///< input length of one frame unit: the bounding-box diagonal

  /// The frame of a set of points: bounding-box centre and diagonal (scale 1 when the points
  /// coincide). Non-finite points are ignored.
  static NormalisedFrame
  of(const std::vector<Eigen::Vector3d>& input_positions);

  Eigen::Vector3d
  toFrame(const Eigen::Vector3d& input) const
  {
    return (input - center) / scale;
  }
  Eigen::Vector3d
  toInput(const Eigen::Vector3d& framed) const
  {
    return center + scale * framed;
  }
  /// A primitive given in frame coordinates, expressed in input coordinates.
  Primitive
  toInput(const Primitive& framed) const;
  /// A weighted squared residual (length^2) in frame units, in input units.
  double
  residualToInput(double framed) const
  {
    return framed * scale * scale;
  }
};

} // namespace hps
