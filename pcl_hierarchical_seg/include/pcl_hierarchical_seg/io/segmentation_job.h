#pragma once
/// \file segmentation_job.h
/// \brief One loaded cloud through pcl::HierarchicalPrimitiveSegmentation to its output files:
/// the labelled cloud (PCD), SEGMENTS.json and the cluster tree, each written atomically.
///
/// What hps_segment and hps_node have in common: the point-count check, the run of the class,
/// the SEGMENTS.json document and the all-or-none writing of the outputs. runSegmentationJob()
/// does the whole job; the pieces are public for callers that report between the steps.

#include <pcl_hierarchical_seg/hierarchical_primitive_segmentation.h>
#include <pcl_hierarchical_seg/io/cloud_io.h>
#include <pcl_hierarchical_seg/io/segment_json.h>

#include <cstddef>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace hps {

/// The files a job writes; an empty path is not written.
struct SegmentationOutputs
{
  std::string labelled_cloud; ///< PCD x y z rgb label (saveLabelledCloud)
  std::string segments_json;  ///< SEGMENTS.json (writeSegmentsJson)
  std::string tree_json;      ///< the cluster tree (writeTreeJson)
  bool binary = true;         ///< binary PCD, else ASCII
};

/// How a job runs.
struct SegmentationJobOptions
{
  /// The input as SEGMENTS.json names it (input.path).
  std::string input_path;
  /// Ignore the file's normals and estimate them.
  bool estimate_normals = false;
  /// The class's progress (stage, fraction), from the calling thread.
  pcl::SegmentationProgressCallback progress;
  /// Called after each output file is complete, with its path (before the next is started).
  std::function<void(const std::string&)> written;
};

/// What a job did.
struct SegmentationSummary
{
  std::size_t points = 0;       ///< in the file
  std::size_t valid_points = 0; ///< segmented (finite, with a usable normal when given)
  bool normals_from_file = false;
  std::size_t segments = 0;
  std::size_t unassigned = 0; ///< points without a segment (label kUnlabelled)
  /// Segments by primitive type name ("plane", ...; "unfitted" for none).
  std::map<std::string, std::size_t> types;
  StageTimings timings;             ///< the method's stages (getTimings())
  double segmentation_seconds = 0;  ///< extract(), wall clock
  double writing_seconds = 0;       ///< all outputs, wall clock
  std::vector<std::string> written; ///< the output paths, in the order written
};

/// Where a job failed: the input (too few points), the method, or an output.
enum class JobStage
{
  Input,
  Segmentation,
  Output
};

/// "input", "segmentation", "output".
const char*
toString(JobStage stage);

/// A failed job: what() is one line naming the problem (and the file where there is one).
class SegmentationJobError : public std::runtime_error
{
public:
  SegmentationJobError(JobStage stage, const std::string& message) :
    std::runtime_error(message), stage_(stage)
  {}
  JobStage
  stage() const
  {
    return stage_;
  }

private:
  JobStage stage_;
};

/// Whether a job uses the file's normals: it has one for every valid point and
/// `estimate_normals` is off.
bool
usesFileNormals(const LoadedCloud& cloud, bool estimate_normals);

/// The fewest valid points the parameters can segment: more than k_graph and k_normals, and
/// HierarchicalSegmentationState::kMinimumPoints.
std::size_t
minimumValidPoints(const SegmentationParameters& params);

/// \throws FileError naming `path` when the cloud has fewer than minimumValidPoints().
void
checkEnoughPoints(const LoadedCloud& cloud, const SegmentationParameters& params,
                  const std::string& path);

/// "3 planes, 2 cylinders, 1 unfitted" ("none" without segments).
std::string
typeSummary(const std::map<std::string, std::size_t>& types);

/// Segments by type name of the last extract() ("unfitted" for none).
std::map<std::string, std::size_t>
segmentTypeCounts(const std::vector<pcl::SegmentPrimitive>& primitives);

/// The segments for SEGMENTS.json: the core's double-precision primitives in input units and
/// each segment's centroid.
std::vector<SegmentRecord>
segmentRecords(const pcl::HierarchicalPrimitiveSegmentation<pcl::PointXYZ>& seg,
               const pcl::PointCloud<pcl::PointXYZ>& cloud,
               const std::vector<pcl::PointIndices>& clusters);

/// The SEGMENTS.json of the last extract() on `cloud`, read from `input_path`: the input as
/// the segmentation saw it (points, valid points, where the normals came from, the diagonal,
/// the measured noise level and spacing), the segments, the parameters and the stage times.
SegmentsDocument
segmentsDocument(const pcl::HierarchicalPrimitiveSegmentation<pcl::PointXYZ>& seg,
                 const pcl::PointCloud<pcl::PointXYZ>& cloud,
                 const std::vector<pcl::PointIndices>& clusters, const std::string& input_path,
                 bool normals_from_file);

/// One output: its path and the function that writes it (atomically).
using OutputWriter = std::pair<std::string, std::function<void()>>;

/// Writes every output in order, calling `written(path)` after each; on a failure removes the
/// outputs this call already wrote (a labelled cloud without its JSON would be a half result)
/// and rethrows.
void
writeAllOrNone(const std::vector<OutputWriter>& writers,
               const std::function<void(const std::string&)>& written = {});

/// Segments `cloud` with `params` and writes `outputs` (the tree first, then the labelled
/// cloud, SEGMENTS.json last: once it is there, so are the others). Each file goes to a
/// temporary name beside it and is renamed into place; if one fails, those written by this
/// call are removed.
/// \throws SegmentationJobError: JobStage::Input (too few valid points), Segmentation (the
///         class failed: its PCL_ERROR line says why), Output (a file could not be written:
///         the FileError's text).
SegmentationSummary
runSegmentationJob(const LoadedCloud& cloud, const SegmentationParameters& params,
                   const SegmentationOutputs& outputs,
                   const SegmentationJobOptions& options = {});

} // namespace hps
