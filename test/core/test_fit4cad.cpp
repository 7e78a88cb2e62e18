// The whole pipeline on small Fit4CAD training clouds (real labelled CAD data, no normals):
// it runs at default parameters, labels every point, and scores above measured floors.
// Skips without the shared data.
#include <pcl_hierarchical_seg/core/dataset_readers.h>

#include <gtest/gtest.h>

#include "test_support.h"

namespace {

struct Floor
{
  const char* cloud;
  double mean_iou;      ///< floor on the Hungarian-matched mIoU
  double type_accuracy; ///< floor on the per-point type accuracy
};

// Floors a little below the values measured at default parameters with
//   build/bench/hps_eval_fit4cad --clouds PC29,PC106,PC120,PC145
// (docs/REAL_DATA.md records the commit). Measured mIoU / type accuracy:
//   PC29  (a plane, a cylinder, 4 cones; 2500 points)   0.953 / 1.000
//   PC106 (2 planes, 2 cylinders; 2500 points)          0.833 / 1.000
//   PC120 (6 planes; 1500 points)                       0.967 / 1.000
//   PC145 (one torus; 1500 points)                      1.000 / 1.000
// PC106 was 0.896 until the refinement's tie rule (a point on an edge goes to the lower
// label, boundary_refinement.h), 0.717 with it, 0.853 once the normals came from the
// primitives (primitive_normals.h). Small clouds swing like this with any change of the
// order of merges or moves (docs/SEGMENTATION.md, "Stability").
const Floor kFloors[] = {
  { "PC29", 0.91, 0.95 },
  { "PC106", 0.82, 0.95 },
  { "PC120", 0.93, 0.95 },
  { "PC145", 0.95, 0.95 },
};

} // namespace

TEST(Fit4Cad, PipelineOnSmallTrainingClouds)
{
  HPS_REQUIRE_DATA(dir, "fit4cad_train");
  const hps::SegmentationParameters params;
  for (const Floor& floor : kFloors) {
    SCOPED_TRACE(floor.cloud);
    const hps::Fit4CadCloud cloud = hps::readFit4Cad(dir.string(), floor.cloud);
    const hps::PipelineResult r = hps::runSegmentationPipeline(cloud.points, params);
    const hps::Segmentation& seg = r.segmentation;
    ASSERT_EQ(seg.labels.size(), cloud.points.size());
    std::vector<hps::PrimitiveType> types;
    std::size_t covered = 0;
    for (const hps::Segment& s : seg.segments) {
      EXPECT_TRUE(s.fit.ok()) << s.points.size() << " points without a primitive";
      types.push_back(s.fit.ok() ? s.fit.type() : hps::PrimitiveType::Plane);
      covered += s.points.size();
    }
    EXPECT_EQ(covered, cloud.points.size());
    for (std::uint32_t label : seg.labels)
      ASSERT_LT(label, seg.segments.size()) << "a point without a segment";
    const hps::SegmentationScore score = hps::scoreSegmentation(
        cloud.groundTruth(), hps::segmentsFromLabels(seg.labels, types), cloud.points.size());
    std::printf("  %-6s %zu points, %zu true primitives, %zu segments: mIoU %.3f, type "
                "accuracy %.3f, %.2f s\n",
                floor.cloud, cloud.points.size(), cloud.primitives.size(), seg.segments.size(),
                score.mean_iou, score.type_accuracy, r.timings.total());
    EXPECT_GE(score.mean_iou, floor.mean_iou);
    EXPECT_GE(score.type_accuracy, floor.type_accuracy);
  }
}
