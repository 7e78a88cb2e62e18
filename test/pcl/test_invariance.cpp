// Invariance of the segmentation: input scaled by 1000, moved by 100 bounding-box diagonals or
// shuffled segments as the original (the core computes in double, centred on the bounding
// box in units of its diagonal, and breaks every tie by the points' places). What the PCL
// adapter itself adds is checked exactly: it gives the core pipeline's result, and a
// power-of-two scale (exact in float) gives the same labels.
#include <pcl_hierarchical_seg/core/segmentation_metrics.h>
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

class Invariance : public testing::TestWithParam<std::tuple<const char*, double>>
{
};

// In double, as the core computes: scaled by 1000 and moved by 100 bounding-box diagonals,
// a part segments as the original, and shuffled too (every tie-break and sample follows the
// points' places, not their indices). Default parameters.
TEST_P(Invariance, UnchangedByScaleOffsetAndOrder)
{
  hps::generator::GeneratorOptions options;
  options.points = 10000;
  options.noise = std::get<1>(GetParam());
  const auto m = hps::generator::generateModel(std::get<0>(GetParam()), options);
  const std::vector<Eigen::Vector3d>& positions = m.points.positions;
  const std::size_t n = positions.size();
  const hps::SegmentationParameters params;
  const auto labels = [&](const std::vector<Eigen::Vector3d>& p) {
    return hps::runSegmentationPipeline(p, params).segmentation.labels;
  };
  const std::vector<std::uint32_t> reference = labels(positions);

  std::vector<Eigen::Vector3d> scaled(positions), moved(positions);
  const Eigen::Vector3d offset =
      100 * m.bbox_diagonal * Eigen::Vector3d(1, -0.6, 0.8).normalized();
  for (std::size_t i = 0; i < n; ++i) {
    scaled[i] *= 1000;
    moved[i] += offset;
  }
  // Exactly: round-off tipped the choice between two faces for points on a sharp edge in
  // Algorithm 2 (0.83 on stepped_shaft scaled) until a move had to be closer by more than
  // BoundaryRefinementOptions::tie_distance. Refining before the joins is not invariant
  // (0.84) and is off by default for that reason (docs/DECISIONS.md D30). With normals from
  // the primitives, two more: a 31-point fragment's sphere (now too small to give normals)
  // and the Levenberg-Marquardt Jacobian's round-off (now a larger difference step; 0.907
  // on stepped_shaft scaled before either fix, docs/DECISIONS.md D38).
  EXPECT_EQ(labels(scaled), reference) << "scale 1000";
  EXPECT_EQ(labels(moved), reference) << "offset";

  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(7));
  std::vector<Eigen::Vector3d> shuffled(n);
  for (std::size_t i = 0; i < n; ++i)
    shuffled[i] = positions[order[i]];
  const std::vector<std::uint32_t> s = labels(shuffled);
  std::vector<std::uint32_t> back(n);
  for (std::size_t i = 0; i < n; ++i)
    back[order[i]] = s[i];
  // Exactly: the stages run in an order of the positions alone (hps::processingOrder), so
  // every tie-break and sample is the same (with the input's order 0.98-1.0 mIoU).
  EXPECT_EQ(back, reference) << "shuffled";
}

INSTANTIATE_TEST_SUITE_P(Models, Invariance,
                         testing::Values(std::make_tuple("box", 0.0),
                                         std::make_tuple("plate_holes", 0.0),
                                         std::make_tuple("stepped_shaft", 0.0),
                                         std::make_tuple("nozzle", 0.0),
                                         std::make_tuple("plate_holes", 0.002),
                                         // the boundary cuts of noisy clouds at work
                                         std::make_tuple("rounded_box", 0.002),
                                         // the profile splits at work (13 -> 15 segments)
                                         std::make_tuple("v_block", 0.002)),
                         [](const testing::TestParamInfo<Invariance::ParamType>& info) {
                           return std::string(std::get<0>(info.param)) +
                                  (std::get<1>(info.param) > 0 ? "_noisy" : "_clean");
                         });

// Through the class, on float clouds: the order of the points does not matter either.
// (Moving a float cloud 100 diagonals away rounds its coordinates to ~4e-6 of the diagonal,
// which is a different input; the class adds nothing of its own, as the next tests show.)
TEST(InvarianceOfTheAdapter, ShuffledFloatCloudSegmentsAlike)
{
  const auto m = hps_pcl_test::model("l_bracket", 8000);
  const std::size_t n = m.points.positions.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(3));
  std::vector<Eigen::Vector3d> shuffled(n);
  for (std::size_t i = 0; i < n; ++i)
    shuffled[i] = m.points.positions[order[i]];
  const hps::SegmentationParameters params;
  const auto reference = hps_pcl_test::segment(xyzCloud(m.points.positions), params);
  auto clusters = hps_pcl_test::segment(xyzCloud(shuffled), params);
  for (auto& c : clusters) {
    for (auto& i : c.indices)
      i = static_cast<int>(order[static_cast<std::size_t>(i)]);
    std::sort(c.indices.begin(), c.indices.end());
  }
  // The same segments in the same order (hps::processingOrder), not merely alike.
  ASSERT_EQ(clusters.size(), reference.size());
  for (std::size_t s = 0; s < clusters.size(); ++s)
    EXPECT_EQ(clusters[s].indices, reference[s].indices) << "segment " << s;
  EXPECT_EQ(matchedMeanIou(reference, clusters, n), 1.0);
}

/// The class and the core pipeline on the same float cloud: the same labels and segments.
void
expectTheCorePipelinesResult(const std::vector<Eigen::Vector3d>& positions,
                             const hps::SegmentationParameters& params)
{
  const auto cloud = xyzCloud(positions);
  std::vector<Eigen::Vector3d> as_float;
  for (const auto& p : *cloud)
    as_float.emplace_back(p.x, p.y, p.z);
  const hps::PipelineResult core = hps::runSegmentationPipeline(as_float, params);
  pcl::HierarchicalPrimitiveSegmentation<pcl::PointXYZ> seg;
  seg.setInputCloud(cloud);
  seg.setParameters(params);
  std::vector<pcl::PointIndices> clusters;
  seg.extract(clusters);
  EXPECT_EQ(seg.getPointLabels(), core.segmentation.labels);
  EXPECT_EQ(clusters.size(), core.segmentation.segments.size());
}

TEST(InvarianceOfTheAdapter, SameResultAsTheCorePipeline)
{
  // Near the origin and 100 diagonals away: the class adds nothing to the core's result.
  const auto m = hps_pcl_test::model("plate_holes", 6000);
  for (const double distance : { 0.0, 100.0 }) {
    SCOPED_TRACE(std::to_string(distance) + " diagonals away");
    std::vector<Eigen::Vector3d> positions = m.points.positions;
    for (auto& p : positions)
      p += distance * m.bbox_diagonal * Eigen::Vector3d(1, -0.6, 0.8).normalized();
    expectTheCorePipelinesResult(positions, fastParameters());
  }
}

// The same at the default parameters, on a noisy part: the provisional pass runs, and the
// wide normals (checked: the part's noise is over their threshold).
TEST(InvarianceOfTheAdapter, SameResultAsTheCorePipelineAtTheDefaults)
{
  hps::generator::GeneratorOptions options;
  options.points = 15000;
  options.noise = 0.002;
  const auto m = hps::generator::generateModel("plate_holes", options);
  const hps::PipelineResult r = hps::runSegmentationPipeline(m.points.positions, {});
  EXPECT_GT(r.geometry.noise_level, hps::kWideNormalsMinNoise * r.geometry.spacing);
  EXPECT_GT(r.timings.primitive_normals, 0);
  expectTheCorePipelinesResult(m.points.positions, {});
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
