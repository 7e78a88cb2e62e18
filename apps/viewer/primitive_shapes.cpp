#include "primitive_shapes.h"

#include <pcl_hierarchical_seg/primitive_coefficients.h>

#include <pcl/visualization/pcl_visualizer.h>

#include <Eigen/Eigenvalues>
#include <vtkMatrix4x4.h>
#include <vtkParametricFunctionSource.h>
#include <vtkParametricTorus.h>
#include <vtkPlaneSource.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkTransform.h>
#include <vtkTransformPolyDataFilter.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

namespace hps_viewer {

namespace {

using pcl::visualization::PCLVisualizer;

Eigen::Vector3d
position(const pcl::PointCloud<pcl::PointXYZ>& cloud, pcl::index_t i)
{
  return cloud[i].getVector3fMap().cast<double>();
}

/// The smallest and largest (p - origin) . axis over the points.
std::pair<double, double>
extentAlong(const pcl::PointCloud<pcl::PointXYZ>& cloud, const pcl::Indices& points,
            const Eigen::Vector3d& origin, const Eigen::Vector3d& axis)
{
  double low = std::numeric_limits<double>::infinity(), high = -low;
  for (const pcl::index_t i : points) {
    const double t = (position(cloud, i) - origin).dot(axis);
    low = std::min(low, t);
    high = std::max(high, t);
  }
  return { low, high };
}

/// A unit vector perpendicular to the unit vector n.
Eigen::Vector3d
perpendicular(const Eigen::Vector3d& n)
{
  const Eigen::Vector3d other =
      std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return n.cross(other).normalized();
}

/// The rectangle of the plane that the points span, its sides along their main in-plane
/// direction and the one across it.
vtkSmartPointer<vtkPolyData>
planeRectangle(const hps::Plane& plane, const pcl::PointCloud<pcl::PointXYZ>& cloud,
               const pcl::Indices& points)
{
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const pcl::index_t i : points)
    centroid += position(cloud, i);
  centroid /= static_cast<double>(points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const pcl::index_t i : points) {
    const Eigen::Vector3d d = position(cloud, i) - centroid;
    covariance += d * d.transpose();
  }
  const Eigen::Vector3d& n = plane.normal;
  const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - n * n.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(across * covariance * across);
  Eigen::Vector3d u = solver.eigenvectors().col(2); // the largest: in the plane
  u = (u - u.dot(n) * n);
  u = u.norm() > 1e-6 ? u.normalized() : perpendicular(n);
  const Eigen::Vector3d v = n.cross(u);
  const Eigen::Vector3d center = centroid - plane.signedDistance(centroid) * n;
  const auto [u_low, u_high] = extentAlong(cloud, points, center, u);
  const auto [v_low, v_high] = extentAlong(cloud, points, center, v);
  // vtkPlaneSource rejects a degenerate rectangle (collinear points).
  const double floor = 1e-6 * std::max({ u_high - u_low, v_high - v_low, 1e-12 });
  const Eigen::Vector3d origin = center + u_low * u + v_low * v;
  const Eigen::Vector3d side1 = std::max(u_high - u_low, floor) * u;
  const Eigen::Vector3d side2 = std::max(v_high - v_low, floor) * v;
  auto source = vtkSmartPointer<vtkPlaneSource>::New();
  source->SetOrigin(origin.data());
  source->SetPoint1(Eigen::Vector3d(origin + side1).data());
  source->SetPoint2(Eigen::Vector3d(origin + side2).data());
  source->Update();
  return source->GetOutput();
}

/// The whole ring of a torus, posed: vtkParametricTorus lies around the z axis at the origin.
vtkSmartPointer<vtkPolyData>
torusRing(const hps::Torus& torus)
{
  auto function = vtkSmartPointer<vtkParametricTorus>::New();
  function->SetRingRadius(torus.major_radius);
  function->SetCrossSectionRadius(torus.minor_radius);
  auto source = vtkSmartPointer<vtkParametricFunctionSource>::New();
  source->SetParametricFunction(function);
  source->SetUResolution(96);
  source->SetVResolution(32);
  const Eigen::Vector3d z = torus.axis_dir;
  const Eigen::Vector3d x = perpendicular(z);
  const Eigen::Vector3d y = z.cross(x);
  auto pose = vtkSmartPointer<vtkMatrix4x4>::New(); // columns: the torus frame in input axes
  for (int r = 0; r < 3; ++r) {
    pose->SetElement(r, 0, x[r]);
    pose->SetElement(r, 1, y[r]);
    pose->SetElement(r, 2, z[r]);
    pose->SetElement(r, 3, torus.center[r]);
  }
  auto transform = vtkSmartPointer<vtkTransform>::New();
  transform->SetMatrix(pose);
  auto posed = vtkSmartPointer<vtkTransformPolyDataFilter>::New();
  posed->SetTransform(transform);
  posed->SetInputConnection(source->GetOutputPort());
  posed->Update();
  return posed->GetOutput();
}

pcl::ModelCoefficients
coefficients(std::initializer_list<double> values)
{
  pcl::ModelCoefficients c;
  for (const double v : values)
    c.values.push_back(static_cast<float>(v));
  return c;
}

/// Adds the shape of one primitive type; false when PCL refuses it.
struct ShapeAdder
{
  PCLVisualizer& viewer;
  const pcl::PointCloud<pcl::PointXYZ>& cloud;
  const pcl::Indices& points;
  const std::string& id;

  bool
  operator()(const hps::Plane& plane) const
  {
    return viewer.addModelFromPolyData(planeRectangle(plane, cloud, points), id);
  }
  bool
  operator()(const hps::Sphere& sphere) const
  {
    const Eigen::Vector3d& c = sphere.center;
    return viewer.addSphere(coefficients({ c.x(), c.y(), c.z(), sphere.radius }), id);
  }
  bool
  operator()(const hps::Cylinder& cylinder) const
  {
    const auto [low, high] = extentAlong(cloud, points, cylinder.axis_point, cylinder.axis_dir);
    const Eigen::Vector3d start = cylinder.axis_point + low * cylinder.axis_dir;
    const Eigen::Vector3d axis = (high - low) * cylinder.axis_dir; // its length is the height
    return viewer.addCylinder(coefficients({ start.x(), start.y(), start.z(), axis.x(),
                                             axis.y(), axis.z(), cylinder.radius }),
                              id);
  }
  bool
  operator()(const hps::Cone& cone) const
  {
    const double height = extentAlong(cloud, points, cone.apex, cone.axis_dir).second;
    if (!(height > 0))
      return false; // every point behind the apex: nothing to draw
    const Eigen::Vector3d axis = height * cone.axis_dir;
    const double degrees = cone.half_angle * 180.0 / M_PI; // addCone takes degrees
    return viewer.addCone(coefficients({ cone.apex.x(), cone.apex.y(), cone.apex.z(), axis.x(),
                                         axis.y(), axis.z(), degrees }),
                          id);
  }
  bool
  operator()(const hps::Torus& torus) const
  {
    return viewer.addModelFromPolyData(torusRing(torus), id);
  }
};

} // namespace

bool
addPrimitiveShape(PCLVisualizer& viewer, const pcl::SegmentPrimitive& primitive,
                  const pcl::PointCloud<pcl::PointXYZ>& cloud, const pcl::Indices& points,
                  const std::string& id, const pcl::RGB& colour, double opacity)
{
  if (!primitive.fitted || points.empty())
    return false;
  const std::optional<hps::Primitive> shape =
      hps::fromModelCoefficients(primitive.type, primitive.coefficients);
  if (!shape || !std::visit(ShapeAdder{ viewer, cloud, points, id }, *shape))
    return false;
  using namespace pcl::visualization;
  viewer.setShapeRenderingProperties(PCL_VISUALIZER_COLOR, colour.r / 255.0, colour.g / 255.0,
                                     colour.b / 255.0, id);
  viewer.setShapeRenderingProperties(PCL_VISUALIZER_OPACITY, opacity, id);
  const auto actor = viewer.getShapeActorMap()->find(id);
  if (actor != viewer.getShapeActorMap()->end())
    actor->second->PickableOff();
  return true;
}

} // namespace hps_viewer
