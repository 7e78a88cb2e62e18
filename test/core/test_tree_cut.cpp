// Tests of the tree cuts (core/tree_cut.h) on a hand-made tree whose node errors are known.
#include <pcl_hierarchical_seg/core/tree_cut.h>

#include <gtest/gtest.h>

namespace {
/// Points 0..5. Merges: (0,1)->6 rms .001, (2,3)->7 rms .05, (6,4)->8 rms .002,
/// (7,5)->9 rms .004, (8,9)->10 rms .3. The mean error is not monotone: 9 is below 7.
hps::ClusterTree
exampleTree()
{
  auto m = [](hps::NodeId a, hps::NodeId b, double rms, double w) {
    hps::MergeRecord r;
    r.left = a;
    r.right = b;
    r.weight_sum = w;
    r.cost = rms * rms * w;
    return r;
  };
  return hps::ClusterTree(
      6,
      { m(0, 1, .001, 2), m(2, 3, .05, 2), m(6, 4, .002, 3), m(7, 5, .004, 3), m(8, 9, .3, 6) },
      {}, 1.0);
}
} // namespace

TEST(TreeCut, StopAtFirstViolationIsAHorizontalCut)
{
  const hps::ClusterTree tree = exampleTree();
  // The second merge (node 7) violates 0.01: only the first merge stands.
  EXPECT_EQ(hps::cutAtRelativeError(tree, 0.01, hps::RelativeErrorCut::StopAtFirstViolation),
            (std::vector<hps::NodeId>{ 2, 3, 4, 5, 6 }));
  EXPECT_EQ(hps::cutAtRelativeError(tree, 0.1), (std::vector<hps::NodeId>{ 8, 9 }));
  EXPECT_EQ(hps::cutAtRelativeError(tree, 1.0), (std::vector<hps::NodeId>{ 10 }));
  EXPECT_EQ(hps::cutAtRelativeError(tree, 0.0), (std::vector<hps::NodeId>{ 0, 1, 2, 3, 4, 5 }));
}

TEST(TreeCut, SkipViolatingMergesKeepsGoingElsewhere)
{
  const hps::ClusterTree tree = exampleTree();
  // Node 7 is skipped, so 9 (built on it) is broken, but 8 is kept.
  EXPECT_EQ(hps::cutAtRelativeError(tree, 0.01, hps::RelativeErrorCut::SkipViolatingMerges),
            (std::vector<hps::NodeId>{ 2, 3, 5, 8 }));
  EXPECT_THROW(hps::cutAtRelativeError(tree, -1), std::invalid_argument);
}

TEST(TreeCut, BySegmentCount)
{
  const hps::ClusterTree tree = exampleTree();
  EXPECT_EQ(hps::cutBySegmentCount(tree, 2), (std::vector<hps::NodeId>{ 8, 9 }));
  EXPECT_EQ(hps::cutBySegmentCount(tree, 0), (std::vector<hps::NodeId>{ 10 }));
  EXPECT_EQ(hps::cutBySegmentCount(tree, 100).size(), 6u);
}

TEST(TreeCut, TopDownAndLabels)
{
  const hps::ClusterTree tree = exampleTree();
  // A per-node test top-down accepts node 9 although its child 7 fails: unlike the
  // bottom-up skip rule, it judges each node by itself.
  const auto cut =
      hps::cutTopDown(tree, [&](hps::NodeId n) { return tree.relativeRms(n) < 0.01; });
  EXPECT_EQ(cut, (std::vector<hps::NodeId>{ 8, 9 }));
  const auto labels = hps::labelsOfCut(tree, cut);
  EXPECT_EQ(labels, (std::vector<std::uint32_t>{ 0, 0, 1, 1, 0, 1 }));
  EXPECT_THROW(hps::labelsOfCut(tree, { 8 }), std::invalid_argument);
  EXPECT_THROW(hps::labelsOfCut(tree, { 8, 9, 6 }), std::invalid_argument);
}
