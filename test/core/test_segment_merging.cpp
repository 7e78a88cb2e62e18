// Tests of the joins of adjacent segments (core/segment_merging.h): the absolute normal test
// of mergeExplainedNeighbours against the relative one of mergeNeighboursWithRelativeNormals.
#include <pcl_hierarchical_seg/core/neighbour_graph.h>
#include <pcl_hierarchical_seg/core/segment_merging.h>

#include <gtest/gtest.h>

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
