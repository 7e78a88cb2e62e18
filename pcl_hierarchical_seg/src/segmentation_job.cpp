#include <pcl_hierarchical_seg/io/config.h>
#include <pcl_hierarchical_seg/io/segmentation_job.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <optional>
#include <type_traits>

namespace hps {

namespace {

double
secondsSince(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

} // namespace

const char*
toString(JobStage stage)
{
  switch (stage) {
  case JobStage::Input:
    return "input";
  case JobStage::Segmentation:
    return "segmentation";
  case JobStage::Output:
    return "output";
  }
  return "?";
}

bool
usesFileNormals(const LoadedCloud& cloud, bool estimate_normals)
{
  return cloud.normalsComplete() && !estimate_normals;
}

std::size_t
minimumValidPoints(const SegmentationParameters& params)
{
  return std::max(pcl::HierarchicalSegmentationState::kMinimumPoints, knnColumns(params) + 1);
}

void
checkEnoughPoints(const LoadedCloud& cloud, const SegmentationParameters& params,
                  const std::string& path)
{
  const std::size_t needed = minimumValidPoints(params);
  if (cloud.valid_points < needed)
    throw FileError(
        path, "only " + std::to_string(cloud.valid_points) +
                  " points with finite coordinates; at least " + std::to_string(needed) +
                  " are needed (more than k_graph and k_normals, and at least " +
                  std::to_string(pcl::HierarchicalSegmentationState::kMinimumPoints) + ")");
}

std::map<std::string, std::size_t>
segmentTypeCounts(const std::vector<pcl::SegmentPrimitive>& primitives)
{
  std::map<std::string, std::size_t> counts;
  for (const pcl::SegmentPrimitive& p : primitives)
    ++counts[p.fitted ? toString(p.type) : "unfitted"];
  return counts;
}

std::string
typeSummary(const std::map<std::string, std::size_t>& types)
{
  // Fitted types in PrimitiveType order, "unfitted" last.
  std::vector<std::pair<std::string, std::size_t>> ordered;
  for (const std::string& name : primitiveNames(kAllPrimitives))
    if (types.count(name))
      ordered.emplace_back(name, types.at(name));
  for (const auto& [name, count] : types)
    if (std::none_of(ordered.begin(), ordered.end(),
                     [&](const auto& entry) { return entry.first == name; }))
      ordered.emplace_back(name, count);
  std::string summary;
  for (const auto& [name, count] : ordered) {
    std::string word = name;
    if (count > 1 && name != "unfitted")
      word = name == "torus" ? "tori" : name + "s";
    summary += (summary.empty() ? "" : ", ") + std::to_string(count) + " " + word;
  }
  return summary.empty() ? "none" : summary;
}

std::vector<SegmentRecord>
segmentRecords(const pcl::HierarchicalPrimitiveSegmentation<pcl::PointXYZ>& seg,
               const pcl::PointCloud<pcl::PointXYZ>& cloud,
               const std::vector<pcl::PointIndices>& clusters)
{
  const std::vector<pcl::SegmentPrimitive>& primitives = seg.getSegmentPrimitives();
  const Segmentation& segmentation = seg.getSegmentation();
  std::vector<SegmentRecord> records;
  for (std::size_t s = 0; s < clusters.size(); ++s) {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const auto i : clusters[s].indices)
      centroid += cloud[i].getVector3fMap().cast<double>();
    if (!clusters[s].indices.empty())
      centroid /= static_cast<double>(clusters[s].indices.size());
    std::optional<Primitive> primitive;
    const PrimitiveFit& fit = segmentation.segments[s].fit;
    if (primitives[s].fitted && fit.ok())
      primitive = seg.getFrame().toInput(fit.primitive);
    records.push_back(makeSegmentRecord(static_cast<std::uint32_t>(s), primitives[s].size,
                                        primitives[s].rms, centroid, primitive));
  }
  return records;
}

SegmentsDocument
segmentsDocument(const pcl::HierarchicalPrimitiveSegmentation<pcl::PointXYZ>& seg,
                 const pcl::PointCloud<pcl::PointXYZ>& cloud,
                 const std::vector<pcl::PointIndices>& clusters, const std::string& input_path,
                 bool normals_from_file)
{
  SegmentsDocument doc;
  doc.input.path = input_path;
  doc.input.points = cloud.size();
  doc.input.valid_points = seg.getTreePointIndices().size();
  doc.input.normals = normals_from_file ? "from file" : "estimated";
  doc.input.bbox_diagonal = seg.getFrame().scale;
  doc.input.noise_level = seg.getPointGeometry().noise_level;
  doc.input.point_spacing = seg.getPointGeometry().spacing;
  doc.segments = segmentRecords(seg, cloud, clusters);
  doc.parameters = seg.getParameters();
  doc.timings = seg.getTimings();
  return doc;
}

void
writeAllOrNone(const std::vector<OutputWriter>& writers,
               const std::function<void(const std::string&)>& written)
{
  std::vector<std::string> done;
  for (const auto& [path, write] : writers) {
    try {
      write();
    } catch (...) {
      for (const std::string& path_done : done) {
        std::error_code ignored;
        std::filesystem::remove(path_done, ignored);
      }
      throw;
    }
    done.push_back(path);
    if (written)
      written(path);
  }
}

SegmentationSummary
runSegmentationJob(const LoadedCloud& cloud, const SegmentationParameters& params,
                   const SegmentationOutputs& outputs, const SegmentationJobOptions& options)
{
  if (!cloud.points)
    throw SegmentationJobError(JobStage::Input, options.input_path + ": no cloud");
  try {
    checkEnoughPoints(cloud, params, options.input_path);
  } catch (const FileError& e) {
    throw SegmentationJobError(JobStage::Input, e.what());
  }
  SegmentationSummary summary;
  summary.points = cloud.points->size();
  summary.normals_from_file = usesFileNormals(cloud, options.estimate_normals);

  pcl::HierarchicalPrimitiveSegmentation<pcl::PointXYZ> seg;
  seg.setInputCloud(cloud.points);
  if (summary.normals_from_file)
    seg.setInputNormals(cloud.normals);
  seg.setParameters(params);
  if (options.progress)
    seg.setProgressCallback(options.progress);
  std::vector<pcl::PointIndices> clusters;
  auto start = std::chrono::steady_clock::now();
  try {
    seg.extract(clusters);
  } catch (const std::exception& e) {
    throw SegmentationJobError(JobStage::Segmentation,
                               std::string("segmentation failed: ") + e.what());
  }
  summary.segmentation_seconds = secondsSince(start);
  if (clusters.empty())
    throw SegmentationJobError(JobStage::Segmentation,
                               "segmentation of " + options.input_path +
                                   " failed (see PCL's message on stderr)");
  const std::vector<std::uint32_t>& labels = seg.getPointLabels();
  summary.valid_points = seg.getTreePointIndices().size();
  summary.segments = clusters.size();
  summary.unassigned =
      static_cast<std::size_t>(std::count(labels.begin(), labels.end(), kUnlabelled));
  summary.types = segmentTypeCounts(seg.getSegmentPrimitives());
  summary.timings = seg.getTimings();

  std::vector<OutputWriter> writers;
  if (!outputs.tree_json.empty())
    writers.emplace_back(outputs.tree_json, [&] {
      static_assert(std::is_same_v<pcl::Indices, std::vector<int>>,
                    "the tree writer takes int indices");
      writeTreeJson(outputs.tree_json, seg.getHierarchy(), seg.getFrame(),
                    seg.getTreePointIndices());
    });
  if (!outputs.labelled_cloud.empty())
    writers.emplace_back(outputs.labelled_cloud, [&] {
      saveLabelledCloud(outputs.labelled_cloud, *cloud.points, labels, {}, outputs.binary);
    });
  if (!outputs.segments_json.empty())
    writers.emplace_back(outputs.segments_json, [&] {
      writeSegmentsJson(outputs.segments_json,
                        segmentsDocument(seg, *cloud.points, clusters, options.input_path,
                                         summary.normals_from_file));
    });
  start = std::chrono::steady_clock::now();
  try {
    writeAllOrNone(writers, [&](const std::string& path) {
      summary.written.push_back(path);
      if (options.written)
        options.written(path);
    });
  } catch (const std::exception& e) {
    throw SegmentationJobError(JobStage::Output, e.what());
  }
  summary.writing_seconds = secondsSince(start);
  return summary;
}

} // namespace hps
