// Tests of the inlier test and the cut it drives (core/inlier_test.h): what it explains, and
// the spine search of cutByInlierTest against the plain top-down walk.
#include <pcl_hierarchical_seg/core/inlier_test.h>

#include <gtest/gtest.h>

#include <numeric>

namespace {
/// Points on z = 0 in a grid (`nx` by `ny`, spacing `h`), normals up.
void
addGrid(hps::PointData& data, int nx, int ny, double h, const Eigen::Vector3d& origin)
{
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      data.positions.push_back(origin + Eigen::Vector3d(i * h, j * h, 0));
      data.normals.push_back(Eigen::Vector3d::UnitZ());
    }
}

hps::InlierTestOptions
testOptions()
{
  hps::InlierTestOptions o;
  o.noise_level = 1e-3;
  o.distance_floor = 1e-3;
  o.use_description_length = false;
  return o;
}

/// Merges that build a balanced subtree over the nodes `nodes` (ids appended from `next`).
hps::NodeId
balanced(std::vector<hps::NodeId> nodes, std::vector<hps::MergeRecord>& merges,
         std::size_t point_count)
{
  while (nodes.size() > 1) {
    std::vector<hps::NodeId> up;
    for (std::size_t i = 0; i + 1 < nodes.size(); i += 2) {
      hps::MergeRecord r;
      r.left = nodes[i];
      r.right = nodes[i + 1];
      merges.push_back(r);
      up.push_back(static_cast<hps::NodeId>(point_count + merges.size() - 1));
    }
    if (nodes.size() % 2)
      up.push_back(nodes.back());
    nodes.swap(up);
  }
  return nodes.front();
}
} // namespace

TEST(InlierTest, ExplainsAPlaneButNotAPlaneWithAnOffset)
{
  hps::PointData data;
  addGrid(data, 30, 30, 0.01, Eigen::Vector3d::Zero());
  std::vector<hps::PointIndex> all(data.size());
  std::iota(all.begin(), all.end(), 0);
  const hps::InlierTestResult plane =
      hps::testInliers(data, all.data(), all.size(), testOptions());
  EXPECT_TRUE(plane.explained);
  EXPECT_EQ(plane.fit.type(), hps::PrimitiveType::Plane);
  EXPECT_DOUBLE_EQ(plane.inlier_fraction, 1.0);
  // 3 % of the points a step of 0.05 away: more than the 1 % allowed beyond 4 noise levels.
  addGrid(data, 5, 6, 0.01, Eigen::Vector3d(0.4, 0.4, 0.05));
  all.resize(data.size());
  std::iota(all.begin(), all.end(), 0);
  const hps::InlierTestResult step =
      hps::testInliers(data, all.data(), all.size(), testOptions());
  EXPECT_FALSE(step.explained);
  EXPECT_LT(step.inlier_fraction, 0.99);
}

// A plane with ten small pieces of other surfaces merged into it one after another (a spine,
// as Algorithm 1 makes where a large face absorbs small features last): both walks find the
// plane and each piece, the spine search with a handful of tests instead of one per link.
TEST(InlierTest, SpineSearchFindsWhatTheTopDownWalkFinds)
{
  hps::PointData data;
  addGrid(data, 40, 50, 0.025, Eigen::Vector3d::Zero());
  const std::size_t plane_points = data.size();
  constexpr int kPieces = 10;
  for (int k = 0; k < kPieces; ++k)
    addGrid(data, 5, 5, 0.02, Eigen::Vector3d(2.0 + 0.2 * k, 0.3 * k, k % 2 ? 0.3 : -0.3));
  const std::size_t n = data.size();
  std::vector<hps::MergeRecord> merges;
  std::vector<hps::NodeId> leaves(plane_points);
  std::iota(leaves.begin(), leaves.end(), 0);
  const hps::NodeId plane = balanced(leaves, merges, n);
  std::vector<hps::NodeId> pieces;
  for (int k = 0; k < kPieces; ++k) {
    std::vector<hps::NodeId> own(25);
    std::iota(own.begin(), own.end(), static_cast<hps::NodeId>(plane_points + 25 * k));
    pieces.push_back(balanced(own, merges, n));
  }
  hps::NodeId spine = plane;
  for (hps::NodeId piece : pieces) {
    hps::MergeRecord r;
    r.left = spine;
    r.right = piece;
    merges.push_back(r);
    spine = static_cast<hps::NodeId>(n + merges.size() - 1);
  }
  for (hps::MergeRecord& r : merges)
    r.weight_sum = 1; // not read by the inlier cut
  const hps::ClusterTree tree(n, std::move(merges), {}, 1.0);
  ASSERT_EQ(tree.root(), spine);

  std::vector<hps::NodeId> expected = pieces;
  expected.push_back(plane);
  std::sort(expected.begin(), expected.end());
  hps::InlierTestOptions options = testOptions();
  ASSERT_GT(options.spine_fraction, 25.0 / (plane_points + 25)); // the links are a spine
  EXPECT_EQ(hps::cutByInlierTest(tree, data, options, 1), expected);
  EXPECT_EQ(hps::cutByInlierTest(tree, data, options, 2), expected);
  options.spine_fraction = 0;
  EXPECT_EQ(hps::cutByInlierTest(tree, data, options, 1), expected);
}
