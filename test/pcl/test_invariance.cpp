// Invariance of pcl::HierarchicalPrimitiveSegmentation: float input scaled by 1000 or moved by
// 100 bounding-box diagonals segments as the original (the class computes in double around
// the bounding-box centre in units of its diagonal), and shuffling the points changes little
// (only the tie-breaks of equal costs depend on the order). What the adapter itself adds is
// checked exactly: it gives the core pipeline's result, and a power-of-two scale (exact in
// float) gives the same labels.
#include <pcl_hierarchical_seg/core/segmentation_pipeline.h>
#include <pcl_hierarchical_seg/generator/generator.h>
#include <pcl_hierarchical_seg/hierarchical_primitive_segmentation.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <string>
#include <tuple>

// Defined in test_hierarchical_primitive_segmentation.cpp.
namespace hps_pcl_test {
hps::generator::GeneratedModel
model(const std::string& name, std::size_t points);
pcl::PointCloud<pcl::PointXYZ>::Ptr
xyzCloud(const std::vector<Eigen::Vector3d>& positions);
hps::SegmentationParameters
fastParameters();
std::vector<pcl::PointIndices>
segment(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
        const hps::SegmentationParameters& params);
double
matchedMeanIou(const std::vector<pcl::PointIndices>& reference,
               const std::vector<pcl::PointIndices>& other, std::size_t point_count);
} // namespace hps_pcl_test

namespace {
using hps_pcl_test::fastParameters;
using hps_pcl_test::matchedMeanIou;
using hps_pcl_test::xyzCloud;

/// (model, whether to use the default parameters rather than the fast epsilon cut).
class Invariance : public testing::TestWithParam<std::tuple<const char*, bool>>
{
};

TEST_P(Invariance, UnchangedByScaleOffsetAndNearlyByOrder)
{
  const auto m = hps_pcl_test::model(std::get<0>(GetParam()), 10000);
  const hps::SegmentationParameters params =
      std::get<1>(GetParam()) ? hps::SegmentationParameters() : fastParameters();
  const auto segment = [&params](const std::vector<Eigen::Vector3d>& positions) {
    return hps_pcl_test::segment(xyzCloud(positions), params);
  };
  const std::vector<Eigen::Vector3d>& positions = m.points.positions;
  const std::size_t n = positions.size();
  const auto reference = segment(positions);
  ASSERT_FALSE(reference.empty());
  // InvarianceOfTheAdapter below shows that the class gives the core pipeline's result on the
  // same float points, and the same labels under an exact scale: what remains here is how
  // much the core's result moves with the float round-off of the transformed input
  // (~4e-6 of the diagonal at 100 diagonals away) and with the point order.

  std::vector<Eigen::Vector3d> scaled(positions), moved(positions);
  const Eigen::Vector3d offset =
      100 * m.bbox_diagonal * Eigen::Vector3d(1, -0.6, 0.8).normalized();
  for (std::size_t i = 0; i < n; ++i) {
    scaled[i] *= 1000;
    moved[i] += offset;
  }
  EXPECT_GE(matchedMeanIou(reference, segment(scaled), n), 0.99) << "scale 1000";
  EXPECT_GE(matchedMeanIou(reference, segment(moved), n), 0.99) << "offset";

  // Shuffled: point i of the shuffled cloud is original point order[i].
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(7));
  std::vector<Eigen::Vector3d> shuffled(n);
  for (std::size_t i = 0; i < n; ++i)
    shuffled[i] = positions[order[i]];
  auto clusters = segment(shuffled);
  for (auto& c : clusters)
    for (auto& i : c.indices)
      i = static_cast<int>(order[static_cast<std::size_t>(i)]);
  EXPECT_GE(matchedMeanIou(reference, clusters, n), 0.98) << "shuffled";
}

// The default cut costs tens of seconds per cloud of 10000 points on plate_holes and
// stepped_shaft (when this was written), so only the box runs it here.
INSTANTIATE_TEST_SUITE_P(Models, Invariance,
                         testing::Values(std::make_tuple("box", false),
                                         std::make_tuple("plate_holes", false),
                                         std::make_tuple("stepped_shaft", false),
                                         std::make_tuple("box", true)),
                         [](const testing::TestParamInfo<Invariance::ParamType>& info) {
                           return std::string(std::get<0>(info.param)) +
                                  (std::get<1>(info.param) ? "_defaults" : "_epsilon_cut");
                         });

TEST(InvarianceOfTheAdapter, SameResultAsTheCorePipeline)
{
  // Near the origin and 100 diagonals away: the class adds nothing to the core's result.
  const auto m = hps_pcl_test::model("plate_holes", 6000);
  for (const double distance : { 0.0, 100.0 }) {
    std::vector<Eigen::Vector3d> positions = m.points.positions;
    for (auto& p : positions)
      p += distance * m.bbox_diagonal * Eigen::Vector3d(1, -0.6, 0.8).normalized();
    const auto cloud = xyzCloud(positions);
    std::vector<Eigen::Vector3d> as_float;
    for (const auto& p : *cloud)
      as_float.emplace_back(p.x, p.y, p.z);
    const hps::PipelineResult core = hps::runSegmentationPipeline(as_float, fastParameters());
    pcl::HierarchicalPrimitiveSegmentation<pcl::PointXYZ> seg;
    seg.setInputCloud(cloud);
    seg.setParameters(fastParameters());
    std::vector<pcl::PointIndices> clusters;
    seg.extract(clusters);
    EXPECT_EQ(seg.getPointLabels(), core.segmentation.labels) << distance << " diagonals away";
    EXPECT_EQ(clusters.size(), core.segmentation.segments.size());
  }
}

TEST(InvarianceOfTheAdapter, PowerOfTwoScaleGivesTheSameLabels)
{
  const auto m = hps_pcl_test::model("stepped_shaft", 4000);
  std::vector<Eigen::Vector3d> scaled(m.points.positions);
  for (auto& p : scaled)
    p *= 1024; // exact in float and in double: the framed points are bit for bit the same
  const auto a = hps_pcl_test::segment(xyzCloud(m.points.positions), fastParameters());
  const auto b = hps_pcl_test::segment(xyzCloud(scaled), fastParameters());
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t s = 0; s < a.size(); ++s)
    EXPECT_EQ(a[s].indices, b[s].indices);
}

} // namespace
