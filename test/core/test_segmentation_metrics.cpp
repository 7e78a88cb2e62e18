// Tests of the quality measures (core/segmentation_metrics.h, core/hungarian.h).
#include <pcl_hierarchical_seg/core/hungarian.h>
#include <pcl_hierarchical_seg/core/segmentation_metrics.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

TEST(Hungarian, MatchesBruteForceOnRandomMatrices)
{
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 40; ++trial) {
    const int rows = 1 + trial % 5, cols = 1 + (trial / 5) % 6;
    Eigen::MatrixXd c(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j)
        c(i, j) = u(rng);
    const std::vector<int> a = hps::minimumCostAssignment(c);
    double total = 0;
    std::vector<int> used;
    for (int i = 0; i < rows; ++i)
      if (a[i] >= 0) {
        total += c(i, a[i]);
        used.push_back(a[i]);
      }
    std::sort(used.begin(), used.end());
    EXPECT_EQ(std::unique(used.begin(), used.end()), used.end());
    EXPECT_EQ(used.size(), static_cast<std::size_t>(std::min(rows, cols)));
    // Brute force over column permutations (rows <= cols) or row permutations.
    double best = 1e300;
    if (rows <= cols) {
      std::vector<int> perm(cols);
      std::iota(perm.begin(), perm.end(), 0);
      do {
        double s = 0;
        for (int i = 0; i < rows; ++i)
          s += c(i, perm[i]);
        best = std::min(best, s);
      } while (std::next_permutation(perm.begin(), perm.end()));
    } else {
      std::vector<int> perm(rows);
      std::iota(perm.begin(), perm.end(), 0);
      do {
        double s = 0;
        for (int j = 0; j < cols; ++j)
          s += c(perm[j], j);
        best = std::min(best, s);
      } while (std::next_permutation(perm.begin(), perm.end()));
    }
    EXPECT_NEAR(total, best, 1e-12) << rows << "x" << cols;
  }
}

TEST(SegmentationScore, PerfectSwappedAndMergedSegmentations)
{
  using T = hps::PrimitiveType;
  // Ground truth: points 0-3 plane, 4-7 cylinder, 8-9 sphere.
  const std::vector<std::uint32_t> gt = { 0, 0, 0, 0, 1, 1, 1, 1, 2, 2 };
  const auto truth = hps::segmentsFromLabels(gt, { T::Plane, T::Cylinder, T::Sphere });
  // The same partition under other label numbers scores 1.
  const auto swapped = hps::segmentsFromLabels({ 2, 2, 2, 2, 0, 0, 0, 0, 1, 1 },
                                               { T::Cylinder, T::Sphere, T::Plane });
  const hps::SegmentationScore perfect = hps::scoreSegmentation(truth, swapped, 10);
  EXPECT_DOUBLE_EQ(perfect.mean_iou, 1.0);
  EXPECT_DOUBLE_EQ(perfect.type_accuracy, 1.0);
  EXPECT_DOUBLE_EQ(perfect.segment_type_accuracy, 1.0);
  // Cylinder and sphere merged into one "cylinder": IoUs 1, 4/6, 0.
  const auto merged =
      hps::segmentsFromLabels({ 0, 0, 0, 0, 1, 1, 1, 1, 1, 1 }, { T::Plane, T::Cylinder });
  const hps::SegmentationScore s = hps::scoreSegmentation(truth, merged, 10);
  EXPECT_NEAR(s.mean_iou, (1.0 + 4.0 / 6.0 + 0.0) / 3.0, 1e-12);
  EXPECT_NEAR(s.type_accuracy, 0.8, 1e-12);
  EXPECT_EQ(s.matched[2], -1);
  // Nothing predicted.
  EXPECT_DOUBLE_EQ(hps::scoreSegmentation(truth, {}, 10).mean_iou, 0.0);
}

TEST(SegmentationScore, SharedEdgePointsCountForEitherType)
{
  using T = hps::PrimitiveType;
  // Point 2 lies on the edge between a plane (0-2) and a cylinder (2-4).
  std::vector<hps::LabelledSegment> truth(2);
  truth[0] = { { 0, 1, 2 }, T::Plane };
  truth[1] = { { 2, 3, 4 }, T::Cylinder };
  std::vector<hps::LabelledSegment> pred(2);
  pred[0] = { { 0, 1 }, T::Plane };
  pred[1] = { { 2, 3, 4 }, T::Cylinder };
  const hps::SegmentationScore s = hps::scoreSegmentation(truth, pred, 5);
  EXPECT_NEAR(s.mean_iou, (2.0 / 3.0 + 1.0) / 2, 1e-12);
  EXPECT_DOUBLE_EQ(s.type_accuracy, 1.0);
}

TEST(SegmentationScore, LabellingAgreementIgnoresLabelNumbers)
{
  const std::uint32_t none = 0xFFFFFFFFu;
  const std::vector<std::uint32_t> a = { 0, 0, 0, 1, 1, 1, 2, 2 };
  const std::vector<std::uint32_t> renumbered = { 5, 5, 5, 0, 0, 0, 3, 3 };
  EXPECT_DOUBLE_EQ(hps::labellingAgreement(a, renumbered), 1.0);
  // Segments 1 and 2 merged: segment 1 matches the union (IoU 3/5), segment 2 nothing.
  const std::vector<std::uint32_t> merged = { 0, 0, 0, 1, 1, 1, 1, 1 };
  EXPECT_NEAR(hps::labellingAgreement(a, merged), (1.0 + 0.6 + 0.0) / 3, 1e-12);
  // Unlabelled points belong to no segment.
  const std::vector<std::uint32_t> holes = { 0, 0, none, 1, 1, 1, 2, 2 };
  EXPECT_NEAR(hps::labellingAgreement(a, holes), (2.0 / 3 + 1 + 1) / 3, 1e-12);
}
