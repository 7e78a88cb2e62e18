// Tests of the Z-order of points (core/spatial_order.h).
#include <pcl_hierarchical_seg/core/segmentation.h>
#include <pcl_hierarchical_seg/core/spatial_order.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <stdexcept>

TEST(SpatialOrder, MortonOrderIsAPermutationThatKeepsOctantsTogether)
{
  // An 8 x 8 x 8 grid, shuffled.
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 8; ++k)
        points.emplace_back(i, j, k);
  std::mt19937_64 rng(7);
  std::shuffle(points.begin(), points.end(), rng);
  const std::vector<hps::PointIndex> order = hps::mortonOrder(points);
  ASSERT_EQ(order.size(), points.size());
  std::vector<hps::PointIndex> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i)
    ASSERT_EQ(sorted[i], i);
  // Each run of 64 in the order is one octant of the cube, each run of 8 one octant of that.
  for (std::size_t run : { 64u, 8u }) {
    const double side = run == 64 ? 4 : 2;
    for (std::size_t start = 0; start < order.size(); start += run) {
      const Eigen::Vector3d cell = (points[order[start]] / side).array().floor();
      for (std::size_t i = start; i < start + run; ++i)
        ASSERT_EQ((points[order[i]] / side).array().floor().matrix(), cell) << "at " << i;
    }
  }
  EXPECT_TRUE(hps::mortonOrder({}).empty());
  EXPECT_EQ(hps::mortonOrder({ Eigen::Vector3d(1, 2, 3) }), std::vector<hps::PointIndex>{ 0 });
}

TEST(SpatialOrder, GatherRearrangesAndKeepsAnEmptyArrayEmpty)
{
  const std::vector<hps::PointIndex> order{ 2, 0, 1 };
  EXPECT_EQ(hps::gatherInOrder(std::vector<int>{ 10, 11, 12 }, order),
            (std::vector<int>{ 12, 10, 11 }));
  EXPECT_TRUE(hps::gatherInOrder(std::vector<int>{}, order).empty()); // e.g. no normals
}

// A segmentation made in processing order, mapped back: labels follow their points, each
// segment's points are input indices again, ascending, and the segments keep their order.
TEST(SpatialOrder, ASegmentationMapsBackToInputIndices)
{
  hps::Segmentation s;
  s.labels = { 0, 1, 0, hps::kUnlabelled };
  s.segments.resize(2);
  s.segments[0].points = { 0, 2 };
  s.segments[1].points = { 1 };
  const std::vector<hps::PointIndex> input_index{ 3, 0, 1, 2 }; // point p was input_index[p]
  hps::mapToInputIndices(s, input_index);
  EXPECT_EQ(s.labels, (std::vector<std::uint32_t>{ 1, 0, hps::kUnlabelled, 0 }));
  EXPECT_EQ(s.segments[0].points, (std::vector<hps::PointIndex>{ 1, 3 }));
  EXPECT_EQ(s.segments[1].points, (std::vector<hps::PointIndex>{ 0 }));
  EXPECT_THROW(hps::mapToInputIndices(s, { 0, 1 }), std::invalid_argument);
}
