// Normals from a provisional segmentation's primitives (primitive_normals.h): which points
// take the primitive's normal, with which sign, and what a pass buys on a generated part.
#include <pcl_hierarchical_seg/core/primitive_normals.h>
#include <pcl_hierarchical_seg/core/segmentation_metrics.h>
#include <pcl_hierarchical_seg/core/segmentation_pipeline.h>
#include <pcl_hierarchical_seg/core/spatial_order.h>
#include <pcl_hierarchical_seg/generator/generator.h>

#include <gtest/gtest.h>

#include <cmath>
#include <core/primitive_sampling.h>
#include <cstdio>
#include <random>

namespace {

/// Mean unoriented angle (degrees) between estimated and true normals.
double
meanAngleDeg(const std::vector<Eigen::Vector3d>& estimated,
             const std::vector<Eigen::Vector3d>& truth)
{
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < truth.size(); ++i)
    if (truth[i].allFinite()) {
      sum += std::acos(std::min(1.0, std::abs(estimated[i].normalized().dot(truth[i])))) * 180 /
             hps_test::kPi;
      ++n;
    }
  return sum / static_cast<double>(n);
}

TEST(PrimitiveNormals, OnSurfacePointsTakeThePrimitivesNormalWithTheirOwnSign)
{
  std::mt19937_64 rng(3);
  const hps_test::Pose pose = hps_test::randomPose(rng, 2.0);
  const hps_test::Sample s = hps_test::sampleCylinder(pose, 0.7, 2.0, 3.0, 300, rng);
  std::vector<Eigen::Vector3d> positions = s.data.positions;
  const std::vector<Eigen::Vector3d> truth = s.data.normals;
  // Estimated normals: tilted by noise, every third one flipped (orientation is not the
  // adoption's business); the last 10 points pushed 0.05 off the surface.
  std::normal_distribution<double> g(0, 0.1);
  std::vector<Eigen::Vector3d> normals(truth.size());
  for (std::size_t i = 0; i < truth.size(); ++i) {
    normals[i] = (truth[i] + Eigen::Vector3d(g(rng), g(rng), g(rng))).normalized();
    if (i % 3 == 0)
      normals[i] = -normals[i];
  }
  for (std::size_t i = 290; i < 300; ++i)
    positions[i] += 0.05 * truth[i];
  const std::vector<Eigen::Vector3d> before = normals;

  hps::Cylinder cylinder;
  cylinder.axis_point = pose.apply(Eigen::Vector3d::Zero());
  cylinder.axis_dir = pose.rotate(Eigen::Vector3d::UnitZ());
  cylinder.radius = 0.7;
  hps::Segmentation seg;
  seg.labels.assign(positions.size(), 0);
  hps::Segment one;
  for (hps::PointIndex i = 0; i < 300; ++i)
    one.points.push_back(i);
  one.fit.primitive = cylinder;
  one.fit.status = hps::FitStatus::Ok;
  seg.segments.push_back(one);

  EXPECT_EQ(hps::adoptPrimitiveNormals(seg, positions, normals, 0.01, 100), 290u);
  for (std::size_t i = 0; i < 290; ++i) {
    EXPECT_NEAR(std::abs(normals[i].dot(truth[i])), 1.0, 1e-12) << "point " << i;
    EXPECT_GT(normals[i].dot(before[i]), 0) << "point " << i << " changed sign";
  }
  for (std::size_t i = 290; i < 300; ++i)
    EXPECT_EQ(normals[i], before[i]) << "point " << i << " is 0.05 off the surface";

  // Too small a segment, or none fitted: nothing changes.
  normals = before;
  EXPECT_EQ(hps::adoptPrimitiveNormals(seg, positions, normals, 0.01, 301), 0u);
  EXPECT_EQ(normals, before);
  seg.segments[0].fit = hps::PrimitiveFit{};
  EXPECT_EQ(hps::adoptPrimitiveNormals(seg, positions, normals, 0.01, 1), 0u);
  EXPECT_EQ(normals, before);

  normals.pop_back();
  EXPECT_THROW(hps::adoptPrimitiveNormals(seg, positions, normals, 0.01, 1),
               std::invalid_argument);
}

// On a clean part the pass brings the estimated normals closer to the exact ones, and the
// segmentation closer to the truth: capsule_pin, whose narrow groove blurs the PCA normals,
// measured 0.837 mIoU without the pass and 0.906 with it at 30,000 points.
TEST(PrimitiveNormals, APassImprovesNormalsAndSegmentsOfAGeneratedPart)
{
  hps::generator::GeneratorOptions options;
  options.points = 30000;
  const auto m = hps::generator::generateModel("capsule_pin", options);
  hps::SegmentationParameters without, with;
  without.primitive_normal_passes = 0;
  with.primitive_normal_passes = 1;
  const hps::PipelineResult a = hps::runSegmentationPipeline(m.points.positions, without);
  const hps::PipelineResult b = hps::runSegmentationPipeline(m.points.positions, with);
  const double angle_a = meanAngleDeg(a.geometry.data.normals,
                                      hps::gatherInOrder(m.points.normals, a.input_index));
  const double angle_b = meanAngleDeg(b.geometry.data.normals,
                                      hps::gatherInOrder(m.points.normals, b.input_index));
  const double miou_a = hps::labellingAgreement(m.labels, a.segmentation.labels);
  const double miou_b = hps::labellingAgreement(m.labels, b.segmentation.labels);
  std::printf("[capsule_pin] mean normal error %.3f -> %.3f degrees, mIoU %.3f -> %.3f, "
              "primitive normals %.2f s\n",
              angle_a, angle_b, miou_a, miou_b, b.timings.primitive_normals);
  EXPECT_LT(angle_b, 0.5 * angle_a);
  EXPECT_GT(miou_b, miou_a + 0.03);
  EXPECT_GE(miou_b, 0.90);
  EXPECT_GT(b.timings.primitive_normals, 0.0);
  EXPECT_EQ(a.timings.primitive_normals, 0.0);
}

// Given normals are used as they are: no pass runs.
TEST(PrimitiveNormals, GivenNormalsAreKept)
{
  hps::generator::GeneratorOptions options;
  options.points = 4000;
  const auto m = hps::generator::generateModel("box", options);
  hps::SegmentationParameters params;
  params.primitive_normal_passes = 1;
  const hps::PipelineResult r =
      hps::runSegmentationPipeline(m.points.positions, params, &m.points.normals);
  EXPECT_EQ(r.timings.primitive_normals, 0.0);
  ASSERT_EQ(r.input_index.size(), m.points.normals.size());
  for (std::size_t p = 0; p < r.input_index.size(); ++p)
    ASSERT_NEAR((r.geometry.data.normals[p] - m.points.normals[r.input_index[p]]).norm(), 0.0,
                1e-12);
}

TEST(PrimitiveNormals, PassCountIsValidated)
{
  hps::SegmentationParameters p;
  p.primitive_normal_passes = -1;
  EXPECT_THROW(hps::validateParameters(p), std::invalid_argument);
  p.primitive_normal_passes = hps::kMaxPrimitiveNormalPasses + 1;
  EXPECT_THROW(hps::validateParameters(p), std::invalid_argument);
  p.primitive_normal_passes = hps::kMaxPrimitiveNormalPasses;
  EXPECT_NO_THROW(hps::validateParameters(p));
}

} // namespace
