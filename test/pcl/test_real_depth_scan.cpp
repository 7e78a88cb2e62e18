// Real scans without labels. The shared real/curvsurf_sample.xyz (simple solids against a wall,
// with one seed point each on the sphere, cylinder, cone and torus) segmented with the
// depth-camera preset, config/depth_camera.yaml: each seeded solid must come out as a segment
// of its type, and the sphere with about its known radius. PCL's stereo mug scene at the
// defaults: its table one plane.
#include <pcl_hierarchical_seg/core/segmentation_pipeline.h>
#include <pcl_hierarchical_seg/hierarchical_primitive_segmentation.h>
#include <pcl_hierarchical_seg/io/config.h>

#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "test_support.h"

namespace {

std::vector<Eigen::Vector3d>
readXyz(const std::filesystem::path& path)
{
  std::ifstream in(path);
  std::vector<Eigen::Vector3d> points;
  double x, y, z;
  while (in >> x >> y >> z)
    points.emplace_back(x, y, z);
  return points;
}

struct Seed
{
  const char* solid;
  std::size_t point; ///< 0-based line of the file (the data's README)
  hps::PrimitiveType type;
};

const Seed kSeeds[] = {
  { "sphere", 7811, hps::PrimitiveType::Sphere },
  { "cylinder", 3437, hps::PrimitiveType::Cylinder },
  { "cone", 6637, hps::PrimitiveType::Cone },
  { "torus", 7384, hps::PrimitiveType::Torus },
};

const hps::Segment&
segmentOf(const hps::Segmentation& seg, std::size_t point)
{
  return seg.segments.at(seg.labels.at(point));
}

} // namespace

TEST(RealDepthScan, TheDepthCameraPresetFindsEachSeededSolid)
{
  HPS_REQUIRE_DATA(dir, "real");
  const std::vector<Eigen::Vector3d> points = readXyz(dir / "curvsurf_sample.xyz");
  ASSERT_EQ(points.size(), 9664u);
  const hps::SegmentationParameters preset =
      hps::readConfigFile(std::string(HPS_SOURCE_DIR) + "/config/depth_camera.yaml");
  EXPECT_GT(preset.noise_level, 0.0);
  const hps::PipelineResult r = hps::runSegmentationPipeline(points, preset);
  ASSERT_EQ(r.segmentation.labels.size(), points.size());
  std::printf("[curvsurf_sample, depth preset] %zu segments (measured noise %.2e of the "
              "diagonal, preset %.2e)\n",
              r.segmentation.segments.size(), r.geometry.noise_level, preset.noise_level);
  for (const Seed& s : kSeeds) {
    SCOPED_TRACE(s.solid);
    const hps::Segment& segment = segmentOf(r.segmentation, s.point);
    ASSERT_TRUE(segment.fit.ok());
    std::printf("  %-8s seed: a %s of %zu points\n", s.solid,
                hps::toString(hps::typeOf(segment.fit.primitive)), segment.points.size());
    EXPECT_EQ(hps::typeOf(segment.fit.primitive), s.type);
    EXPECT_GE(segment.points.size(), 150u); // not a fragment
  }
  // The data's README: radius about 0.079 m.
  const hps::Primitive& fitted = segmentOf(r.segmentation, kSeeds[0].point).fit.primitive;
  ASSERT_EQ(hps::typeOf(fitted), hps::PrimitiveType::Sphere);
  EXPECT_NEAR(std::get<hps::Sphere>(fitted).radius, 0.079, 0.008);
  // The measured noise is far below the preset's: why the preset exists (with it the scan
  // falls into 83 segments, and the cone and the torus come out as a cylinder and a cone).
  EXPECT_LT(r.geometry.noise_level, 0.5 * preset.noise_level);
  EXPECT_LE(r.segmentation.segments.size(), 25u); // 18 measured, against 83
}

// PCL's stereo scene (real/table_scene_mug_stereo_textured.pcd: 307,200 points, 209,280
// valid, a table, a mug and clutter) at the default parameters: whatever else it does with
// the clutter, the table must come out as one plane, the largest segment. (With the smaller
// provisional subsample of clean clouds applied to it, it came out as a cylinder of 115,380
// points: DECISIONS D45.) About 35 s.
TEST(RealDepthScan, TheStereoScenesTableIsOnePlane)
{
  HPS_REQUIRE_DATA(dir, "real");
  const pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  ASSERT_EQ(
      pcl::io::loadPCDFile((dir / "table_scene_mug_stereo_textured.pcd").string(), *cloud), 0);
  ASSERT_EQ(cloud->size(), 307200u);
  pcl::HierarchicalPrimitiveSegmentation<pcl::PointXYZ> seg; // as hps_segment runs it
  seg.setInputCloud(cloud);
  std::vector<pcl::PointIndices> clusters;
  seg.extract(clusters);
  ASSERT_EQ(seg.getTreePointIndices().size(), 209280u); // the valid points
  ASSERT_FALSE(clusters.empty());
  const pcl::SegmentPrimitive& table = seg.getSegmentPrimitives().front();
  std::printf("[mug scene] %zu segments; the largest a %s of %zu points\n", clusters.size(),
              table.fitted ? hps::toString(table.type) : "-", clusters.front().indices.size());
  ASSERT_TRUE(table.fitted);
  EXPECT_EQ(table.type, hps::PrimitiveType::Plane);
  EXPECT_GE(clusters.front().indices.size(), 110000u);
}
