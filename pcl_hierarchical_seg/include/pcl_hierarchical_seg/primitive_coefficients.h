#pragma once
/// \file primitive_coefficients.h
/// \brief Conversions between the core's primitives and pcl::ModelCoefficients.
///
/// Layouts follow PCL's sample-consensus models, so a segment's coefficients can be handed to
/// pcl::SampleConsensusModel*, pcl::ProjectInliers or PCLVisualizer::add{Plane,Sphere,...}:
///  - plane    (SACMODEL_PLANE):    [a, b, c, d], a x + b y + c z + d = 0, (a, b, c) unit
///  - sphere   (SACMODEL_SPHERE):   [cx, cy, cz, radius]
///  - cylinder (SACMODEL_CYLINDER): [px, py, pz, ax, ay, az, radius], p on the axis, a unit
///  - cone     (SACMODEL_CONE):     [apex x, y, z, ax, ay, az, half_angle], a unit and pointing
///                                  from the apex into the cone, half_angle in radians
///  - torus    (PCL 1.15's SACMODEL_TORUS layout; PCL 1.13 has no torus model):
///                                  [major_radius, minor_radius, cx, cy, cz, ax, ay, az]

#include <pcl_hierarchical_seg/core/primitive.h>

#include <pcl/ModelCoefficients.h>
#include <pcl/sample_consensus/model_types.h>

#include <optional>
#include <string>

namespace hps {

/// Number of coefficients of a type's layout (4, 4, 7, 7, 8).
std::size_t
coefficientCount(PrimitiveType type);

/// The PCL sample-consensus model of a type; nullopt for the torus (not in PCL 1.13).
std::optional<pcl::SacModel>
sacModelOf(PrimitiveType type);

/// The primitive's coefficients in PCL's layout (see the file comment).
pcl::ModelCoefficients
toModelCoefficients(const Primitive& primitive);

/// Reads coefficients of the given type back. Returns nullopt, and says why in *error when
/// given, for a wrong count, a non-finite value, a zero axis or normal, or a non-positive
/// radius or an angle outside (0, pi/2). Axes and normals are normalised.
std::optional<Primitive>
fromModelCoefficients(PrimitiveType type, const pcl::ModelCoefficients& coefficients,
                      std::string* error = nullptr);

} // namespace hps
