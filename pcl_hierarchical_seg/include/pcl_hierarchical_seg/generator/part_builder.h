#pragma once
/// \file part_builder.h
/// \brief Helpers the model definitions are written with: faces of prisms and of turned parts,
/// holes and slots cut into faces, and the small predicates their solids are written with.

#include <pcl_hierarchical_seg/generator/trimmed_patch.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace hps::generator {

/// A planar face in `frame` (its z is the outward normal) trimmed to `region`.
SurfacePatch
planarFace(const Frame& frame, Region2d region, std::string role);

/// A disc (inner_radius 0) or annulus centred on the z axis of `axis`, in the plane at
/// `height` along it, with outward normal +z when `facing_up`, else -z.
SurfacePatch
ringFace(const Frame& axis, double height, double inner_radius, double outer_radius,
         bool facing_up, std::string role);

/// A full cylinder band around the z axis of `axis` (see CylinderBand).
SurfacePatch
cylinderBand(const Frame& axis, double radius, double z_min, double z_max, int orientation,
             std::string role);

/// A full cone band around the z axis of `axis` from (z_min, radius_at_min) to
/// (z_max, radius_at_max) (see ConeBand).
SurfacePatch
coneBand(const Frame& axis, double z_min, double radius_at_min, double z_max,
         double radius_at_max, int orientation, std::string role);

/// A full sphere zone about the origin of `frame` (see SphereZone).
SurfacePatch
sphereZone(const Frame& frame, double radius, double z_min, double z_max, int orientation,
           std::string role);

/// A full-azimuth torus band about the origin and z axis of `frame` (see TorusBand).
SurfacePatch
torusBand(const Frame& frame, double major_radius, double minor_radius, double tube_start,
          double tube_end, int orientation, std::string role);

/// Appends the faces of the right prism that sweeps `profile` (counter-clockwise in the xy
/// plane of `frame`) along the frame's z from z_min to z_max: one side face per edge (edge i
/// runs from vertex i to vertex i + 1; its face has x along the edge from 0 to its length and
/// y = the frame's z), then the bottom and the top cap. `side_roles` names the sides (one per
/// edge). Returns the index of the first side face.
std::size_t
addPrism(std::vector<SurfacePatch>& patches, const Frame& frame, const Polygon2d& profile,
         double z_min, double z_max, const std::vector<std::string>& side_roles,
         const std::string& bottom_role, const std::string& top_role);

/// Cuts the section of the cylinder (axis_point + t axis_dir, radius) out of a planar face.
/// The axis must be perpendicular to the face (throws std::logic_error otherwise): then the
/// section is a circle.
void
cutCircularHole(SurfacePatch& face, const Eigen::Vector3d& axis_point,
                const Eigen::Vector3d& axis_dir, double radius);

/// Cuts the section of a slot (the points within `radius` of the segment end_a end_b, swept
/// along axis_dir) out of a planar face perpendicular to axis_dir.
void
cutSlot(SurfacePatch& face, const Eigen::Vector3d& end_a, const Eigen::Vector3d& end_b,
        const Eigen::Vector3d& axis_dir, double radius);

// Predicates for the closed-form solids (local coordinates).

/// Distance from p to the z axis.
inline double
axialRadius(const Eigen::Vector3d& p)
{
  return std::hypot(p.x(), p.y());
}

/// Distance from p to the line through `point` along the unit `dir`.
inline double
distanceToLine(const Eigen::Vector3d& p, const Eigen::Vector3d& point,
               const Eigen::Vector3d& dir)
{
  const Eigen::Vector3d v = p - point;
  return (v - v.dot(dir) * dir).norm();
}

/// True when lo <= p <= hi componentwise.
inline bool
insideAlignedBox(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi)
{
  return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
}

/// Distance from p to the box [-half, half] (0 inside).
inline double
distanceToCentredBox(const Eigen::Vector3d& p, const Eigen::Vector3d& half)
{
  return (p.cwiseAbs() - half).cwiseMax(0.0).norm();
}

} // namespace hps::generator
