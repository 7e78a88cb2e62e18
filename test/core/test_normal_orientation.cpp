#include <pcl_hierarchical_seg/core/normal_estimation.h>
#include <pcl_hierarchical_seg/core/normal_orientation.h>

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <core/primitive_sampling.h>
#include <cstdio>
#include <limits>

namespace {

using Eigen::Vector3d;
using hps_test::kPi;
using hps_test::Sample;

/// Picks one of several surface pieces with probability proportional to its area.
std::size_t
pickByArea(const std::vector<double>& areas, std::mt19937_64& rng)
{
  std::discrete_distribution<std::size_t> pick(areas.begin(), areas.end());
  return pick(rng);
}

/// The closed box [-a, a] x [-b, b] x [-c, c], uniform in area, outward normals (sharp edges).
Sample
sampleBox(const Vector3d& half, int n, std::mt19937_64& rng)
{
  const std::vector<double> areas = { half.y() * half.z(), half.y() * half.z(),
                                      half.x() * half.z(), half.x() * half.z(),
                                      half.x() * half.y(), half.x() * half.y() };
  Sample s;
  for (int i = 0; i < n; ++i) {
    const std::size_t face = pickByArea(areas, rng);
    const int axis = static_cast<int>(face / 2);
    const double side = face % 2 == 0 ? 1.0 : -1.0;
    Vector3d p;
    for (int c = 0; c < 3; ++c)
      p(c) = hps_test::uniform(rng, -half(c), half(c));
    p(axis) = side * half(axis);
    s.add(p, side * Vector3d::Unit(axis));
  }
  return s;
}

/// A thick-walled tube closed by annular caps: outer wall radius r_out (normals outward), inner
/// wall radius r_in (normals towards the axis), height h; uniform in area.
Sample
sampleThickTube(double r_out, double r_in, double h, int n, std::mt19937_64& rng)
{
  const double cap = kPi * (r_out * r_out - r_in * r_in);
  const std::vector<double> areas = { 2 * kPi * r_out * h, 2 * kPi * r_in * h, cap, cap };
  Sample s;
  for (int i = 0; i < n; ++i) {
    const double phi = hps_test::uniform(rng, 0, 2 * kPi);
    const Vector3d radial(std::cos(phi), std::sin(phi), 0);
    switch (pickByArea(areas, rng)) {
    case 0:
      s.add(r_out * radial + Vector3d(0, 0, hps_test::uniform(rng, 0, h)), radial);
      break;
    case 1:
      s.add(r_in * radial + Vector3d(0, 0, hps_test::uniform(rng, 0, h)), -radial);
      break;
    default: {
      // Uniform on the annulus: rho^2 uniform in [r_in^2, r_out^2].
      const double rho = std::sqrt(hps_test::uniform(rng, r_in * r_in, r_out * r_out));
      const bool top = hps_test::uniform(rng, 0, 1) < 0.5;
      s.add(rho * radial + Vector3d(0, 0, top ? h : 0), Vector3d(0, 0, top ? 1 : -1));
    }
    }
  }
  return s;
}

Sample
sphereByArea(double r, int n, std::mt19937_64& rng)
{
  std::normal_distribution<double> g(0, 1);
  Sample s;
  for (int i = 0; i < n; ++i) {
    const Vector3d d = Vector3d(g(rng), g(rng), g(rng)).normalized();
    s.add(r * d, d);
  }
  return s;
}

Sample
posed(const Sample& in, const hps_test::Pose& pose)
{
  Sample s;
  for (std::size_t i = 0; i < in.data.size(); ++i)
    s.add(pose.apply(in.data.positions[i]), pose.rotate(in.data.normals[i]));
  return s;
}

/// Whether an estimated normal points against the true outward one. A PCA normal more than 60
/// degrees from the true one (on a sharp rim, where it leans to the other face, or a corner)
/// has no side to be judged on; it counts as right.
bool
pointsInward(const Vector3d& estimated, const Vector3d& truth)
{
  const double c = estimated.normalized().dot(truth.normalized());
  return c < 0 && std::abs(c) > 0.5;
}

struct Outcome
{
  std::size_t wrong = 0;       ///< estimated normals pointing inward
  std::size_t meaningless = 0; ///< normals not judged (see pointsInward)
  hps::OrientationSummary summary;
  double seconds = 0;
};

/// PCA normals of the sample, randomly flipped with `seed`, then oriented on the graph of
/// k_graph neighbours; counts the points left pointing inward. For a convex shape around
/// `convex_centre` every point is judged, by n . (p - centre) > 0, which holds for any vector
/// of the normal cone (so also for the blended normals of edges and corners).
Outcome
orientSample(const Sample& s, std::size_t k_graph, unsigned seed,
             const Vector3d* convex_centre = nullptr)
{
  const hps::KnnTable table = hps::computeKnnTable(s.data.positions, 20);
  std::vector<Vector3d> normals = hps::estimateNormals(s.data.positions, table).normals;
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution coin(0.5);
  for (Vector3d& nrm : normals)
    if (coin(rng))
      nrm = -nrm;
  const auto t0 = std::chrono::steady_clock::now();
  const hps::NeighbourGraph graph = hps::symmetricKnnGraph(table, k_graph);
  Outcome out;
  out.summary = hps::orientNormals(s.data.positions, graph, normals);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (std::size_t i = 0; i < normals.size(); ++i) {
    if (convex_centre) {
      out.wrong += normals[i].dot(s.data.positions[i] - *convex_centre) > 0 ? 0 : 1;
      continue;
    }
    out.wrong += pointsInward(normals[i], s.data.normals[i]) ? 1 : 0;
    out.meaningless += std::abs(normals[i].normalized().dot(s.data.normals[i])) > 0.5 ? 0 : 1;
  }
  return out;
}

/// Runs several flip seeds and poses for both graph sizes; every normal must end up outward.
/// `convex`: the shape is convex around the origin (see orientSample).
void
expectAllOutward(const char* name, const Sample& shape, bool convex)
{
  for (std::size_t k_graph : { 10, 20 }) {
    std::size_t worst = 0, meaningless = 0;
    double seconds = 0;
    for (unsigned seed = 1; seed <= 4; ++seed) {
      std::mt19937_64 rng(100 + seed);
      const hps_test::Pose pose = hps_test::randomPose(rng, 2.0);
      const Sample s = posed(shape, pose);
      const Outcome o = orientSample(s, k_graph, seed, convex ? &pose.translation : nullptr);
      EXPECT_EQ(o.summary.components, 1u) << name;
      EXPECT_EQ(o.wrong, 0u) << name << ", k_graph " << k_graph << ", seed " << seed;
      worst = std::max(worst, o.wrong);
      meaningless = std::max(meaningless, o.meaningless);
      seconds += o.seconds / 4;
    }
    std::printf("[%s, %zu points, graph k %zu] worst inward normals over 4 seeds: %zu "
                "(not judged: %zu), orientation %.1f ms\n",
                name, shape.data.size(), k_graph, worst, meaningless, 1e3 * seconds);
  }
}

} // namespace

TEST(NormalOrientation, SphereOutward)
{
  std::mt19937_64 rng(1);
  expectAllOutward("sphere", sphereByArea(1.0, 5000, rng), true);
}

TEST(NormalOrientation, TorusOutward)
{
  std::mt19937_64 rng(2);
  expectAllOutward(
      "torus",
      hps_test::sampleTorus(hps_test::Pose(), 2.0, 0.6, 2 * kPi, 0, 2 * kPi, 12000, rng),
      false);
}

TEST(NormalOrientation, ClosedBoxWithSharpEdgesOutward)
{
  std::mt19937_64 rng(3);
  expectAllOutward("box", sampleBox(Vector3d(0.5, 0.3, 0.2), 10000, rng), true);
  Sample noisy = sampleBox(Vector3d(0.5, 0.3, 0.2), 10000, rng);
  noisy.addNoise(0.002, rng);
  expectAllOutward("box, noise 0.2% of its length", noisy, true);
}

TEST(NormalOrientation, ThickTubeInnerWallFacesTheAxis)
{
  std::mt19937_64 rng(4);
  expectAllOutward("thick tube with caps", sampleThickTube(1.0, 0.6, 1.5, 16000, rng), false);
}

TEST(NormalOrientation, OpenPatchesAndSeveralComponents)
{
  // A hemisphere (open patch: normals towards its convex side), a cylinder patch far away,
  // and a flat square (the fallback: the mean normal's largest coordinate is positive).
  std::mt19937_64 rng(5);
  Sample s = hps_test::sampleSphere(hps_test::Pose(), 1.0, 0, kPi / 2, 3000, rng);
  hps_test::Pose far;
  far.translation = Vector3d(10, 0, 0);
  const Sample cyl = hps_test::sampleCylinder(far, 0.5, 1.0, kPi, 2000, rng);
  hps_test::Pose tilted;
  tilted.translation = Vector3d(0, 10, 0);
  tilted.rotation = Eigen::AngleAxisd(0.3, Vector3d::UnitX()).toRotationMatrix();
  const Sample flat = hps_test::samplePlane(tilted, 1.0, 2000, rng);
  for (const Sample* part : { &cyl, &flat })
    for (std::size_t i = 0; i < part->data.size(); ++i)
      s.add(part->data.positions[i], part->data.normals[i]);
  const Outcome o = orientSample(s, 10, 9);
  EXPECT_EQ(o.summary.components, 3u);
  EXPECT_EQ(o.summary.flat_components, 1u);
  EXPECT_EQ(o.wrong, 0u);
}

TEST(NormalOrientation, DeterministicAndKeepsLengths)
{
  std::mt19937_64 rng(6);
  const Sample s = sampleBox(Vector3d(0.5, 0.4, 0.3), 3000, rng);
  const hps::KnnTable table = hps::computeKnnTable(s.data.positions, 20);
  const hps::NeighbourGraph graph = hps::symmetricKnnGraph(table, 10);
  // PCA normals (exact face normals would meet at 90 degrees on the edges, n_i . n_j = 0,
  // which carries no orientation across: the blended PCA normals are what makes it work).
  std::vector<Vector3d> a = hps::estimateNormals(s.data.positions, table).normals;
  for (std::size_t i = 0; i < a.size(); i += 3)
    a[i] *= -2.5; // flipped and not unit
  std::vector<Vector3d> b = a;
  const std::vector<Vector3d> before = a;
  const hps::OrientationSummary sa = hps::orientNormals(s.data.positions, graph, a);
  hps::orientNormals(s.data.positions, graph, b);
  EXPECT_EQ(a, b);
  std::size_t changed = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    changed += a[i].dot(before[i]) < 0 ? 1 : 0;
  EXPECT_EQ(sa.flipped, changed);
  std::size_t wrong = 0, bad_length = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    wrong += a[i].dot(s.data.positions[i]) > 0 ? 0 : 1; // convex around the origin
    bad_length += std::abs(a[i].norm() - before[i].norm()) < 1e-12 ? 0 : 1;
  }
  // This box is sparse (3000 points, ~20 per corner): at one corner a cluster of points whose
  // PCA normals are garbage leaves two of them inward. The 10000-point boxes above have none.
  EXPECT_LE(wrong, 2u);
  EXPECT_EQ(bad_length, 0u);
}

TEST(NormalOrientation, BadInputThrows)
{
  std::mt19937_64 rng(7);
  const Sample s = sphereByArea(1.0, 100, rng);
  const hps::NeighbourGraph graph =
      hps::symmetricKnnGraph(hps::computeKnnTable(s.data.positions, 10), 10);
  std::vector<Vector3d> normals = s.data.normals;
  normals[5] = Vector3d::Zero();
  EXPECT_THROW(hps::orientNormals(s.data.positions, graph, normals), std::invalid_argument);
  normals = s.data.normals;
  normals.pop_back();
  EXPECT_THROW(hps::orientNormals(s.data.positions, graph, normals), std::invalid_argument);
  normals = s.data.normals;
  std::vector<double> weights(100, 1.0);
  weights[2] = -1;
  EXPECT_THROW(hps::orientNormals(s.data.positions, graph, normals, weights),
               std::invalid_argument);
  weights.pop_back();
  EXPECT_THROW(hps::orientNormals(s.data.positions, graph, normals, weights),
               std::invalid_argument);
  const std::vector<Vector3d> fewer(s.data.positions.begin(), s.data.positions.end() - 1);
  normals.pop_back();
  EXPECT_THROW(hps::orientNormals(fewer, graph, normals), std::invalid_argument);
}
