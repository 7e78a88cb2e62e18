// Tests of pcl::PrimitiveSegmentFilter: the kept points are exactly those of the segments of
// the chosen types, negation and the removed indices are complements, NaN points are never
// kept (and are removed), the cloud output honours keep-organised, and refiltering reuses the
// segmentation.
#include <pcl_hierarchical_seg/generator/generator.h>
#include <pcl_hierarchical_seg/primitive_segment_filter.h>

#include <pcl/common/point_tests.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

// Defined in test_hierarchical_primitive_segmentation.cpp.
namespace hps_pcl_test {
hps::generator::GeneratedModel
model(const std::string& name, std::size_t points);
pcl::PointCloud<pcl::PointXYZ>::Ptr
xyzCloud(const std::vector<Eigen::Vector3d>& positions);
hps::SegmentationParameters
fastParameters();
} // namespace hps_pcl_test

namespace {
using Filter = pcl::PrimitiveSegmentFilter<pcl::PointXYZ>;
constexpr hps::PrimitiveMask kCylinders = hps::maskOf(hps::PrimitiveType::Cylinder);

/// plate_holes with a NaN point after every 50th point; `nan` gets their indices.
pcl::PointCloud<pcl::PointXYZ>::Ptr
plateWithNaNs(pcl::Indices& nan)
{
  const auto clean =
      hps_pcl_test::xyzCloud(hps_pcl_test::model("plate_holes", 6000).points.positions);
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  const float q = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < clean->size(); ++i) {
    cloud->push_back((*clean)[i]);
    if (i % 50 == 0) {
      nan.push_back(static_cast<int>(cloud->size()));
      cloud->push_back(pcl::PointXYZ(q, q, q));
    }
  }
  cloud->is_dense = false;
  return cloud;
}

/// The points of the segments of the filter's segmentation whose type is in `mask` (or, with
/// `negative`, of the others), ascending.
pcl::Indices
segmentPoints(const Filter& filter, hps::PrimitiveMask mask, bool negative)
{
  const auto& seg = *filter.getSegmentation();
  pcl::Indices out;
  const auto& labels = seg.getPointLabels();
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] == hps::kUnlabelled)
      continue;
    const pcl::SegmentPrimitive& p = seg.getSegmentPrimitives()[labels[i]];
    if ((p.fitted && (mask & hps::maskOf(p.type))) != negative)
      out.push_back(static_cast<int>(i));
  }
  return out;
}

/// Ten segments, as plate_holes has ten faces (four of them hole walls): the cut is not what
/// these tests are about, and this one is fast and finds the cylinders.
hps::SegmentationParameters
tenSegments()
{
  hps::SegmentationParameters params = hps_pcl_test::fastParameters();
  params.cut = hps::CutMethod::SegmentCount;
  params.segment_count = 10;
  return params;
}

/// Sorted union of two disjoint index lists.
pcl::Indices
merged(pcl::Indices a, const pcl::Indices& b)
{
  a.insert(a.end(), b.begin(), b.end());
  std::sort(a.begin(), a.end());
  return a;
}
} // namespace

TEST(PrimitiveSegmentFilter, KeepsExactlyTheChosenSegmentsAndComplements)
{
  pcl::Indices nan;
  const auto cloud = plateWithNaNs(nan);
  Filter filter(true);
  filter.setSegmentationParameters(tenSegments());
  filter.setInputCloud(cloud);
  filter.setPrimitiveTypes({ hps::PrimitiveType::Cylinder });
  EXPECT_EQ(filter.getPrimitiveTypes(), kCylinders);
  pcl::Indices kept;
  filter.filter(kept);
  const pcl::Indices cylinders = segmentPoints(filter, kCylinders, false);
  EXPECT_EQ(kept, cylinders);
  const pcl::Indices removed = *filter.getRemovedIndices();
  EXPECT_EQ(merged(kept, removed).size(), cloud->size()) << "removed is the complement";
  for (const auto i : nan)
    EXPECT_TRUE(std::binary_search(removed.begin(), removed.end(), i)) << "NaN " << i;
  // Not vacuous: plate_holes' holes are cylinders (a sanity check of the test, not a quality
  // floor: the expected set comes from the segmentation itself).
  EXPECT_FALSE(kept.empty());

  filter.setNegative(true);
  pcl::Indices others;
  filter.filter(others);
  EXPECT_EQ(others, segmentPoints(filter, kCylinders, true));
  EXPECT_EQ(merged(kept, others).size(), cloud->size() - nan.size());
  for (const auto i : nan)
    EXPECT_FALSE(std::binary_search(others.begin(), others.end(), i)) << "NaN never kept";
  EXPECT_EQ(filter.getSegmentation()->getTreeBuildCount(), 1u)
      << "refiltering the same input does not segment again";
  EXPECT_EQ(filter.getSegmentation()->getGeometryComputationCount(), 1u);

  filter.setNegative(false);
  filter.setMinSegmentSize(cloud->size());
  filter.filter(kept);
  EXPECT_TRUE(kept.empty()) << "no segment is that large";
  EXPECT_EQ(filter.getRemovedIndices()->size(), cloud->size());
}

TEST(PrimitiveSegmentFilter, CloudOutputAndKeepOrganised)
{
  pcl::Indices nan;
  const auto cloud = plateWithNaNs(nan);
  Filter filter(true); // keep-organised needs the removed indices (PCL warns otherwise)
  filter.setSegmentationParameters(tenSegments());
  filter.setInputCloud(cloud);
  filter.setPrimitiveTypes(hps::maskOf(hps::PrimitiveType::Plane));
  filter.setMinSegmentSize(100);
  pcl::Indices kept;
  filter.filter(kept);
  pcl::PointCloud<pcl::PointXYZ> out;
  filter.filter(out);
  ASSERT_EQ(out.size(), kept.size());
  for (std::size_t j = 0; j < kept.size(); ++j) {
    EXPECT_EQ(out[j].x, (*cloud)[kept[j]].x);
    EXPECT_TRUE(pcl::isFinite(out[j]));
  }
  for (const auto i : kept) {
    const auto label = filter.getSegmentation()->getPointLabels()[i];
    EXPECT_GE(filter.getSegmentation()->getSegmentPrimitives()[label].size, 100u);
  }

  filter.setKeepOrganized(true);
  filter.filter(out);
  ASSERT_EQ(out.size(), cloud->size());
  std::size_t finite = 0;
  for (const auto& p : out)
    finite += std::isfinite(p.x);
  EXPECT_EQ(finite, kept.size()) << "the other points are set to the user value (NaN)";
  filter.setUserFilterValue(-7.f);
  filter.filter(out);
  EXPECT_EQ(out[nan[0]].x, -7.f);
}

TEST(PrimitiveSegmentFilter, HonoursIndicesAndAGivenSegmentation)
{
  const auto cloud =
      hps_pcl_test::xyzCloud(hps_pcl_test::model("plate_holes", 6000).points.positions);
  pcl::IndicesPtr half(new pcl::Indices);
  for (std::size_t i = 0; i < cloud->size(); i += 2)
    half->push_back(static_cast<int>(i));
  Filter::SegmentationPtr seg(new Filter::Segmentation);
  seg->setParameters(hps_pcl_test::fastParameters());
  seg->setRefinement(false);
  Filter filter(true);
  filter.setSegmentation(seg);
  EXPECT_EQ(filter.getSegmentation(), seg);
  EXPECT_FALSE(filter.getSegmentationParameters().refine);
  filter.setInputCloud(cloud);
  filter.setIndices(half);
  filter.setPrimitiveTypes(hps::kAllPrimitives);
  pcl::Indices kept;
  filter.filter(kept);
  pcl::Indices tree_points = seg->getTreePointIndices();
  std::sort(tree_points.begin(), tree_points.end());
  EXPECT_EQ(tree_points, *half) << "only the indexed points are segmented";
  for (const auto i : kept)
    EXPECT_EQ(i % 2, 0);
  EXPECT_EQ(kept.size() + filter.getRemovedIndices()->size(), half->size());

  testing::internal::CaptureStderr();
  filter.setSegmentation(nullptr);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("null"), std::string::npos);
  EXPECT_EQ(filter.getSegmentation(), seg);
}

TEST(PrimitiveSegmentFilter, FailsCleanlyOnBadInput)
{
  pcl::PointCloud<pcl::PointXYZ>::Ptr three(new pcl::PointCloud<pcl::PointXYZ>);
  for (int i = 0; i < 3; ++i)
    three->push_back(pcl::PointXYZ(static_cast<float>(i), 0, 0));
  Filter filter(true);
  filter.setInputCloud(three);
  filter.setPrimitiveTypes(hps::kAllPrimitives);
  pcl::Indices kept{ 1, 2 };
  testing::internal::CaptureStderr();
  filter.filter(kept);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("[pcl::PrimitiveSegmentFilter::applyFilter]"), std::string::npos) << err;
  EXPECT_TRUE(kept.empty());
  EXPECT_TRUE(filter.getRemovedIndices()->empty());
}
