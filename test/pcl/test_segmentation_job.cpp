#include <pcl_hierarchical_seg/io/segmentation_job.h>

#include <gtest/gtest.h>

#include <filesystem>

#include "temp_dir.h"
#include "test_node_support.h"

using hps::JobStage;
using hps::SegmentationJobError;

namespace {

hps::LoadedCloud
loadedBox(const hps_test::TempDir& dir, std::size_t points)
{
  hps_test::writeBoxCloud(dir.file("box.pcd"), points);
  return hps::loadCloud(dir.file("box.pcd"));
}

hps::SegmentationParameters
twoThreads()
{
  hps::SegmentationParameters params;
  params.threads = 2;
  return params;
}

} // namespace

TEST(SegmentationJob, WritesEveryOutputAndSummarises)
{
  hps_test::TempDir dir;
  const hps::LoadedCloud cloud = loadedBox(dir, 1500);
  hps::SegmentationOutputs outputs;
  outputs.labelled_cloud = dir.file("box.labelled.pcd");
  outputs.segments_json = dir.file("box.segments.json");
  outputs.tree_json = dir.file("box.tree.json");
  hps::SegmentationJobOptions options;
  options.input_path = "in/box.pcd";
  std::vector<std::string> seen;
  options.written = [&](const std::string& path) { seen.push_back(path); };
  const hps::SegmentationSummary s =
      hps::runSegmentationJob(cloud, twoThreads(), outputs, options);
  EXPECT_EQ(s.points, 1500u);
  EXPECT_EQ(s.valid_points, 1500u);
  EXPECT_TRUE(s.normals_from_file);
  EXPECT_GE(s.segments, 6u);
  std::size_t typed = 0;
  for (const auto& [name, count] : s.types)
    typed += count;
  EXPECT_EQ(typed, s.segments);
  EXPECT_GT(s.timings.total(), 0);
  // The tree first, SEGMENTS.json last.
  const std::vector<std::string> order = { outputs.tree_json, outputs.labelled_cloud,
                                           outputs.segments_json };
  EXPECT_EQ(s.written, order);
  EXPECT_EQ(seen, order);
  const hps::SegmentsDocument doc = hps::readSegmentsJson(outputs.segments_json);
  EXPECT_EQ(doc.input.path, "in/box.pcd");
  EXPECT_EQ(doc.input.normals, "from file");
  // The measured spacing, relative to the diagonal: 1,500 points on a box, well under a tenth.
  EXPECT_GT(doc.input.point_spacing, 1e-3);
  EXPECT_LT(doc.input.point_spacing, 0.1);
  EXPECT_GE(doc.input.noise_level, 0);
  EXPECT_LT(doc.input.noise_level, doc.input.point_spacing);
  // Exactly what the class measures on the same cloud (a sparse box measures its sampling at
  // edges as noise: 1.7e-3 of the diagonal, against a spacing of 4e-2).
  pcl::HierarchicalPrimitiveSegmentation<pcl::PointXYZ> seg;
  seg.setInputCloud(cloud.points);
  seg.setInputNormals(cloud.normals);
  seg.setParameters(twoThreads());
  std::vector<pcl::PointIndices> clusters;
  seg.extract(clusters);
  EXPECT_EQ(doc.input.noise_level, seg.getPointGeometry().noise_level);
  EXPECT_EQ(doc.input.point_spacing, seg.getPointGeometry().spacing);
  EXPECT_EQ(doc.segments.size(), s.segments);
  EXPECT_EQ(hps::readTreeJson(outputs.tree_json).point_count, 1500u);
  EXPECT_EQ(hps::loadCloud(outputs.labelled_cloud).points->size(), 1500u);
}

TEST(SegmentationJob, EstimatedNormalsAndOnlyTheAskedOutputs)
{
  hps_test::TempDir dir;
  const hps::LoadedCloud cloud = loadedBox(dir, 1500);
  hps::SegmentationOutputs outputs;
  outputs.segments_json = dir.file("only.json");
  hps::SegmentationJobOptions options;
  options.estimate_normals = true;
  const hps::SegmentationSummary s =
      hps::runSegmentationJob(cloud, twoThreads(), outputs, options);
  EXPECT_FALSE(s.normals_from_file);
  EXPECT_EQ(s.written, std::vector<std::string>{ outputs.segments_json });
  EXPECT_EQ(hps::readSegmentsJson(outputs.segments_json).input.normals, "estimated");
}

TEST(SegmentationJob, TooFewPointsIsAnInputError)
{
  hps_test::TempDir dir;
  const hps::LoadedCloud cloud = loadedBox(dir, 15); // fewer than k_normals + 1
  hps::SegmentationOutputs outputs;
  outputs.labelled_cloud = dir.file("x.pcd");
  hps::SegmentationJobOptions options;
  options.input_path = "tiny.pcd";
  try {
    hps::runSegmentationJob(cloud, twoThreads(), outputs, options);
    ADD_FAILURE();
  } catch (const SegmentationJobError& e) {
    EXPECT_EQ(e.stage(), JobStage::Input);
    EXPECT_NE(std::string(e.what()).find("tiny.pcd: only 15 points"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(outputs.labelled_cloud));
  EXPECT_EQ(hps::minimumValidPoints(twoThreads()), 21u);
  EXPECT_THROW(hps::checkEnoughPoints(cloud, twoThreads(), "tiny.pcd"), hps::FileError);
}

TEST(SegmentationJob, AFailedOutputTakesTheOthersWithIt)
{
  hps_test::TempDir dir;
  const hps::LoadedCloud cloud = loadedBox(dir, 1500);
  hps::SegmentationOutputs outputs;
  outputs.labelled_cloud = dir.file("ok.labelled.pcd");
  outputs.segments_json = dir.file("missing_dir/x.segments.json");
  try {
    hps::runSegmentationJob(cloud, twoThreads(), outputs);
    ADD_FAILURE();
  } catch (const SegmentationJobError& e) {
    EXPECT_EQ(e.stage(), JobStage::Output);
    EXPECT_NE(std::string(e.what()).find("x.segments.json"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(outputs.labelled_cloud)); // removed again
  EXPECT_EQ(dir.entries(), std::vector<std::string>{ "box.pcd" });
}

TEST(SegmentationJob, TypeSummary)
{
  EXPECT_EQ(hps::typeSummary({}), "none");
  EXPECT_EQ(hps::typeSummary({ { "plane", 3 }, { "cylinder", 1 }, { "unfitted", 2 } }),
            "3 planes, 1 cylinder, 2 unfitted");
  EXPECT_EQ(hps::typeSummary({ { "torus", 2 }, { "sphere", 2 } }), "2 spheres, 2 tori");
  EXPECT_STREQ(hps::toString(JobStage::Segmentation), "segmentation");
}
