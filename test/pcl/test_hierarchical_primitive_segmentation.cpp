// Tests of pcl::HierarchicalPrimitiveSegmentation: the contract of the PCL face (coverage,
// indices into the input, NaN handling, units of the coefficients, caching, misuse), not the
// segmentation quality (docs/SEGMENTATION.md and the core's ground-truth tests measure that).
#include <pcl_hierarchical_seg/core/segmentation_metrics.h>
#include <pcl_hierarchical_seg/generator/generator.h>
#include <pcl_hierarchical_seg/hierarchical_primitive_segmentation.h>
#include <pcl_hierarchical_seg/primitive_coefficients.h>

#include <pcl/search/kdtree.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

// Helpers shared with test_invariance.cpp and test_primitive_segment_filter.cpp (declared
// there): the test suites are one executable.
namespace hps_pcl_test {

hps::generator::GeneratedModel
model(const std::string& name, std::size_t points)
{
  hps::generator::GeneratorOptions options;
  options.points = points;
  return hps::generator::generateModel(name, options);
}

pcl::PointCloud<pcl::PointXYZ>::Ptr
xyzCloud(const std::vector<Eigen::Vector3d>& positions)
{
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (const Eigen::Vector3d& p : positions)
    cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                   static_cast<float>(p.z())));
  return cloud;
}

hps::SegmentationParameters
fastParameters()
{
  // The cut is not what these tests are about, and the default inlier-test cut costs 10-30 s
  // per cloud of a few thousand points (when this was written); the epsilon cut costs nothing.
  hps::SegmentationParameters params;
  params.cut = hps::CutMethod::SkipViolatingMerges;
  return params;
}

std::vector<pcl::PointIndices>
segment(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
        const hps::SegmentationParameters& params)
{
  pcl::HierarchicalPrimitiveSegmentation<pcl::PointXYZ> seg;
  seg.setInputCloud(cloud);
  seg.setParameters(params);
  std::vector<pcl::PointIndices> clusters;
  seg.extract(clusters);
  return clusters;
}

double
matchedMeanIou(const std::vector<pcl::PointIndices>& reference,
               const std::vector<pcl::PointIndices>& other, std::size_t point_count)
{
  const auto segmentsOf = [](const std::vector<pcl::PointIndices>& clusters) {
    std::vector<hps::LabelledSegment> out(clusters.size());
    for (std::size_t s = 0; s < clusters.size(); ++s)
      for (const auto i : clusters[s].indices)
        out[s].points.push_back(static_cast<hps::PointIndex>(i));
    return out;
  };
  return hps::scoreSegmentation(segmentsOf(reference), segmentsOf(other), point_count).mean_iou;
}

} // namespace hps_pcl_test

namespace {
using hps_pcl_test::fastParameters;
using hps_pcl_test::model;
using Seg = pcl::HierarchicalPrimitiveSegmentation<pcl::PointXYZ>;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
const std::string kExtractError = "[pcl::HierarchicalPrimitiveSegmentation::extract]";

template <typename PointT>
typename pcl::PointCloud<PointT>::Ptr
cloudOf(const hps::generator::GeneratedModel& m)
{
  typename pcl::PointCloud<PointT>::Ptr cloud(new pcl::PointCloud<PointT>);
  for (const Eigen::Vector3d& p : m.points.positions) {
    PointT q;
    q.x = static_cast<float>(p.x());
    q.y = static_cast<float>(p.y());
    q.z = static_cast<float>(p.z());
    cloud->push_back(q);
  }
  return cloud;
}

pcl::PointCloud<pcl::Normal>::Ptr
normalsOf(const hps::generator::GeneratedModel& m)
{
  pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
  for (const Eigen::Vector3d& n : m.points.normals)
    normals->push_back(pcl::Normal(static_cast<float>(n.x()), static_cast<float>(n.y()),
                                   static_cast<float>(n.z())));
  return normals;
}

/// Every index of `expected` (ascending) in exactly one cluster, nothing else; each cluster
/// ascending and non-empty.
void
expectPartition(const std::vector<pcl::PointIndices>& clusters, const pcl::Indices& expected)
{
  pcl::Indices all;
  for (const auto& c : clusters) {
    ASSERT_FALSE(c.indices.empty());
    EXPECT_TRUE(std::is_sorted(c.indices.begin(), c.indices.end()));
    all.insert(all.end(), c.indices.begin(), c.indices.end());
  }
  std::sort(all.begin(), all.end());
  EXPECT_EQ(all, expected);
  for (std::size_t s = 1; s < clusters.size(); ++s)
    EXPECT_GE(clusters[s - 1].indices.size(), clusters[s].indices.size()) << "largest first";
}

/// The clusters' index lists (pcl::PointIndices has no operator==).
std::vector<pcl::Indices>
lists(const std::vector<pcl::PointIndices>& clusters)
{
  std::vector<pcl::Indices> out;
  for (const auto& c : clusters)
    out.push_back(c.indices);
  return out;
}

pcl::Indices
iota(std::size_t n)
{
  pcl::Indices all(n);
  for (std::size_t i = 0; i < n; ++i)
    all[i] = static_cast<int>(i);
  return all;
}

/// extract() on `seg`, expecting the misuse path: an error naming the class, no output.
template <typename SegT>
void
expectRefused(SegT& seg, const std::string& message_part = "")
{
  std::vector<pcl::PointIndices> clusters(3);
  testing::internal::CaptureStderr();
  seg.extract(clusters);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find(kExtractError), std::string::npos) << err;
  EXPECT_NE(err.find(message_part), std::string::npos) << err;
  EXPECT_TRUE(clusters.empty());
  EXPECT_TRUE(seg.getSegmentPrimitives().empty());
  EXPECT_TRUE(seg.getPointLabels().empty());
  EXPECT_EQ(seg.getColoredCloud(), nullptr);
  EXPECT_EQ(seg.getLabelledCloud(), nullptr);
}

template <typename PointT>
class HierarchicalPrimitiveSegmentationTyped : public testing::Test
{
};
using PointTypes = testing::Types<pcl::PointXYZ, pcl::PointXYZRGB, pcl::PointXYZI,
                                  pcl::PointNormal, pcl::PointXYZRGBNormal>;
TYPED_TEST_SUITE(HierarchicalPrimitiveSegmentationTyped, PointTypes);

} // namespace

TYPED_TEST(HierarchicalPrimitiveSegmentationTyped, CoversEveryPointOnceWithInputIndices)
{
  const auto m = model("box", 3000);
  const auto cloud = cloudOf<TypeParam>(m);
  pcl::HierarchicalPrimitiveSegmentation<TypeParam> seg;
  seg.setInputCloud(cloud);
  seg.setParameters(fastParameters());
  std::vector<pcl::PointIndices> clusters;
  seg.extract(clusters);
  expectPartition(clusters, iota(cloud->size()));
  EXPECT_GE(clusters.size(), 4u);
  EXPECT_LE(clusters.size(), 12u);
  ASSERT_EQ(seg.getSegmentPrimitives().size(), clusters.size());
  for (std::size_t s = 0; s < clusters.size(); ++s)
    EXPECT_EQ(seg.getSegmentPrimitives()[s].size, clusters[s].indices.size());

  const auto labelled = seg.getLabelledCloud();
  ASSERT_NE(labelled, nullptr);
  ASSERT_EQ(labelled->size(), cloud->size());
  for (std::size_t s = 0; s < clusters.size(); ++s)
    for (const auto i : clusters[s].indices) {
      EXPECT_EQ((*labelled)[i].label, s);
      EXPECT_EQ((*labelled)[i].x, (*cloud)[i].x);
    }
  // Every valid point is a tree point once, in a spatial order; the inverse map agrees.
  pcl::Indices tree_points = seg.getTreePointIndices();
  for (std::size_t p = 0; p < tree_points.size(); ++p)
    EXPECT_EQ(seg.getTreePointOfIndex(tree_points[p]), static_cast<std::int64_t>(p));
  std::sort(tree_points.begin(), tree_points.end());
  EXPECT_EQ(tree_points, iota(cloud->size()));
  EXPECT_EQ(seg.getHierarchy().pointCount(), cloud->size());
  EXPECT_EQ(seg.getPointGeometry().data.size(), cloud->size());
  EXPECT_GT(seg.getTimings().knn, 0);
}

TEST(HierarchicalPrimitiveSegmentation, OtherInstantiatedTypesRun)
{
  const auto m = model("box", 1500);
  std::vector<pcl::PointIndices> a, b;
  pcl::HierarchicalPrimitiveSegmentation<pcl::PointXYZRGBA> rgba;
  rgba.setInputCloud(cloudOf<pcl::PointXYZRGBA>(m));
  rgba.setParameters(fastParameters());
  rgba.extract(a);
  pcl::HierarchicalPrimitiveSegmentation<pcl::PointXYZINormal> inormal;
  inormal.setInputCloud(cloudOf<pcl::PointXYZINormal>(m));
  inormal.setParameters(fastParameters());
  inormal.extract(b);
  expectPartition(a, iota(m.points.size()));
  EXPECT_EQ(lists(a), lists(b)) << "the point type does not change the result";
}

TEST(HierarchicalPrimitiveSegmentation, HonoursIndices)
{
  const auto m = model("box", 6000);
  const auto cloud = cloudOf<pcl::PointXYZ>(m);
  // Every third point, given in descending order: the outputs still use input indices.
  pcl::IndicesPtr subset(new pcl::Indices);
  for (int i = static_cast<int>(cloud->size()) - 1; i >= 0; --i)
    if (i % 3 == 1)
      subset->push_back(i);
  Seg seg;
  seg.setInputCloud(cloud);
  seg.setIndices(subset);
  seg.setParameters(fastParameters());
  std::vector<pcl::PointIndices> clusters;
  seg.extract(clusters);
  pcl::Indices expected(subset->rbegin(), subset->rend());
  expectPartition(clusters, expected);
  pcl::Indices tree_points = seg.getTreePointIndices();
  std::sort(tree_points.begin(), tree_points.end());
  EXPECT_EQ(tree_points, expected);
  EXPECT_EQ(seg.getTreePointOfIndex(0), -1) << "not indexed";
  const auto labels = seg.getPointLabels();
  ASSERT_EQ(labels.size(), cloud->size());
  for (std::size_t i = 0; i < labels.size(); ++i)
    EXPECT_EQ(labels[i] == hps::kUnlabelled, i % 3 != 1) << i;

  // The same points as a cloud of their own give the same segments.
  pcl::PointCloud<pcl::PointXYZ>::Ptr sub(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto i : expected)
    sub->push_back((*cloud)[i]);
  const auto own = hps_pcl_test::segment(sub, fastParameters());
  ASSERT_EQ(own.size(), clusters.size());
  for (std::size_t s = 0; s < own.size(); ++s)
    for (std::size_t j = 0; j < own[s].indices.size(); ++j)
      EXPECT_EQ(expected[own[s].indices[j]], clusters[s].indices[j]);
}

TEST(HierarchicalPrimitiveSegmentation, SkipsNaNPointsAndKeepsTheInputOrder)
{
  const auto m = model("plate_holes", 4000);
  const auto clean = cloudOf<pcl::PointXYZ>(m);
  // A NaN (or an infinite coordinate) after every 7th point.
  pcl::PointCloud<pcl::PointXYZ>::Ptr dirty(new pcl::PointCloud<pcl::PointXYZ>);
  std::vector<int> clean_of; // dirty index -> clean index or -1
  for (std::size_t i = 0; i < clean->size(); ++i) {
    dirty->push_back((*clean)[i]);
    clean_of.push_back(static_cast<int>(i));
    if (i % 7 == 3) {
      const float bad = i % 2 ? kNaN : std::numeric_limits<float>::infinity();
      dirty->push_back(pcl::PointXYZ(bad, 1.f, 2.f));
      clean_of.push_back(-1);
    }
  }
  dirty->is_dense = false;
  const auto reference = hps_pcl_test::segment(clean, fastParameters());

  Seg seg;
  seg.setInputCloud(dirty);
  seg.setParameters(fastParameters());
  std::vector<pcl::PointIndices> clusters;
  seg.extract(clusters);
  pcl::Indices valid;
  for (std::size_t i = 0; i < dirty->size(); ++i)
    if (clean_of[i] >= 0)
      valid.push_back(static_cast<int>(i));
  expectPartition(clusters, valid);
  ASSERT_EQ(clusters.size(), reference.size());
  for (std::size_t s = 0; s < clusters.size(); ++s) {
    pcl::Indices mapped;
    for (const auto i : clusters[s].indices)
      mapped.push_back(clean_of[i]);
    EXPECT_EQ(mapped, reference[s].indices) << "segment " << s;
  }
  const auto labelled = seg.getLabelledCloud();
  const auto coloured = seg.getColoredCloud();
  ASSERT_EQ(labelled->size(), dirty->size());
  ASSERT_EQ(coloured->size(), dirty->size());
  for (std::size_t i = 0; i < dirty->size(); ++i) {
    if (clean_of[i] < 0) {
      EXPECT_EQ((*labelled)[i].label, 4294967295u);
      EXPECT_EQ((*coloured)[i].rgba & 0xFFFFFFu, 0u) << "unassigned points are black";
    } else {
      EXPECT_EQ((*labelled)[i].x, (*dirty)[i].x);
      EXPECT_NE((*labelled)[i].label, hps::kUnlabelled);
    }
  }
}

TEST(HierarchicalPrimitiveSegmentation, UsesGivenNormalsAndSkipsBadOnes)
{
  const auto m = model("flange", 5000);
  const auto cloud = cloudOf<pcl::PointXYZ>(m);
  auto normals = normalsOf(m);
  (*normals)[10].normal_x = kNaN;
  (*normals)[20] = pcl::Normal(0, 0, 0);
  Seg seg;
  seg.setInputCloud(cloud);
  seg.setInputNormals(normals);
  seg.setParameters(fastParameters());
  std::vector<pcl::PointIndices> clusters;
  seg.extract(clusters);
  pcl::Indices expected = iota(cloud->size());
  expected.erase(expected.begin() + 20);
  expected.erase(expected.begin() + 10);
  expectPartition(clusters, expected);
  EXPECT_EQ(seg.getPointLabels()[10], hps::kUnlabelled);
  EXPECT_EQ(seg.getPointLabels()[20], hps::kUnlabelled);
  // Used as given: the core's normals are the generator's (normalised float).
  const auto& geometry = seg.getPointGeometry();
  const auto& rows = seg.getTreePointIndices();
  for (std::size_t p = 0; p < rows.size(); p += 97)
    EXPECT_GT(geometry.data.normals[p].dot(m.points.normals[rows[p]]), 1 - 1e-6);
  EXPECT_EQ(seg.getTimings().orientation, 0) << "given normals are not re-oriented";

  normals->resize(10);
  seg.setInputNormals(normals);
  expectRefused(seg, "normals for");
}

TEST(HierarchicalPrimitiveSegmentation, CoefficientsAreInInputUnits)
{
  const auto m = model("single_cylinder", 4000);
  const auto& truth = std::get<hps::Cylinder>(m.patches[0].primitive);
  // Far from the origin, so that a primitive left in the frame would be obvious.
  auto positions = m.points.positions;
  for (auto& p : positions)
    p += Eigen::Vector3d(500, -300, 200);
  const auto cloud = hps_pcl_test::xyzCloud(positions);
  Seg seg;
  seg.setInputCloud(cloud);
  seg.setParameters(fastParameters());
  std::vector<pcl::PointIndices> clusters;
  seg.extract(clusters);
  ASSERT_FALSE(clusters.empty());
  const auto& primitives = seg.getSegmentPrimitives();
  bool found_cylinder = false;
  for (std::size_t s = 0; s < primitives.size(); ++s) {
    const pcl::SegmentPrimitive& sp = primitives[s];
    if (!sp.fitted) {
      EXPECT_TRUE(sp.coefficients.values.empty());
      EXPECT_EQ(sp.type, hps::PrimitiveType::Plane);
      continue;
    }
    // The coefficients describe the input points: their RMS distance is rms * diagonal.
    const auto primitive = hps::fromModelCoefficients(sp.type, sp.coefficients);
    ASSERT_TRUE(primitive.has_value());
    double sq = 0;
    for (const auto i : clusters[s].indices)
      sq += std::pow(hps::distance(*primitive, (*cloud)[i].getVector3fMap().cast<double>()), 2);
    const double rms = std::sqrt(sq / clusters[s].indices.size());
    EXPECT_NEAR(rms, sp.rms * seg.getFrame().scale, 1e-5 * seg.getFrame().scale + 0.02 * rms);
    if (sp.type == hps::PrimitiveType::Cylinder && s == 0) {
      found_cylinder = true;
      EXPECT_NEAR(sp.coefficients.values[6], truth.radius, 0.01 * truth.radius);
      const Eigen::Vector3d axis(sp.coefficients.values[3], sp.coefficients.values[4],
                                 sp.coefficients.values[5]);
      EXPECT_GT(std::abs(axis.dot(truth.axis_dir)), 0.999);
    }
  }
  EXPECT_TRUE(found_cylinder) << "the largest segment of single_cylinder is its cylinder";
  // The frame: the bounding box of the points, in input units.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e30), hi = -lo;
  for (const auto& p : *cloud) {
    lo = lo.cwiseMin(p.getVector3fMap().cast<double>());
    hi = hi.cwiseMax(p.getVector3fMap().cast<double>());
  }
  EXPECT_NEAR(seg.getFrame().scale, (hi - lo).norm(), 1e-9 * (hi - lo).norm());
  EXPECT_LT((seg.getFrame().center - (lo + hi) / 2).norm(), 1e-9 * (hi - lo).norm());
}

TEST(HierarchicalPrimitiveSegmentation, ReCutReusesTheTree)
{
  const auto cloud = cloudOf<pcl::PointXYZ>(model("box", 3000));
  Seg seg;
  seg.setInputCloud(cloud);
  seg.setParameters(fastParameters());
  std::vector<pcl::PointIndices> first, second;
  seg.extract(first);
  EXPECT_EQ(seg.getGeometryComputationCount(), 1u);
  EXPECT_EQ(seg.getTreeBuildCount(), 1u);
  EXPECT_GT(seg.getTimings().clustering, 0);

  seg.setCutMethod(hps::CutMethod::StopAtFirstViolation);
  seg.setEpsilon(0.02);
  seg.extract(second);
  EXPECT_FALSE(second.empty());
  EXPECT_EQ(seg.getGeometryComputationCount(), 1u);
  EXPECT_EQ(seg.getTreeBuildCount(), 1u);
  EXPECT_EQ(seg.getTimings().clustering, 0);
  EXPECT_EQ(seg.getTimings().knn, 0);
  EXPECT_EQ(seg.getTimings().normals, 0);

  const auto five = seg.cutBySegmentCount(5);
  EXPECT_GE(five.size(), 1u);
  EXPECT_LE(five.size(), 5u);
  EXPECT_EQ(seg.getCutMethod(), hps::CutMethod::SegmentCount);
  EXPECT_EQ(seg.getTreeBuildCount(), 1u);

  // Back to the first parameters: the first result again.
  seg.setParameters(fastParameters());
  seg.extract(second);
  EXPECT_EQ(lists(second), lists(first));
  EXPECT_EQ(seg.getTreeBuildCount(), 1u);

  // With normals from a provisional segmentation (the default), the refinement shapes the
  // normals too: everything again. Without them, the refinement only re-cuts.
  ASSERT_EQ(seg.getPrimitiveNormalPasses(), 1);
  // ... but for the refinement margin, which the provisional segmentation does not use.
  seg.setRefinementMargin(0.5);
  EXPECT_EQ(seg.getRefinementMargin(), 0.5);
  seg.extract(second);
  EXPECT_EQ(seg.getGeometryComputationCount(), 1u);
  EXPECT_EQ(seg.getTreeBuildCount(), 1u);
  seg.setRefinementRounds(2);
  seg.extract(second);
  EXPECT_EQ(seg.getGeometryComputationCount(), 2u);
  EXPECT_EQ(seg.getTreeBuildCount(), 2u);
  EXPECT_GT(seg.getTimings().primitive_normals, 0);
  seg.setPrimitiveNormalPasses(0);
  seg.extract(second);
  EXPECT_EQ(seg.getGeometryComputationCount(), 3u);
  EXPECT_EQ(seg.getTreeBuildCount(), 3u);
  EXPECT_EQ(seg.getTimings().primitive_normals, 0);
  seg.setRefinementRounds(3);
  seg.extract(second);
  EXPECT_EQ(seg.getGeometryComputationCount(), 3u);
  EXPECT_EQ(seg.getTreeBuildCount(), 3u);

  // A clustering parameter rebuilds the tree only; a geometry parameter everything.
  seg.setPrimitiveTypes({ hps::PrimitiveType::Plane, hps::PrimitiveType::Cylinder });
  EXPECT_EQ(seg.getPrimitiveTypes(),
            hps::maskOf(hps::PrimitiveType::Plane) | hps::maskOf(hps::PrimitiveType::Cylinder));
  seg.extract(second);
  EXPECT_EQ(seg.getGeometryComputationCount(), 3u);
  EXPECT_EQ(seg.getTreeBuildCount(), 4u);
  seg.setNormalNeighbours(24);
  seg.extract(second);
  EXPECT_EQ(seg.getGeometryComputationCount(), 4u);
  EXPECT_EQ(seg.getTreeBuildCount(), 5u);
  seg.setWideNormalNeighbours(48);
  EXPECT_EQ(seg.getWideNormalNeighbours(), 48u);
  seg.extract(second);
  EXPECT_EQ(seg.getGeometryComputationCount(), 5u);
  EXPECT_EQ(seg.getTreeBuildCount(), 6u);
  seg.setNormalSpreadRatio(0.45);
  EXPECT_EQ(seg.getNormalSpreadRatio(), 0.45);
  seg.extract(second);
  EXPECT_EQ(seg.getGeometryComputationCount(), 6u);
  EXPECT_EQ(seg.getTreeBuildCount(), 7u);
  // So does a new cloud, even the same object.
  seg.setInputCloud(cloud);
  seg.extract(second);
  EXPECT_EQ(seg.getGeometryComputationCount(), 7u);
}

TEST(HierarchicalPrimitiveSegmentation, RefusesBadInputWithoutCrashing)
{
  Seg seg;
  expectRefused(seg, "no input cloud");

  pcl::PointCloud<pcl::PointXYZ>::Ptr empty(new pcl::PointCloud<pcl::PointXYZ>);
  seg.setInputCloud(empty);
  expectRefused(seg, "empty");

  pcl::PointCloud<pcl::PointXYZ>::Ptr three(new pcl::PointCloud<pcl::PointXYZ>);
  three->push_back(pcl::PointXYZ(0, 0, 0));
  three->push_back(pcl::PointXYZ(1, 0, 0));
  three->push_back(pcl::PointXYZ(0, 1, 0));
  seg.setInputCloud(three);
  expectRefused(seg, "at least 10");

  pcl::PointCloud<pcl::PointXYZ>::Ptr nans(new pcl::PointCloud<pcl::PointXYZ>);
  for (int i = 0; i < 100; ++i)
    nans->push_back(pcl::PointXYZ(kNaN, kNaN, kNaN));
  seg.setInputCloud(nans);
  expectRefused(seg, "0 valid");

  // k larger than the cloud: 15 points and the default k_normals = 20.
  const auto small = cloudOf<pcl::PointXYZ>(model("box", 15));
  seg.setInputCloud(small);
  expectRefused(seg, "must be smaller");

  const auto cloud = cloudOf<pcl::PointXYZ>(model("box", 2000));
  seg.setInputCloud(cloud);
  seg.setParameters(fastParameters());
  std::vector<pcl::PointIndices> clusters;
  seg.extract(clusters);
  ASSERT_FALSE(clusters.empty());

  // Bad parameters: reported by the setter, refused by extract() (which clears the result).
  hps::SegmentationParameters bad;
  bad.epsilon = -1;
  testing::internal::CaptureStderr();
  seg.setParameters(bad);
  EXPECT_NE(testing::internal::GetCapturedStderr().find(
                "[pcl::HierarchicalPrimitiveSegmentation::setParameters]"),
            std::string::npos);
  expectRefused(seg, "epsilon");
  seg.setParameters(fastParameters());
  testing::internal::CaptureStderr();
  seg.setNormalNeighbours(2);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("setNormalNeighbours"),
            std::string::npos);
  expectRefused(seg, "k_normals");
  seg.setNormalNeighbours(20);
  testing::internal::CaptureStderr();
  seg.setPrimitiveTypes(hps::PrimitiveMask(0));
  EXPECT_NE(testing::internal::GetCapturedStderr().find("setPrimitiveTypes"),
            std::string::npos);
  expectRefused(seg, "primitives");
  seg.setPrimitiveTypes(hps::kAllPrimitives);
  testing::internal::CaptureStderr();
  seg.setRefinementMargin(-1);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("setRefinementMargin"),
            std::string::npos);
  expectRefused(seg, "refinement_margin");
  seg.setRefinementMargin(1);
  testing::internal::CaptureStderr();
  seg.setBoundarySmoothing(-0.5);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("setBoundarySmoothing"),
            std::string::npos);
  expectRefused(seg, "boundary_smoothing");
  seg.setBoundarySmoothing(0.25);
  EXPECT_EQ(seg.getBoundarySmoothing(), 0.25);
  testing::internal::CaptureStderr();
  seg.setProvisionalPoints(1);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("setProvisionalPoints"),
            std::string::npos);
  expectRefused(seg, "provisional_points");
  seg.setProvisionalPoints(100000);
  EXPECT_EQ(seg.getProvisionalPoints(), 100000u);
  testing::internal::CaptureStderr();
  seg.setProvisionalPointsClean(1);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("setProvisionalPointsClean"),
            std::string::npos);
  expectRefused(seg, "provisional_points_clean");
  seg.setProvisionalPointsClean(30000);
  EXPECT_EQ(seg.getProvisionalPointsClean(), 30000u);
  seg.setCutMethod(hps::CutMethod::SegmentCount);
  expectRefused(seg, "segment_count");
  seg.setCutMethod(hps::CutMethod::InlierTest);
  seg.extract(clusters);
  EXPECT_FALSE(clusters.empty()) << "good parameters again: it works again";

  pcl::IndicesPtr out_of_range(new pcl::Indices{ 0, 1, 5000 });
  seg.setIndices(out_of_range);
  expectRefused(seg, "out of range");
}

TEST(HierarchicalPrimitiveSegmentation, ColoursOnePerSegmentStably)
{
  const auto cloud = cloudOf<pcl::PointXYZ>(model("plate_holes", 3000));
  Seg seg;
  seg.setInputCloud(cloud);
  seg.setParameters(fastParameters());
  std::vector<pcl::PointIndices> clusters;
  seg.extract(clusters);
  const auto coloured = seg.getColoredCloud();
  ASSERT_NE(coloured, nullptr);
  ASSERT_EQ(coloured->size(), cloud->size());
  std::set<std::uint32_t> colours;
  for (const auto& p : *coloured)
    colours.insert(p.rgba & 0xFFFFFFu);
  EXPECT_EQ(colours.size(), std::min<std::size_t>(clusters.size(), 256));
  for (std::size_t s = 0; s < clusters.size(); ++s) {
    const pcl::RGB c = pcl::segmentColour(static_cast<std::uint32_t>(s));
    const auto& p = (*coloured)[clusters[s].indices.front()];
    EXPECT_EQ(p.r, c.r);
    EXPECT_EQ(p.g, c.g);
    EXPECT_EQ(p.b, c.b);
  }
  EXPECT_EQ(pcl::segmentColour(hps::kUnlabelled).rgba & 0xFFFFFFu, 0u);
}

TEST(HierarchicalPrimitiveSegmentation, DefaultsAreDeterministicWhateverTheThreadsAndSearch)
{
  // The default parameters (the inlier-test cut, which runs in parallel).
  const auto cloud = cloudOf<pcl::PointXYZ>(model("box", 3000));
  Seg a, b;
  a.setInputCloud(cloud);
  a.setNumberOfThreads(1);
  b.setInputCloud(cloud);
  b.setNumberOfThreads(2);
  // A search bound to another cloud: extract() binds it to the input.
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(cloudOf<pcl::PointXYZ>(model("box", 100)));
  b.setSearchMethod(tree);
  EXPECT_EQ(b.getSearchMethod(), tree);
  std::vector<pcl::PointIndices> ca, cb;
  a.extract(ca);
  b.extract(cb);
  EXPECT_EQ(tree->getInputCloud(), cloud);
  expectPartition(ca, iota(cloud->size()));
  EXPECT_GE(ca.size(), 4u) << "a box";
  EXPECT_LE(ca.size(), 12u);
  EXPECT_EQ(a.getPointLabels(), b.getPointLabels());
  EXPECT_EQ(lists(ca), lists(cb));
  ASSERT_EQ(a.getSegmentPrimitives().size(), b.getSegmentPrimitives().size());
  for (std::size_t s = 0; s < ca.size(); ++s)
    EXPECT_EQ(a.getSegmentPrimitives()[s].coefficients.values,
              b.getSegmentPrimitives()[s].coefficients.values);
  a.extract(cb);
  EXPECT_EQ(lists(ca), lists(cb)) << "a second run on the same object";
}

TEST(HierarchicalPrimitiveSegmentation, HierarchyQueriesMapToInputIndices)
{
  const auto m = model("stepped_shaft", 4000);
  auto cloud = cloudOf<pcl::PointXYZ>(m);
  (*cloud)[5].x = kNaN;
  Seg seg;
  seg.setParameters(fastParameters());
  pcl::Indices selection;
  testing::internal::CaptureStderr();
  EXPECT_FALSE(seg.refineSelection(0, selection)) << "no result yet";
  EXPECT_NE(testing::internal::GetCapturedStderr().find("refineSelection"), std::string::npos);
  seg.setInputCloud(cloud);
  std::vector<pcl::PointIndices> clusters;
  seg.extract(clusters);
  const hps::ClusterTree& tree = seg.getHierarchy();
  ASSERT_EQ(tree.pointCount(), cloud->size() - 1);

  pcl::Indices all;
  ASSERT_TRUE(seg.segmentAtNode(tree.root(), all));
  pcl::Indices expected = iota(cloud->size());
  expected.erase(expected.begin() + 5);
  EXPECT_EQ(all, expected);
  EXPECT_EQ(seg.getLeafOfPoint(5), hps::kNoNode);
  EXPECT_FALSE(seg.segmentAtNode(static_cast<hps::NodeId>(tree.nodeCount()), all));

  // Walking up from a point's leaf: every node on the way holds the point.
  const pcl::index_t picked = clusters[0].indices[clusters[0].indices.size() / 2];
  const hps::NodeId leaf = seg.getLeafOfPoint(picked);
  ASSERT_NE(leaf, hps::kNoNode);
  const auto path = tree.pathToRoot(leaf);
  EXPECT_EQ(path.back(), tree.root());
  for (std::size_t step = 0; step < path.size(); step += 5) {
    pcl::Indices region;
    ASSERT_TRUE(seg.segmentAtNode(path[step], region));
    EXPECT_TRUE(std::binary_search(region.begin(), region.end(), picked));
  }

  pcl::PointIndices from_point;
  seg.getSegmentFromPoint(picked, from_point);
  EXPECT_EQ(from_point.indices, clusters[0].indices);
  seg.getSegmentFromPoint(5, from_point);
  EXPECT_TRUE(from_point.indices.empty());

  // The local Algorithm 2 on a node of the tree: a region of valid input points, ascending.
  // The node: the largest on the path inside the point's segment (where the viewer starts),
  // a region one primitive explains, whose boundary the refinement moves.
  pcl::Indices segment = clusters[0].indices;
  std::sort(segment.begin(), segment.end());
  hps::NodeId node = leaf;
  for (const hps::NodeId n : path) {
    pcl::Indices region;
    ASSERT_TRUE(seg.segmentAtNode(n, region));
    if (!std::includes(segment.begin(), segment.end(), region.begin(), region.end()))
      break;
    node = n;
  }
  ASSERT_GT(tree.size(node), 16u) << "the point's segment holds a node of some size";
  ASSERT_TRUE(seg.refineSelection(node, selection));
  EXPECT_FALSE(selection.empty());
  EXPECT_TRUE(std::is_sorted(selection.begin(), selection.end()));
  EXPECT_TRUE(
      std::includes(expected.begin(), expected.end(), selection.begin(), selection.end()));
  pcl::Indices raw;
  seg.segmentAtNode(node, raw);
  pcl::Indices common;
  std::set_intersection(raw.begin(), raw.end(), selection.begin(), selection.end(),
                        std::back_inserter(common));
  // A small node's closed-form fit is poorer than its larger neighbours' (here 82 points of
  // a cylinder, 35 kept at 4000 points): the refinement may give a good part away, never
  // all of it (hps_viewer shows such a node unrefined, docs/VIEWER.md).
  EXPECT_GT(common.size(), raw.size() / 3) << "refinement moves boundaries, not the region";
  const auto labels_before = seg.getPointLabels();
  ASSERT_TRUE(seg.refineSelection(tree.root(), selection));
  EXPECT_EQ(selection, expected);
  EXPECT_EQ(seg.getPointLabels(), labels_before) << "the segmentation is not changed";
  testing::internal::CaptureStderr();
  EXPECT_FALSE(seg.refineSelection(static_cast<hps::NodeId>(tree.nodeCount()), selection));
  EXPECT_NE(testing::internal::GetCapturedStderr().find("does not exist"), std::string::npos);
}

TEST(HierarchicalPrimitiveSegmentation, ReportsProgress)
{
  const auto cloud = cloudOf<pcl::PointXYZ>(model("box", 2000));
  Seg seg;
  seg.setInputCloud(cloud);
  seg.setParameters(fastParameters());
  std::vector<std::pair<std::string, double>> reports;
  seg.setProgressCallback([&](const std::string& stage, double fraction) {
    reports.emplace_back(stage, fraction);
  });
  std::vector<pcl::PointIndices> clusters;
  seg.extract(clusters);
  ASSERT_FALSE(reports.empty());
  std::set<std::string> stages;
  for (const auto& [stage, fraction] : reports) {
    stages.insert(stage);
    EXPECT_GE(fraction, 0);
    EXPECT_LE(fraction, 1);
  }
  EXPECT_EQ(stages, (std::set<std::string>{ "knn", "geometry", "primitive_normals",
                                            "clustering", "segmentation" }));
  EXPECT_EQ(reports.back(), std::make_pair(std::string("segmentation"), 1.0));
  reports.clear();
  seg.setEpsilon(0.02);
  seg.extract(clusters);
  EXPECT_EQ(reports.front().first, "segmentation") << "a re-cut reports the cut only";
}

// A geometry computed again (after a geometry parameter changed and changed back) gives the
// first result: the framed points, kept only inside the geometry, are taken back intact.
TEST(HierarchicalPrimitiveSegmentation, RecomputedGeometryGivesTheFirstResult)
{
  const auto cloud = cloudOf<pcl::PointXYZ>(model("plate_holes", 4000));
  Seg seg;
  seg.setInputCloud(cloud);
  seg.setParameters(fastParameters());
  std::vector<pcl::PointIndices> first, other, again;
  seg.extract(first);
  const std::size_t k = seg.getNormalNeighbours();
  seg.setNormalNeighbours(k + 6);
  seg.extract(other);
  seg.setNormalNeighbours(k);
  seg.extract(again);
  EXPECT_EQ(seg.getGeometryComputationCount(), 3u);
  ASSERT_FALSE(first.empty());
  ASSERT_EQ(again.size(), first.size());
  for (std::size_t s = 0; s < first.size(); ++s)
    EXPECT_EQ(again[s].indices, first[s].indices) << "segment " << s;
  EXPECT_EQ(seg.getPointGeometry().data.size(), cloud->size());
}
