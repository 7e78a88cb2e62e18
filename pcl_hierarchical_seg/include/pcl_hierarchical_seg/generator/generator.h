#pragma once
/// \file generator.h
/// \brief Ground-truth point clouds of CAD-like parts: positions, exact outward normals and
/// curvatures, a patch label and a primitive type per point, and each patch's primitive.
///
/// Parts are assembled from trimmed patches of the five primitive types (model_catalog.h),
/// in millimetres, placed at a fixed non-axis-aligned pose per model. Points are sampled
/// area-uniformly (or with a smooth density variation), optionally with Gaussian noise and
/// uniform outliers, and returned in random order. The same options give the same cloud,
/// bit for bit. Thread-safe: no shared mutable state.

#include <pcl_hierarchical_seg/core/point_subset.h>
#include <pcl_hierarchical_seg/core/primitive.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace hps::generator {

/// The label of an outlier point (not on any patch).
constexpr std::uint32_t kOutlierLabel = 0xFFFFFFFFu;
/// The type code of an outlier point (0-4 are PrimitiveType codes).
constexpr std::uint8_t kOutlierType = 255;

struct GeneratorOptions
{
  /// Number of surface points (outliers come on top), >= 1.
  std::size_t points = 20000;
  /// Gaussian noise sigma per coordinate, as a fraction of the bounding-box diagonal, >= 0.
  double noise = 0;
  /// Extra outliers, as a fraction of `points`: round(outliers * points) points uniform in
  /// the bounding box enlarged by 2.5 % of its diagonal on every side, >= 0.
  double outliers = 0;
  /// In [0, 1]. 0: area-uniform. d > 0: a smooth density varying up to (1 + 9 d)-fold across
  /// the part (a linear ramp plus a gentle wave in position), still exactly `points` points.
  double uneven_density = 0;
  std::uint64_t seed = 1;
};

/// Throws std::invalid_argument, saying which option is wrong.
void
validateOptions(const GeneratorOptions& options);

struct ModelInfo
{
  std::string name;
  std::string description;
  std::size_t n_patches = 0;
  bool closed = false; ///< a watertight solid (false for the single-primitive patches)
};

/// One ground-truth patch (a CAD face) of a generated model, in world coordinates.
struct Patch
{
  std::uint32_t label = 0; ///< 0 .. patches.size() - 1, its index
  PrimitiveType type = PrimitiveType::Plane;
  Primitive primitive;      ///< the untrimmed carrier surface
  std::string role;         ///< "top face", "hole wall", "shoulder fillet (concave)", ...
  std::size_t n_points = 0; ///< its surface points in this cloud (0 is possible for tiny N)
  double area = 0;          ///< exact area of the trimmed patch, mm^2
  /// +1 when the point normals equal hps::normalAt(primitive, p) (away from the axis, centre
  /// or circular axis), -1 when they are its opposite (holes, cups, concave fillets). Planes:
  /// always +1, the plane's normal is the outward one.
  int orientation = 1;
};

struct GeneratedModel
{
  std::string name;
  std::string description;
  GeneratorOptions options;
  bool closed = false;
  /// positions (with noise), normals (unit, outward from the solid, exact at the noise-free
  /// foot point; NaN for outliers), curvatures (exact signed principal curvatures k1 <= k2 at
  /// the foot point, core convention; NaN for outliers). No weights.
  PointData points;
  std::vector<std::uint32_t> labels; ///< patch label per point, kOutlierLabel for outliers
  std::vector<std::uint8_t> types; ///< PrimitiveType code per point, kOutlierType for outliers
  std::vector<Patch> patches;
  /// Diagonal of the axis-aligned bounding box of the posed part (exact for the planar faces,
  /// within 1e-4 relative otherwise); independent of the options. Noise and outliers scale
  /// with it.
  double bbox_diagonal = 0;
  std::size_t n_outliers = 0;
};

/// The catalogue: name, one-line description, patch count, closedness.
std::vector<ModelInfo>
listModels();

/// Generates the named model. Throws std::invalid_argument for an unknown name or bad options.
GeneratedModel
generateModel(const std::string& name, const GeneratorOptions& options = GeneratorOptions());

} // namespace hps::generator
