#pragma once
/// \file segment_json.h
/// \brief The JSON documents of hps_segment: SEGMENTS.json (every segment's primitive, the
/// parameters, the timings, the input) and the cluster tree (--tree-out); writers and
/// checking readers.
///
/// SEGMENTS.json ("format": "hps_segments", "version": 1):
/// \code
/// { "format": "hps_segments", "version": 1,
///   "input": { "path": "part.pcd", "points": 8000, "valid_points": 8000,
///              "normals": "estimated", "bbox_diagonal": 141.4 },
///   "segments": [
///     { "id": 0, "type": "plane", "n_points": 1500, "rms": 0.0004,
///       "centroid": [x, y, z],
///       "params": { "normal": [nx, ny, nz], "d": d, "point": [x, y, z] },
///       "coefficients": [a, b, c, d] }, ... ],
///   "parameters": { every field of hps::SegmentationParameters by name },
///   "timings": { "knn": s, "normals": s, ..., "fitting": s, "total": s } }
/// \endcode
///  - id is the segment's label in the labelled cloud (0 the largest segment); n_points its
///    points; rms the RMS distance of its points to its primitive relative to the bounding-
///    box diagonal of the segmented points (input.bbox_diagonal); centroid the mean of its
///    points. Lengths are in the input's units, angles in radians.
///  - params, by type:
///      plane    normal (unit), d (normal . x + d = 0), point (the projection of the
///               segment's centroid on the plane);
///      sphere   center, radius;
///      cylinder axis_point (the point of the axis nearest the centroid), axis_dir (unit),
///               radius;
///      cone     apex, axis_dir (unit, from the apex towards the opening), half_angle;
///      torus    center, axis_dir (unit), major_radius (of the circular axis), minor_radius.
///  - coefficients: the same primitive as pcl::ModelCoefficients values (float) in PCL's
///    layouts (primitive_coefficients.h), ready for PCLVisualizer::addPlane and the like.
///  - A segment that no primitive fits has "type": null, "params": {}, "coefficients": [].
///  - timings: seconds of each stage of the method (hps::StageTimings) and their total.
///
/// The tree ("format": "hps_cluster_tree", "version": 1) lists the inner nodes only: the
/// N leaves are the tree points 0 .. N-1 (leaf p is input point point_indices[p]), and inner
/// node N + m is the m-th merge, so 2N - 1 nodes take N - 1 entries:
/// \code
/// { "format": "hps_cluster_tree", "version": 1, "points": N, "root": 2N-2,
///   "bbox_diagonal": 141.4, "point_indices": [ ... N input indices ... ],
///   "nodes": [ { "id": N, "children": [3, 7], "parent": N+5, "size": 2, "cost": 0,
///                "rms": 0, "type": "plane", "coefficients": [a, b, c, d] }, ... ] }
/// \endcode
///  - cost is Cost(e) of the merge (the weighted squared residual of the node's points) in
///    the normalised frame, where the bounding-box diagonal is 1; rms = sqrt(cost / weight)
///    is relative to the diagonal; "bridge": true marks a merge across components of U;
///    type and coefficients (input units, PCL layout) are there when the node has a
///    primitive. The root's parent is null.

#include <pcl_hierarchical_seg/core/cluster_tree.h>
#include <pcl_hierarchical_seg/core/normalised_frame.h>
#include <pcl_hierarchical_seg/core/primitive.h>
#include <pcl_hierarchical_seg/core/segmentation_pipeline.h>
#include <pcl_hierarchical_seg/io/file_error.h>

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace hps {

constexpr int kSegmentsFormatVersion = 1;
constexpr int kTreeFormatVersion = 1;

/// One segment of SEGMENTS.json.
struct SegmentRecord
{
  std::uint32_t id = 0; ///< its label in the labelled cloud
  std::size_t n_points = 0;
  double rms = 0;                                     ///< relative to the bounding-box diagonal
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero(); ///< input units
  std::optional<Primitive> primitive;                 ///< input units; none when none fits
};

/// What SEGMENTS.json says of the input.
struct InputRecord
{
  std::string path;
  std::size_t points = 0;       ///< points in the file
  std::size_t valid_points = 0; ///< points with finite coordinates (and normal, when used)
  std::string normals;          ///< "estimated" or "from file"
  double bbox_diagonal = 0;     ///< of the segmented points, input units
  /// As measured on the cloud, relative to bbox_diagonal: the noise level the inlier test
  /// scales with (when parameters.noise_level is 0) and the point spacing (median distance to
  /// the k_graph-th neighbour). 0 in files written before they were recorded.
  double noise_level = 0;
  double point_spacing = 0;
};

/// The whole SEGMENTS.json.
struct SegmentsDocument
{
  int version = kSegmentsFormatVersion;
  InputRecord input;
  std::vector<SegmentRecord> segments;
  SegmentationParameters parameters;
  StageTimings timings;
};

/// The stages of StageTimings with the names SEGMENTS.json gives them ("knn", "normals",
/// "orientation", "curvatures", "weights", "primitive_normals", "clustering", "cut",
/// "refinement", "fitting"), in pipeline order, with their seconds.
std::vector<std::pair<std::string, double>>
namedStageTimes(const StageTimings& timings);

/// A segment record, with a cylinder's axis point moved to the point of its axis nearest the
/// centroid (the file format promises that; fits may report any point of the axis).
SegmentRecord
makeSegmentRecord(std::uint32_t id, std::size_t n_points, double rms,
                  const Eigen::Vector3d& centroid, std::optional<Primitive> primitive);

/// The document as JSON text (see the file comment).
std::string
segmentsToJson(const SegmentsDocument& document, int indent = 2);

/// Reads SEGMENTS.json text back. The primitives come from the named params (exact
/// doubles); the coefficients must be present, of the type's count and valid.
/// \throws FileError naming `source` and the problem (bad JSON, another format or a newer
///         version, a missing or mistyped member, with the segment it is in).
SegmentsDocument
segmentsFromJson(const std::string& json, const std::string& source);

/// Writes segmentsToJson(document) atomically (temporary file and rename).
/// \throws FileError
void
writeSegmentsJson(const std::string& path, const SegmentsDocument& document);

/// Reads a SEGMENTS.json file. \throws FileError
SegmentsDocument
readSegmentsJson(const std::string& path);

/// One inner node of the tree document.
struct TreeNodeRecord
{
  NodeId id = kNoNode;
  std::array<NodeId, 2> children{ { kNoNode, kNoNode } };
  NodeId parent = kNoNode; ///< kNoNode for the root
  std::size_t size = 0;    ///< points under the node
  double cost = 0;         ///< Cost(e) in the normalised frame (diagonal 1)
  double rms = 0;          ///< relative to the bounding-box diagonal
  bool bridge = false;
  std::optional<Primitive> primitive; ///< input units (from float coefficients)
};

/// The tree document: the leaves are implicit (see the file comment).
struct TreeDocument
{
  int version = kTreeFormatVersion;
  std::size_t point_count = 0; ///< N: leaves 0 .. N-1
  double bbox_diagonal = 1;
  std::vector<int> point_indices;    ///< input index of each tree point
  std::vector<TreeNodeRecord> nodes; ///< N - 1 inner nodes; nodes[m].id == N + m

  NodeId
  root() const
  {
    return point_count == 0 ? kNoNode : static_cast<NodeId>(2 * point_count - 2);
  }
  bool
  isLeaf(NodeId node) const
  {
    return node < point_count;
  }
  /// The record of an inner node. \throws std::out_of_range for a leaf or an unknown id.
  const TreeNodeRecord&
  node(NodeId id) const;
  /// The input indices of a node's points (a leaf: its own), ascending.
  std::vector<int>
  pointsOf(NodeId node) const;
};

/// The tree as JSON text. `point_indices` maps tree points to input indices (empty:
/// identity); the frame converts the nodes' primitives to input units.
/// \throws std::invalid_argument when point_indices does not have tree.pointCount() entries.
std::string
treeToJson(const ClusterTree& tree, const NormalisedFrame& frame,
           const std::vector<int>& point_indices = {});

/// Writes treeToJson() atomically, streaming (large trees are not built in memory first).
/// \throws FileError, std::invalid_argument as treeToJson()
void
writeTreeJson(const std::string& path, const ClusterTree& tree, const NormalisedFrame& frame,
              const std::vector<int>& point_indices = {});

/// Reads tree JSON text back, checking that it is one binary tree over the points.
/// \throws FileError naming `source` and the problem.
TreeDocument
treeFromJson(const std::string& json, const std::string& source);

/// Reads a tree JSON file. \throws FileError
TreeDocument
readTreeJson(const std::string& path);

} // namespace hps
