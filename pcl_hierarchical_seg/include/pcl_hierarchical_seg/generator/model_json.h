#pragma once
/// \file model_json.h
/// \brief The ground-truth JSON written beside a generated cloud: model, options and, per
/// patch, label, role, type, point count, area, orientation and the primitive's parameters.
///
/// Layout (keys in this order; lengths in mm, angles in radians):
/// \code
/// { "format": "hps_ground_truth", "version": 1, "model": "flange", "description": "...",
///   "units": "mm", "closed": true,
///   "options": { "points": 20000, "noise": 0.0, "outliers": 0.0, "uneven_density": 0.0,
///                "seed": 1 },
///   "bbox_diagonal": 163.2, "n_points": 20000, "n_surface_points": 20000, "n_outliers": 0,
///   "outlier_label": 4294967295, "outlier_type": 255,
///   "patches": [ { "label": 0, "role": "flange back face", "type": "plane", "type_code": 0,
///                  "n_points": 4321, "area": 10474.2, "orientation": 1,
///                  "parameters": { "normal": [..], "d": .., "point": [..] },
///                  "coefficients": [a, b, c, d] }, ... ] }
/// \endcode
/// Parameters by type: plane normal, d (n . x + d = 0), point (the plane's point nearest the
/// origin); sphere center, radius; cylinder axis_point, axis_dir, radius; cone apex, axis_dir
/// (from the apex towards the opening), half_angle; torus center, axis_dir, major_radius,
/// minor_radius. "coefficients" is the same primitive in PCL's ModelCoefficients layout (see
/// primitive_coefficients.h; the torus in PCL 1.15's [R, r, cx, cy, cz, ax, ay, az]).

#include <pcl_hierarchical_seg/generator/generator.h>

#include <string>
#include <vector>

namespace hps::generator {

/// The model's ground truth as JSON text (no points), `indent` spaces per level (-1: one line).
std::string
patchesToJson(const GeneratedModel& model, int indent = 2);

/// Reads patchesToJson's output back: every field of the model except the per-point arrays,
/// which stay empty. Throws std::invalid_argument naming the field that is missing or wrong.
GeneratedModel
patchesFromJson(const std::string& text);

/// The primitive in PCL's coefficient layout, in double precision.
std::vector<double>
pclCoefficients(const Primitive& primitive);

} // namespace hps::generator
