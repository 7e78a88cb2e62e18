// Tests of the joins of adjacent segments (core/segment_merging.h): the absolute normal test
// of mergeExplainedNeighbours against the relative one of mergeNeighboursWithRelativeNormals.
#include <pcl_hierarchical_seg/core/neighbour_graph.h>
#include <pcl_hierarchical_seg/core/segment_merging.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace {

constexpr double kPi = 3.14159265358979323846;

hps::InlierTestOptions
testOptions(double noise)
{
  hps::InlierTestOptions o;
  o.noise_level = noise;
  o.distance_floor = 1e-3;
  o.use_description_length = false;
  return o;
}

hps::NeighbourGraph
graphOf(const hps::PointData& data)
{
  return hps::symmetricKnnGraph(hps::computeKnnTable(data.positions, 10), 10);
}

/// A 40 x 20 grid on z = 0 (spacing 0.01): label 0 for x < 0.2, 1 beyond. On both halves
/// every other point's normal is tilted by 40 degrees, as the provisional primitives leave
/// the normals of a narrow face the neighbour that absorbed it had.
hps::PointData
planeWithHalfItsNormalsWrong(std::vector<std::uint32_t>& labels)
{
  hps::PointData data;
  const Eigen::Vector3d tilted(std::sin(40 * kPi / 180), 0, std::cos(40 * kPi / 180));
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 20; ++j) {
      data.positions.emplace_back(i * 0.01, j * 0.01, 0);
      data.normals.push_back((i + j) % 2 ? tilted : Eigen::Vector3d::UnitZ());
      labels.push_back(i < 20 ? 0 : 1);
    }
  return data;
}

} // namespace

TEST(SegmentMerging, PiecesOfAFaceWithWrongNormalsJoinByDistance)
{
  std::vector<std::uint32_t> labels;
  const hps::PointData data = planeWithHalfItsNormalsWrong(labels);
  const hps::NeighbourGraph graph = graphOf(data);
  std::vector<std::uint32_t> absolute = labels, relative = labels;
  // Half the union's normals are 40 degrees off its plane: the absolute test refuses it ...
  EXPECT_EQ(hps::mergeExplainedNeighbours(data, graph, absolute, testOptions(1e-3)), 0u);
  EXPECT_EQ(absolute, labels);
  // ... but each piece's own plane disagrees with as many, so the relative test joins them.
  EXPECT_EQ(
      hps::mergeNeighboursWithRelativeNormals(data, graph, relative, testOptions(1e-3), 0.05),
      1u);
  for (const std::uint32_t l : relative)
    EXPECT_EQ(l, relative.front());
}

TEST(SegmentMerging, AUnionWhoseNormalsDisagreeMoreThanItsPartsIsRefused)
{
  // A plane (x <= 0, z = 0) and a tangent cylinder of radius 1 about the line z = 1, x = 0,
  // over 60 degrees of arc, each with its exact normals. With a distance tolerance of 0.6 one
  // primitive explains both by distance, but the arc's normals turn up to 60 degrees away.
  hps::PointData data;
  std::vector<std::uint32_t> labels;
  for (int i = 0; i < 60; ++i)
    for (int j = 0; j < 20; ++j) {
      data.positions.emplace_back(-0.6 + i * 0.01, j * 0.01, 0);
      data.normals.push_back(Eigen::Vector3d::UnitZ());
      labels.push_back(0);
    }
  for (int i = 1; i <= 60; ++i)
    for (int j = 0; j < 20; ++j) {
      const double a = i * kPi / 180;
      data.positions.emplace_back(std::sin(a), j * 0.01, 1 - std::cos(a));
      data.normals.emplace_back(-std::sin(a), 0, std::cos(a));
      labels.push_back(1);
    }
  const hps::NeighbourGraph graph = graphOf(data);
  hps::InlierTestOptions options = testOptions(0.15); // tolerance 4 x 0.15
  options.fit.primitives = hps::maskOf(hps::PrimitiveType::Plane);
  std::vector<std::uint32_t> strict = labels, loose = labels;
  EXPECT_EQ(hps::mergeNeighboursWithRelativeNormals(data, graph, strict, options, 0.05), 0u);
  EXPECT_EQ(strict, labels);
  // Without the relative check (any number of disagreeing normals allowed) they would join:
  // the check, not the distances, is what keeps them apart.
  EXPECT_EQ(hps::mergeNeighboursWithRelativeNormals(data, graph, loose, options, 1.0), 1u);
}

// A segment's candidate unions are tested several at a time; the first to pass in rank
// order must join, as when they are tested one at a time. A strip A (label 0, the smallest)
// on z = 0 has three neighbours: B (label 1, a plane tilted by 40 degrees, the longest shared
// boundary: tested first, fails), and C and D (labels 2 and 3, on A's plane, one short edge
// each: both pass). One thread joins A with whichever of C and D ranks first; so must three,
// which test B, C and D at once.
TEST(SegmentMerging, TheFirstPassingCandidateJoinsOnAnyNumberOfThreads)
{
  hps::PointData data;
  std::vector<std::uint32_t> labels;
  const double step = 0.05, tilt = std::tan(40 * kPi / 180);
  const auto add = [&](double x, double y, double z, const Eigen::Vector3d& n,
                       std::uint32_t l) {
    data.positions.emplace_back(x, y, z);
    data.normals.push_back(n);
    labels.push_back(l);
  };
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d tilted = Eigen::Vector3d(-tilt, 0, 1).normalized();
  for (int i = 0; i < 60; ++i)
    for (int j = 0; j < 140; ++j) {
      const double x = (i - 20) * step, y = (j - 40) * step;
      if (x < 0 && y >= 0 && y < 3)
        add(x, y, x * tilt, tilted, 1); // B: z = x tan 40
      else if (x >= 0 && x < 0.2 && y >= 0 && y < 3)
        add(x, y, 0, up, 0); // A
      else if (x >= 0 && y >= 3)
        add(x, y, 0, up, 2); // C
      else if (x >= 0 && y < 0)
        add(x, y, 0, up, 3); // D
    }
  const hps::NeighbourGraph graph = graphOf(data);
  const auto joined = [&](int threads) {
    std::vector<std::uint32_t> l = labels;
    hps::mergeExplainedNeighbours(data, graph, l, testOptions(1e-3), 0, threads);
    return l;
  };
  const std::vector<std::uint32_t> one = joined(1);
  std::size_t a_joined = 0, b_kept = 0;
  for (std::size_t p = 0; p < labels.size(); ++p) {
    a_joined += labels[p] == 0 && one[p] != 0;
    b_kept += labels[p] == 1 && one[p] == 1;
  }
  EXPECT_GT(a_joined, 0u); // A went to C or D
  EXPECT_EQ(b_kept, static_cast<std::size_t>(std::count(labels.begin(), labels.end(), 1u)));
  EXPECT_EQ(joined(3), one);
  EXPECT_EQ(joined(2), one);
}
