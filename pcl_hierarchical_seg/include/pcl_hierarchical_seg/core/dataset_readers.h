#pragma once
/// \file dataset_readers.h
/// \brief Readers of the two labelled public data sets we evaluate on (docs/REAL_DATA.md):
/// SHREC 2022 single primitives with exact parameters, and Fit4CAD labelled CAD clouds.
///
/// No PCL: points come back as Eigen vectors, ground truth in the core's own types
/// (hps::Primitive, hps::LabelledSegment). Every reader throws DatasetFormatError naming the
/// file and the line on malformed input, never returns a partial result.

#include <pcl_hierarchical_seg/core/primitive.h>
#include <pcl_hierarchical_seg/core/segmentation_metrics.h>
#include <pcl_hierarchical_seg/core/segmentation_pipeline.h>

#include <Eigen/Core>

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace hps {

/// A file that cannot be opened or does not have the expected format. what() is
/// "<path>:<line>: <reason>" (line 0 when the problem is not on one line, e.g. a missing file).
class DatasetFormatError : public std::runtime_error
{
public:
  DatasetFormatError(const std::string& path, std::size_t line, const std::string& reason);
  const std::string&
  path() const
  {
    return path_;
  }
  std::size_t
  line() const
  {
    return line_;
  }

private:
  std::string path_;
  std::size_t line_;
};

// ---------------------------------------------------------------------------------------------
// SHREC 2022 ("Fitting and recognition of simple geometric primitives on point clouds",
// Romanengo et al. 2022): one primitive per cloud.

/// A SHREC cloud `pointCloudN.txt`: one point a line, `x,y,z` (8,100 lines in the data set;
/// any count is accepted). Blank lines are skipped; anything else that is not three finite
/// comma-separated numbers is an error.
std::vector<Eigen::Vector3d>
readShrecCloud(const std::string& path);

/// A SHREC ground truth `GTpointCloudN.txt`, in the core's conventions.
struct ShrecGroundTruth
{
  /// The file's own type code: 1 plane, 2 cylinder, 3 sphere, 4 cone, 5 torus.
  int shrec_code = 0;
  PrimitiveType type = PrimitiveType::Plane;
  /// Axes and normals normalised. A cone's axis_dir points from the apex into the cone only
  /// when a cloud was given to readShrecGroundTruth (SHREC itself compares axes up to sign).
  Primitive primitive;
};

/// Reads a SHREC ground-truth file: one value a line, line 1 the type code, then
///   1 plane:    normal(3), point on the plane(3)
///   2 cylinder: radius, axis(3), point on the axis(3)
///   3 sphere:   radius, centre(3)
///   4 cone:     half-angle (radians, from the axis), axis(3), apex(3)
///   5 torus:    major radius, minor radius, axis(3), centre(3)
/// The plane layout is that of the SHREC 2022 participants' parsers; the training subset we
/// have holds no plane. Exactly that many values must follow the code; radii must be > 0, the
/// half-angle in (0, pi/2), axes and normals non-zero.
/// \param cloud when given, a cone's axis is flipped if needed so that the points lie on the
///        side it points to (mean <p - apex, axis> > 0), as hps::Cone requires.
ShrecGroundTruth
readShrecGroundTruth(const std::string& path,
                     const std::vector<Eigen::Vector3d>* cloud = nullptr);

/// How far a fitted primitive is from the true one of the same type. Lengths are relative to
/// `diagonal` (the cloud's bounding-box diagonal), radii relative to the true radius, angles
/// in radians; entries that do not apply to the type are 0.
struct ParameterErrors
{
  double radius = 0;       ///< |r - r*| / r*: sphere, cylinder; torus major radius
  double minor_radius = 0; ///< |r - r*| / r*: torus minor radius
  /// Angle between the axes as lines (cylinder, cone, torus) or the normals as lines (plane).
  double axis_angle = 0;
  /// Sphere and torus centre, cone apex: distance / diagonal. Cylinder: distance between the
  /// axes at the true axis' point nearest `reference`; plane: distance from the fitted plane to
  /// the projection of `reference` on the true one.
  double position = 0;
  double half_angle = 0; ///< |theta - theta*|: cone
};

/// Compares `fitted` with `truth` (both of the same type: std::invalid_argument otherwise).
/// \param reference a point of the data, e.g. its centroid (see ParameterErrors::position).
ParameterErrors
parameterErrors(const Primitive& fitted, const Primitive& truth, double diagonal,
                const Eigen::Vector3d& reference);

/// One cloud of a single primitive, fitted as the pipeline would fit a segment of it.
struct SinglePrimitiveFit
{
  double diagonal = 0;                                ///< bounding-box diagonal (input units)
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero(); ///< of the points
  /// fitPrimitive(truth's type) then refineGeometrically, in input coordinates.
  FitStatus status = FitStatus::Degenerate;
  Primitive fitted;
  ParameterErrors errors; ///< of `fitted` against the truth, when status == Ok
  /// The same for the closed-form fit before refineGeometrically: how good the estimated
  /// normals and curvatures are, which the polish hides on clean data.
  ParameterErrors closed_form_errors;
  /// fitSegment over every type (the type selection a segment gets), in input coordinates.
  PrimitiveFit selected;
};

/// Per-point geometry exactly as the pipeline computes it for `params` (normalised frame,
/// k-NN table, PCA normals, sharpening, orientation, curvatures: computePointGeometry), then
/// the two fits of SinglePrimitiveFit with the pipeline's segment-fit options (all types,
/// polished, residual floor params.cost_floor).
/// 	hrows std::invalid_argument on an empty cloud or bad parameters.
SinglePrimitiveFit
fitSinglePrimitive(const std::vector<Eigen::Vector3d>& cloud, const Primitive& truth,
                   const SegmentationParameters& params = SegmentationParameters());

/// The ids N of the SHREC pairs `pointCloudN.txt` + `GTpointCloudN.txt` present in `dir`,
/// ascending. Throws DatasetFormatError when `dir` is not a directory.
std::vector<int>
listShrecClouds(const std::string& dir);

// ---------------------------------------------------------------------------------------------
// Fit4CAD ("Fit4CAD: A point cloud benchmark for fitting simple geometric primitives in CAD
// models", Romanengo et al. 2021): CAD clouds labelled per primitive.

/// One ground-truth primitive of a Fit4CAD cloud.
struct Fit4CadPrimitive
{
  int id = 0;            ///< K of `PrimitiveK`
  std::string type_name; ///< as written: Plane, Cylinder, Cone, Sphere, Torus
  /// Type and 0-based point indices (ascending, unique). Points on a shared edge belong to
  /// every primitive that touches them, so segments overlap (scoreSegmentation allows it).
  LabelledSegment segment;
  /// The implicit form, as written: plane a b c d (ax + by + cz + d = 0); cylinder, cone and
  /// sphere the 10 coefficients of a quadric; torus the 35 of a quartic (order: the Fit4CAD
  /// paper).
  std::vector<double> coefficients;
};

struct Fit4CadCloud
{
  std::string name; ///< e.g. "PC29"
  std::vector<Eigen::Vector3d> points;
  std::vector<Fit4CadPrimitive> primitives; ///< by increasing id

  /// The primitives' segments, for scoreSegmentation.
  std::vector<LabelledSegment>
  groundTruth() const;
};

/// The ground truth with the split faces of one surface joined. Fit4CAD labels B-rep faces,
/// and CAD kernels cut one surface into several faces (a full cylinder or sphere into two
/// halves along a seam): such faces have the same implicit equation and touch, with no
/// geometric edge between them, so no segmentation can tell them apart. Two primitives are
/// joined (transitively) when they have the same type, the same coefficients up to scale
/// (relative difference < 1e-6) and some of their points are within `max_gap` of each other;
/// faces of one surface that do not touch (two coplanar faces apart) stay separate. The type
/// is kept, points are the union.
/// \param max_gap in the cloud's units; <= 0: three times the median distance from a point to
///        its nearest neighbour.
std::vector<LabelledSegment>
joinSplitFaces(const Fit4CadCloud& cloud, double max_gap = 0);

/// Reads `<dir>/<name>.txt` (`Points:=[` then `[x, y, z],` per point, then `];`),
/// `<dir>/<name>_primitives.txt` (`PrimitiveK:=[i j k ...];`, 1-based point indices) and
/// `<dir>/<name>_implicit.txt` (`PrimitiveK :=[Type, [coefficients]];`). Statements may span
/// lines. Both primitive files must name the same K; every index must be in 1..points; an
/// index listed twice under one primitive is kept once.
Fit4CadCloud
readFit4Cad(const std::string& dir, const std::string& name);

/// The names `PCn` of the clouds in `dir` that have all three files, by increasing n.
/// Throws DatasetFormatError when `dir` is not a directory.
std::vector<std::string>
listFit4CadClouds(const std::string& dir);

} // namespace hps
