#pragma once
/// \file model_catalog.h
/// \brief The catalogue of ground-truth parts: each one as trimmed patches plus a closed-form
/// solid, in its own coordinates, with the fixed pose that places it in the world.

#include <pcl_hierarchical_seg/generator/trimmed_patch.h>

#include <Eigen/Geometry>

#include <functional>
#include <string>
#include <vector>

namespace hps::generator {

/// A part as the sampler and the tests see it, in its local coordinates (millimetres).
struct ModelDefinition
{
  std::string name;
  std::string description;
  /// The faces of the part; a patch's index is its label.
  std::vector<SurfacePatch> patches;
  /// The solid as a point-membership test in local coordinates, written independently of the
  /// patches (from the part's dimensions, as a CSG formula), so that the tests can check that
  /// the patches are exactly its boundary with outward normals. Empty for the open
  /// single-primitive models.
  std::function<bool(const Eigen::Vector3d&)> inside;
  /// Local to world. Fixed per model (derived from its name, not from the seed) and never close
  /// to axis-aligned, so that no result depends on the part lying along the world axes.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();

  bool
  closed() const
  {
    return static_cast<bool>(inside);
  }
};

/// One entry of the catalogue: how to build a part's patches and solid.
struct CatalogEntry
{
  std::string name;
  std::string description; ///< one line: what the part is and which failure mode it probes
  std::function<ModelDefinition()> build;
};

/// All parts, in the order `hps_generate --list` prints them.
const std::vector<CatalogEntry>&
modelCatalog();

/// The named part with its name, description and pose filled in and every patch validated.
/// Throws std::invalid_argument for an unknown name.
ModelDefinition
defineModel(const std::string& name);

/// The fixed pose of a model: Euler angles (z, y, x) each between 20 and 70 degrees, redrawn
/// until no local axis is within 18 degrees of a world axis (every |R_ij| <= 0.95), and a
/// translation of up to 100 mm per axis; drawn from a hash of the name.
Eigen::Isometry3d
modelPose(const std::string& name);

namespace detail {
// Each models_*.cpp registers its family of parts.
void
addPrismaticParts(std::vector<CatalogEntry>& catalog);
void
addTurnedParts(std::vector<CatalogEntry>& catalog);
void
addBlendedParts(std::vector<CatalogEntry>& catalog);
void
addSinglePrimitives(std::vector<CatalogEntry>& catalog);
} // namespace detail

} // namespace hps::generator
