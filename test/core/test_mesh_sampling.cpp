// Area-weighted sampling of triangle meshes (core/mesh_sampling.h).
#include <pcl_hierarchical_seg/core/mesh_sampling.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace {

/// Two squares in z = 0: [0,1]^2 (area 1) and [2,4]x[0,1.5] (area 3), two triangles each,
/// and a degenerate triangle (three collinear vertices) between them.
hps::TriangleMesh
twoSquares()
{
  hps::TriangleMesh m;
  m.vertices = { { 0, 0, 0 }, { 1, 0, 0 },   { 1, 1, 0 },   { 0, 1, 0 },  { 2, 0, 0 },
                 { 4, 0, 0 }, { 4, 1.5, 0 }, { 2, 1.5, 0 }, { 1.5, 0, 0 } };
  m.triangles = { { 0, 1, 2 }, { 0, 2, 3 }, { 1, 8, 4 }, { 4, 5, 6 }, { 4, 6, 7 } };
  return m;
}

} // namespace

TEST(MeshSampling, PointsLieOnTheirTrianglesInProportionToArea)
{
  const hps::TriangleMesh mesh = twoSquares();
  std::vector<std::uint32_t> triangle_of;
  const std::size_t n = 40000;
  const auto points = hps::sampleMeshSurface(mesh, n, 5, &triangle_of);
  ASSERT_EQ(points.size(), n);
  ASSERT_EQ(triangle_of.size(), n);
  std::size_t in_small = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& p = points[i];
    ASSERT_NE(triangle_of[i], 2u) << "the degenerate triangle got a point";
    EXPECT_EQ(p.z(), 0.0);
    // Inside its own triangle: barycentric coordinates all >= 0.
    const Eigen::Vector3i& t = mesh.triangles[triangle_of[i]];
    const Eigen::Vector3d a = mesh.vertices[t[0]], b = mesh.vertices[t[1]],
                          c = mesh.vertices[t[2]];
    const double area = ((b - a).cross(c - a)).z();
    const double u = ((b - p).cross(c - p)).z() / area, v = ((c - p).cross(a - p)).z() / area;
    EXPECT_GE(u, -1e-12);
    EXPECT_GE(v, -1e-12);
    EXPECT_GE(1 - u - v, -1e-12);
    in_small += p.x() <= 1.0;
  }
  // A quarter of the area: binomial, 4 standard deviations.
  const double expected = 0.25 * n, sd = std::sqrt(n * 0.25 * 0.75);
  EXPECT_NEAR(static_cast<double>(in_small), expected, 4 * sd);
  // Uniform inside a triangle too: the left half of the unit square holds half its points.
  std::size_t left = 0;
  for (const Eigen::Vector3d& p : points)
    left += p.x() < 0.5;
  EXPECT_NEAR(static_cast<double>(left), 0.5 * in_small, 4 * std::sqrt(in_small * 0.25));
}

TEST(MeshSampling, TheSameSeedGivesTheSamePoints)
{
  const hps::TriangleMesh mesh = twoSquares();
  const auto a = hps::sampleMeshSurface(mesh, 1000, 42);
  const auto b = hps::sampleMeshSurface(mesh, 1000, 42);
  const auto c = hps::sampleMeshSurface(mesh, 1000, 43);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(MeshSampling, MeshesWithoutAreaOrWithBadIndicesAreRefused)
{
  hps::TriangleMesh flat;
  flat.vertices = { { 0, 0, 0 }, { 1, 0, 0 }, { 2, 0, 0 } };
  flat.triangles = { { 0, 1, 2 } };
  EXPECT_THROW(hps::sampleMeshSurface(flat, 10, 1), std::invalid_argument);
  EXPECT_THROW(hps::sampleMeshSurface(hps::TriangleMesh{}, 10, 1), std::invalid_argument);
  hps::TriangleMesh bad = twoSquares();
  bad.triangles.push_back({ 0, 1, 9 });
  EXPECT_THROW(hps::sampleMeshSurface(bad, 10, 1), std::invalid_argument);
  hps::TriangleMesh nan = twoSquares();
  nan.vertices[3].y() = std::nan("");
  EXPECT_THROW(hps::sampleMeshSurface(nan, 10, 1), std::invalid_argument);
}
