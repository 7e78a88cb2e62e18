// Tests of the tree type (core/cluster_tree.h): navigation, contiguous point ranges, checks.
#include <pcl_hierarchical_seg/core/cluster_tree.h>

#include <gtest/gtest.h>

#include <algorithm>

namespace {
hps::MergeRecord
merge(hps::NodeId a, hps::NodeId b, double cost)
{
  hps::MergeRecord m;
  m.left = a;
  m.right = b;
  m.cost = cost;
  m.weight_sum = 1;
  return m;
}
} // namespace

TEST(ClusterTree, NavigatesAndSlicesContiguousRanges)
{
  // Points 0..4: (0,3)->5, (1,2)->6, (5,4)->7, (6,7)->8.
  std::vector<hps::MergeRecord> merges = { merge(0, 3, 0), merge(1, 2, 0.5), merge(5, 4, 1),
                                           merge(6, 7, 4) };
  merges[3].weight_sum = 5;
  const hps::ClusterTree tree(5, merges, {}, 2.0);
  EXPECT_EQ(tree.nodeCount(), 9u);
  EXPECT_EQ(tree.root(), 8u);
  EXPECT_EQ(tree.parent(3), 5u);
  EXPECT_EQ(tree.parent(8), hps::kNoNode);
  EXPECT_EQ(tree.children(7), (std::array<hps::NodeId, 2>{ 5, 4 }));
  EXPECT_EQ(tree.pathToRoot(0), (std::vector<hps::NodeId>{ 0, 5, 7, 8 }));
  EXPECT_EQ(tree.size(7), 3u);
  EXPECT_EQ(tree.size(8), 5u);
  std::vector<hps::PointIndex> pts(tree.points(7).begin(), tree.points(7).end());
  std::sort(pts.begin(), pts.end());
  EXPECT_EQ(pts, (std::vector<hps::PointIndex>{ 0, 3, 4 }));
  // Children's ranges tile the parent's.
  for (hps::NodeId n = 5; n < 9; ++n) {
    const auto kids = tree.children(n);
    EXPECT_EQ(tree.points(kids[0]).begin() + tree.size(kids[0]), tree.points(kids[1]).begin());
    EXPECT_EQ(tree.points(kids[0]).begin(), tree.points(n).begin());
  }
  EXPECT_DOUBLE_EQ(tree.relativeRms(8), std::sqrt(4.0 / 5.0) / 2.0);
  EXPECT_DOUBLE_EQ(tree.weightSum(2), 1.0);
  EXPECT_FALSE(tree.hasPrimitive(8));
  EXPECT_THROW(tree.primitive(8), std::out_of_range);
  EXPECT_EQ(tree.nodeOfMerge(0), 5u);
}

TEST(ClusterTree, RejectsMergesThatAreNotATree)
{
  EXPECT_THROW(hps::ClusterTree(3, { merge(0, 1, 0) }, {}, 1), std::invalid_argument);
  EXPECT_THROW(hps::ClusterTree(3, { merge(0, 1, 0), merge(0, 2, 0) }, {}, 1),
               std::invalid_argument);
  EXPECT_THROW(hps::ClusterTree(3, { merge(0, 1, 0), merge(4, 2, 0) }, {}, 1),
               std::invalid_argument);
  EXPECT_THROW(hps::ClusterTree(2, { merge(0, 1, 0) }, { 1.0 }, 1), std::invalid_argument);
  const hps::ClusterTree empty(0, {}, {}, 1);
  EXPECT_TRUE(empty.empty());
  EXPECT_EQ(empty.root(), hps::kNoNode);
}
