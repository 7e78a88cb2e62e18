#include <pcl_hierarchical_seg/core/dataset_readers.h>
#include <pcl_hierarchical_seg/core/mesh_sampling.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <random>
#include <stdexcept>

namespace hps {

namespace {

/// The lines of an OFF file that carry data: comments (`#` to the end of the line) and blank
/// lines skipped, each cut into its whitespace-separated tokens.
class OffLines
{
public:
  explicit OffLines(const std::string& path) : path_(path), in_(path)
  {
    if (!in_)
      throw DatasetFormatError(path, 0, "cannot open the file");
  }

  /// The next line's tokens; false at the end of the file.
  bool
  next(std::vector<std::string>& tokens)
  {
    std::string text;
    while (std::getline(in_, text)) {
      ++line_;
      const std::size_t hash = text.find('#');
      if (hash != std::string::npos)
        text.resize(hash);
      tokens.clear();
      std::size_t at = 0;
      while ((at = text.find_first_not_of(" \t\r\f\v", at)) != std::string::npos) {
        const std::size_t end = text.find_first_of(" \t\r\f\v", at);
        tokens.push_back(text.substr(at, end - at));
        at = end;
      }
      if (!tokens.empty())
        return true;
    }
    if (in_.bad())
      fail("read error");
    return false;
  }

  void
  require(std::vector<std::string>& tokens, const std::string& what)
  {
    if (!next(tokens))
      throw DatasetFormatError(path_, line_, "the file ends before " + what);
  }

  template <typename Number>
  Number
  number(const std::string& token, const std::string& what) const
  {
    Number value{};
    const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (error != std::errc() || end != token.data() + token.size())
      fail("'" + token + "' is not " + what);
    return value;
  }

  [[noreturn]] void
  fail(const std::string& reason) const
  {
    throw DatasetFormatError(path_, line_, reason);
  }

private:
  std::string path_;
  std::ifstream in_;
  std::size_t line_ = 0;
};

/// A uniform double in [0, 1) from 53 random bits (std::uniform_real_distribution's
/// mapping is the library's own).
double
unitInterval(std::mt19937_64& rng)
{
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

double
triangleArea(const TriangleMesh& mesh, const Eigen::Vector3i& t)
{
  const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
  return 0.5 * (mesh.vertices[static_cast<std::size_t>(t[1])] - a)
                   .cross(mesh.vertices[static_cast<std::size_t>(t[2])] - a)
                   .norm();
}

} // namespace

void
appendPolygonFan(const std::vector<int>& corners, TriangleMesh& mesh)
{
  for (std::size_t c = 1; c + 1 < corners.size(); ++c)
    mesh.triangles.emplace_back(corners[0], corners[c], corners[c + 1]);
}

TriangleMesh
readOffMesh(const std::string& path)
{
  OffLines lines(path);
  std::vector<std::string> tokens;
  lines.require(tokens, "the OFF header");
  // "OFF" may share its line with the counts.
  if (tokens[0] != "OFF")
    lines.fail("not an OFF file (the first word is '" + tokens[0] + "', not 'OFF')");
  tokens.erase(tokens.begin());
  if (tokens.empty())
    lines.require(tokens, "the vertex and face counts");
  if (tokens.size() < 2)
    lines.fail("the counts line needs the vertex and the face count");
  const auto vertex_count = lines.number<std::size_t>(tokens[0], "a vertex count");
  const auto face_count = lines.number<std::size_t>(tokens[1], "a face count");
  TriangleMesh mesh;
  mesh.vertices.reserve(vertex_count);
  for (std::size_t v = 0; v < vertex_count; ++v) {
    lines.require(tokens,
                  "vertex " + std::to_string(v + 1) + " of " + std::to_string(vertex_count));
    if (tokens.size() < 3)
      lines.fail("a vertex needs three coordinates");
    Eigen::Vector3d p;
    for (int c = 0; c < 3; ++c)
      p[c] = lines.number<double>(tokens[static_cast<std::size_t>(c)], "a coordinate");
    if (!p.allFinite())
      lines.fail("a vertex coordinate is not finite");
    mesh.vertices.push_back(p);
  }
  for (std::size_t f = 0; f < face_count; ++f) {
    lines.require(tokens,
                  "face " + std::to_string(f + 1) + " of " + std::to_string(face_count));
    const auto n = lines.number<std::size_t>(tokens[0], "a polygon's vertex count");
    if (n < 3 || tokens.size() < n + 1)
      lines.fail("a face needs at least three vertex indices, as many as its count says");
    std::vector<int> corner(n);
    for (std::size_t c = 0; c < n; ++c) {
      const auto index = lines.number<std::size_t>(tokens[c + 1], "a vertex index");
      if (index >= vertex_count)
        lines.fail("vertex index " + tokens[c + 1] + " is out of range (" +
                   std::to_string(vertex_count) + " vertices)");
      corner[c] = static_cast<int>(index);
    }
    appendPolygonFan(corner, mesh);
  }
  return mesh;
}

namespace {

/// The running sums of the triangles' areas, after the checks requireSampleableMesh names.
std::vector<double>
cumulativeAreas(const TriangleMesh& mesh)
{
  for (const Eigen::Vector3d& v : mesh.vertices)
    if (!v.allFinite())
      throw std::invalid_argument("sampleMeshSurface: a vertex is not finite");
  std::vector<double> cumulative(mesh.triangles.size());
  double total = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int c = 0; c < 3; ++c)
      if (mesh.triangles[t][c] < 0 ||
          static_cast<std::size_t>(mesh.triangles[t][c]) >= mesh.vertices.size())
        throw std::invalid_argument(
            "sampleMeshSurface: a triangle's vertex index is out of range");
    cumulative[t] = total += triangleArea(mesh, mesh.triangles[t]);
  }
  if (!(total > 0) || !std::isfinite(total))
    throw std::invalid_argument("sampleMeshSurface: the mesh has no area to sample");
  return cumulative;
}

} // namespace

void
requireSampleableMesh(const TriangleMesh& mesh)
{
  cumulativeAreas(mesh);
}

std::vector<Eigen::Vector3d>
sampleMeshSurface(const TriangleMesh& mesh, std::size_t count, std::uint64_t seed,
                  std::vector<std::uint32_t>* triangle_of)
{
  const std::vector<double> cumulative = cumulativeAreas(mesh); // checked once, summed once
  const double total = cumulative.back();
  std::mt19937_64 rng(seed);
  std::vector<Eigen::Vector3d> points;
  points.reserve(count);
  if (triangle_of)
    triangle_of->clear();
  for (std::size_t i = 0; i < count; ++i) {
    // The first triangle whose cumulative area exceeds the draw: degenerate ones (zero
    // area) never do.
    const double at = unitInterval(rng) * total;
    const std::size_t t = std::min<std::size_t>(
        static_cast<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), at) -
                                 cumulative.begin()),
        cumulative.size() - 1);
    // Uniform in the triangle: the square root folds the unit square onto it evenly.
    const double r = std::sqrt(unitInterval(rng)), s = unitInterval(rng);
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(tri[0])];
    const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(tri[1])];
    const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(tri[2])];
    points.push_back((1 - r) * a + r * (1 - s) * b + r * s * c);
    if (triangle_of)
      triangle_of->push_back(static_cast<std::uint32_t>(t));
  }
  return points;
}

} // namespace hps
