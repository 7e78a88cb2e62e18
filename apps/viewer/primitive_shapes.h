#pragma once
/// \file primitive_shapes.h
/// \brief The fitted primitive of a segment as a PCLVisualizer shape, bounded by the segment.

#include <pcl_hierarchical_seg/segmentation_result.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/types.h>

#include <string>

namespace pcl {
namespace visualization {
class PCLVisualizer;
} // namespace visualization
} // namespace pcl

namespace hps_viewer {

/// Adds the primitive of a segment as the translucent, non-pickable shape `id` (so that
/// Shift+click goes through it to the points), sized by the segment's points:
///  - plane: the rectangle the points span in the plane, along their main in-plane
///    direction (vtkPlaneSource);
///  - sphere: the whole sphere (addSphere);
///  - cylinder: the stretch of the axis the points span (addCylinder, whose shape is as long
///    as its axis vector);
///  - cone: from the apex to the farthest point (addCone, which takes the half-angle in
///    degrees while the coefficients carry radians);
///  - torus: the whole ring (vtkParametricTorus), posed at its centre and axis.
/// \param points the segment's points, indices into `cloud` (input units, as the
///        coefficients).
/// \return false, adding nothing, for an unfitted segment or coefficients that
///         hps::fromModelCoefficients rejects.
bool
addPrimitiveShape(pcl::visualization::PCLVisualizer& viewer,
                  const pcl::SegmentPrimitive& primitive,
                  const pcl::PointCloud<pcl::PointXYZ>& cloud, const pcl::Indices& points,
                  const std::string& id, const pcl::RGB& colour, double opacity);

} // namespace hps_viewer
