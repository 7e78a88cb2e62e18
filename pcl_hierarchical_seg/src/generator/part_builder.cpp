#include <pcl_hierarchical_seg/generator/part_builder.h>

#include <stdexcept>
#include <utility>

namespace hps::generator {

namespace {
PlanarFace&
asPlanarFace(SurfacePatch& patch)
{
  if (auto* face = std::get_if<PlanarFace>(&patch.geometry))
    return *face;
  throw std::logic_error("a hole can only be cut into a planar face (" + patch.role + ")");
}

/// Where the line through `point` along `dir` crosses the face, in the face's 2D coordinates.
Eigen::Vector2d
pierce(const PlanarFace& face, const Eigen::Vector3d& point, const Eigen::Vector3d& dir)
{
  const double cosine = dir.normalized().dot(face.frame.z());
  if (std::abs(cosine) < 1 - 1e-9)
    throw std::logic_error("a hole axis must be perpendicular to the face it is cut into");
  const Eigen::Vector3d q = face.frame.toLocal(point);
  return q.head<2>(); // the axis is along the face normal: drop the normal coordinate
}
} // namespace

SurfacePatch
planarFace(const Frame& frame, Region2d region, std::string role)
{
  return SurfacePatch{ PlanarFace{ frame, std::move(region) }, std::move(role) };
}

SurfacePatch
ringFace(const Frame& axis, double height, double inner_radius, double outer_radius,
         bool facing_up, std::string role)
{
  Frame f = axis.movedTo(Eigen::Vector3d(0, 0, height));
  if (!facing_up) {
    f.axes.col(1) = -f.axes.col(1);
    f.axes.col(2) = -f.axes.col(2);
  }
  Region2d region{ Circle2d{ Eigen::Vector2d::Zero(), outer_radius }, {} };
  if (inner_radius > 0)
    region.holes.push_back(Circle2d{ Eigen::Vector2d::Zero(), inner_radius });
  return planarFace(f, std::move(region), std::move(role));
}

SurfacePatch
cylinderBand(const Frame& axis, double radius, double z_min, double z_max, int orientation,
             std::string role)
{
  return { CylinderBand{ axis, radius, z_min, z_max, 0, kTwoPi, orientation },
           std::move(role) };
}

SurfacePatch
coneBand(const Frame& axis, double z_min, double radius_at_min, double z_max,
         double radius_at_max, int orientation, std::string role)
{
  return { ConeBand{ axis, z_min, z_max, radius_at_min, radius_at_max, 0, kTwoPi, orientation },
           std::move(role) };
}

SurfacePatch
sphereZone(const Frame& frame, double radius, double z_min, double z_max, int orientation,
           std::string role)
{
  return { SphereZone{ frame, radius, z_min, z_max, 0, kTwoPi, orientation }, std::move(role) };
}

SurfacePatch
torusBand(const Frame& frame, double major_radius, double minor_radius, double tube_start,
          double tube_end, int orientation, std::string role)
{
  return { TorusBand{ frame, major_radius, minor_radius, tube_start, tube_end, 0, kTwoPi,
                      orientation },
           std::move(role) };
}

std::size_t
addPrism(std::vector<SurfacePatch>& patches, const Frame& frame, const Polygon2d& profile,
         double z_min, double z_max, const std::vector<std::string>& side_roles,
         const std::string& bottom_role, const std::string& top_role)
{
  const std::size_t n = profile.vertices.size();
  if (side_roles.size() != n)
    throw std::logic_error("addPrism: one role per profile edge");
  double twice_area = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = profile.vertices[i];
    const Eigen::Vector2d& b = profile.vertices[(i + 1) % n];
    twice_area += a.x() * b.y() - b.x() * a.y();
  }
  if (!(twice_area > 0)) // the outward normals below assume counter-clockwise order
    throw std::logic_error("addPrism: the profile must be counter-clockwise");
  const std::size_t first = patches.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d a = profile.vertices[i], b = profile.vertices[(i + 1) % n];
    const Eigen::Vector2d along = (b - a).normalized();
    // Counter-clockwise profile: the outward normal is the edge direction turned clockwise.
    const Eigen::Vector3d x = frame.axes * Eigen::Vector3d(along.x(), along.y(), 0);
    const Eigen::Vector3d out = frame.axes * Eigen::Vector3d(along.y(), -along.x(), 0);
    const Frame face =
        Frame::fromAxes(frame.toWorld(Eigen::Vector3d(a.x(), a.y(), 0)), x, frame.z(), out);
    patches.push_back(planarFace(
        face, Region2d{ rectangle(0, z_min, (b - a).norm(), z_max), {} }, side_roles[i]));
  }
  // The bottom cap looks down: mirror y so that its frame stays orthonormal with z = -z.
  Frame bottom = frame.movedTo(Eigen::Vector3d(0, 0, z_min));
  bottom.axes.col(1) = -bottom.axes.col(1);
  bottom.axes.col(2) = -bottom.axes.col(2);
  Polygon2d mirrored = profile;
  for (Eigen::Vector2d& v : mirrored.vertices)
    v.y() = -v.y();
  patches.push_back(planarFace(bottom, Region2d{ mirrored, {} }, bottom_role));
  patches.push_back(planarFace(frame.movedTo(Eigen::Vector3d(0, 0, z_max)),
                               Region2d{ profile, {} }, top_role));
  return first;
}

void
cutCircularHole(SurfacePatch& face, const Eigen::Vector3d& axis_point,
                const Eigen::Vector3d& axis_dir, double radius)
{
  PlanarFace& f = asPlanarFace(face);
  f.region.holes.push_back(Circle2d{ pierce(f, axis_point, axis_dir), radius });
}

void
cutSlot(SurfacePatch& face, const Eigen::Vector3d& end_a, const Eigen::Vector3d& end_b,
        const Eigen::Vector3d& axis_dir, double radius)
{
  PlanarFace& f = asPlanarFace(face);
  f.region.holes.push_back(
      Stadium2d{ pierce(f, end_a, axis_dir), pierce(f, end_b, axis_dir), radius });
}

} // namespace hps::generator
