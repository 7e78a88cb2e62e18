#include <pcl_hierarchical_seg/core/dataset_readers.h>
#include <pcl_hierarchical_seg/core/geometric_refinement.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

namespace hps {

DatasetFormatError::DatasetFormatError(const std::string& path, std::size_t line,
                                       const std::string& reason) :
  std::runtime_error(path + ":" + std::to_string(line) + ": " + reason),
  path_(path), line_(line)
{}

namespace {

std::string
readWholeFile(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw DatasetFormatError(path, 0, "cannot open the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad())
    throw DatasetFormatError(path, 0, "read error");
  return ss.str();
}

/// A read position in a whole file's text that knows its line, and throws
/// DatasetFormatError at it. Numbers are parsed with std::from_chars (no locale).
class Cursor
{
public:
  Cursor(std::string path, std::string text) : path_(std::move(path)), text_(std::move(text))
  {}

  [[noreturn]] void
  fail(const std::string& reason) const
  {
    throw DatasetFormatError(path_, line_, reason);
  }
  [[noreturn]] void
  failAt(std::size_t line, const std::string& reason) const
  {
    throw DatasetFormatError(path_, line, reason);
  }
  std::size_t
  line() const
  {
    return line_;
  }
  const std::string&
  path() const
  {
    return path_;
  }

  /// Skips blanks; with `newlines` also line breaks (counting them).
  void
  skipSpace(bool newlines = true)
  {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') {
        if (!newlines)
          return;
        ++line_;
      } else if (c != ' ' && c != '\t' && c != '\r' && c != '\f' && c != '\v')
        return;
      ++pos_;
    }
  }
  bool
  atEnd()
  {
    skipSpace();
    return pos_ >= text_.size();
  }
  /// The next character after blanks (0 at the end of the text), not consumed.
  char
  peek(bool newlines = true)
  {
    skipSpace(newlines);
    return pos_ < text_.size() ? text_[pos_] : '\0';
  }
  bool
  accept(const char* token, bool newlines = true)
  {
    skipSpace(newlines);
    const std::size_t n = std::char_traits<char>::length(token);
    if (text_.compare(pos_, n, token) != 0)
      return false;
    pos_ += n;
    return true;
  }
  void
  expect(const char* token, const char* where, bool newlines = true)
  {
    if (!accept(token, newlines))
      fail(std::string("expected '") + token + "' " + where + ", found " + found());
  }
  double
  number(const char* what, bool newlines = true)
  {
    skipSpace(newlines);
    const char* begin = text_.data() + pos_;
    const char* end = text_.data() + text_.size();
    // from_chars does not take a leading '+'.
    const char* start = (begin < end && *begin == '+') ? begin + 1 : begin;
    double value = 0;
    const auto [ptr, ec] = std::from_chars(start, end, value);
    if (ec != std::errc() || ptr == start)
      fail(std::string("expected ") + what + ", found " + found());
    if (!std::isfinite(value))
      fail(std::string(what) + " is not finite");
    pos_ = static_cast<std::size_t>(ptr - text_.data());
    return value;
  }
  long long
  integer(const char* what, bool newlines = true)
  {
    skipSpace(newlines);
    const char* begin = text_.data() + pos_;
    const char* end = text_.data() + text_.size();
    long long value = 0;
    const auto [ptr, ec] = std::from_chars(begin, end, value);
    if (ec != std::errc() || ptr == begin)
      fail(std::string("expected ") + what + ", found " + found());
    pos_ = static_cast<std::size_t>(ptr - text_.data());
    return value;
  }
  /// Letters only.
  std::string
  word(const char* what)
  {
    skipSpace();
    const std::size_t start = pos_;
    while (pos_ < text_.size() && std::isalpha(static_cast<unsigned char>(text_[pos_])))
      ++pos_;
    if (pos_ == start)
      fail(std::string("expected ") + what + ", found " + found());
    return text_.substr(start, pos_ - start);
  }
  /// Requires the end of the current line (blanks allowed) or of the text.
  void
  endOfLine(const char* after)
  {
    skipSpace(false);
    if (pos_ < text_.size() && text_[pos_] != '\n')
      fail(std::string("unexpected ") + found() + " after " + after);
  }

  /// A short quote of what is at the cursor, for messages.
  std::string
  found() const
  {
    if (pos_ >= text_.size())
      return "the end of the file";
    if (text_[pos_] == '\n')
      return "the end of the line";
    std::size_t n = 0;
    while (n < 16 && pos_ + n < text_.size() && text_[pos_ + n] != '\n' &&
           text_[pos_ + n] != '\r')
      ++n;
    return "'" + text_.substr(pos_, n) + "'";
  }

private:
  std::string path_;
  std::string text_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

/// A unit vector from three values, or an error naming it.
Eigen::Vector3d
unitVector(const Cursor& c, std::size_t line, const double* v, const char* what)
{
  const Eigen::Vector3d d(v[0], v[1], v[2]);
  const double n = d.norm();
  if (!(n > 1e-12))
    c.failAt(line, std::string(what) + " is the zero vector");
  return d / n;
}

void
requirePositive(const Cursor& c, std::size_t line, double value, const char* what)
{
  if (!(value > 0))
    c.failAt(line, std::string(what) + " must be > 0, is " + std::to_string(value));
}

/// `PrimitiveK` then `:=` and `[`; returns K.
int
primitiveHeader(Cursor& c)
{
  c.expect("Primitive", "at the start of a statement");
  const long long id = c.integer("the primitive number after 'Primitive'", false);
  if (id < 0 || id > 1000000000)
    c.fail("primitive number " + std::to_string(id) + " out of range");
  c.expect(":=", "after the primitive name");
  c.expect("[", "after ':='");
  return static_cast<int>(id);
}

std::string
joinPath(const std::string& dir, const std::string& file)
{
  return (std::filesystem::path(dir) / file).string();
}

std::vector<Eigen::Vector3d>
readFit4CadPoints(const std::string& path)
{
  Cursor c(path, readWholeFile(path));
  c.expect("Points", "at the start of the file");
  c.expect(":=", "after 'Points'");
  c.expect("[", "after 'Points:='");
  std::vector<Eigen::Vector3d> points;
  if (!c.accept("]")) {
    for (;;) {
      c.expect("[", "at the start of a point");
      Eigen::Vector3d p;
      p.x() = c.number("the x coordinate");
      c.expect(",", "after the x coordinate");
      p.y() = c.number("the y coordinate");
      c.expect(",", "after the y coordinate");
      p.z() = c.number("the z coordinate");
      c.expect("]", "after the z coordinate");
      points.push_back(p);
      // A comma may also follow the last point.
      const bool comma = c.accept(",");
      if (c.accept("]"))
        break;
      if (!comma)
        c.expect(",", "between points");
    }
  }
  c.expect(";", "after the closing ']'");
  if (!c.atEnd())
    c.fail("unexpected " + c.found() + " after 'Points:=[...];'");
  return points;
}

/// K -> 0-based indices (ascending, unique) from a `_primitives.txt` file.
std::map<int, std::pair<std::vector<PointIndex>, std::size_t>>
readFit4CadMembership(const std::string& path, std::size_t point_count)
{
  Cursor c(path, readWholeFile(path));
  std::map<int, std::pair<std::vector<PointIndex>, std::size_t>> out;
  while (!c.atEnd()) {
    const std::size_t line = c.line();
    const int id = primitiveHeader(c);
    std::vector<PointIndex> indices;
    while (!c.accept("]")) {
      const long long i = c.integer("a point index or ']'");
      if (i < 1 || static_cast<unsigned long long>(i) > point_count)
        c.fail("point index " + std::to_string(i) + " outside 1.." +
               std::to_string(point_count) + " (indices are 1-based)");
      indices.push_back(static_cast<PointIndex>(i - 1));
    }
    c.expect(";", "after the closing ']'");
    std::sort(indices.begin(), indices.end());
    indices.erase(std::unique(indices.begin(), indices.end()), indices.end());
    if (!out.emplace(id, std::make_pair(std::move(indices), line)).second)
      c.failAt(line, "Primitive" + std::to_string(id) + " is listed twice");
  }
  return out;
}

struct ImplicitEntry
{
  std::string type_name;
  PrimitiveType type;
  std::vector<double> coefficients;
  std::size_t line;
};

std::map<int, ImplicitEntry>
readFit4CadImplicit(const std::string& path)
{
  Cursor c(path, readWholeFile(path));
  std::map<int, ImplicitEntry> out;
  while (!c.atEnd()) {
    ImplicitEntry e;
    e.line = c.line();
    const int id = primitiveHeader(c);
    e.type_name = c.word("a primitive type");
    std::string lower = e.type_name;
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    const std::optional<PrimitiveType> type = primitiveTypeFromString(lower);
    if (!type)
      c.fail("unknown primitive type '" + e.type_name + "'");
    e.type = *type;
    c.expect(",", "after the type");
    c.expect("[", "before the coefficients");
    while (!c.accept("]")) {
      e.coefficients.push_back(c.number("a coefficient or ']'"));
      c.accept(","); // tolerated between coefficients
    }
    c.expect("]", "after the coefficients");
    c.expect(";", "after the closing ']'");
    // Plane a b c d; the quadrics (sphere, cylinder, cone) 10; the torus quartic 35.
    const std::size_t wanted = e.type == PrimitiveType::Plane   ? 4
                               : e.type == PrimitiveType::Torus ? 35
                                                                : 10;
    if (e.coefficients.size() != wanted)
      c.failAt(e.line, "a " + lower + " needs " + std::to_string(wanted) +
                           " coefficients, found " + std::to_string(e.coefficients.size()));
    const std::size_t line = e.line;
    if (!out.emplace(id, std::move(e)).second)
      c.failAt(line, "Primitive" + std::to_string(id) + " is listed twice");
  }
  return out;
}

/// The number n of "PCn", or -1.
long long
fit4CadNumber(const std::string& name)
{
  if (name.size() < 3 || name.compare(0, 2, "PC") != 0)
    return -1;
  long long n = 0;
  const auto [ptr, ec] = std::from_chars(name.data() + 2, name.data() + name.size(), n);
  return (ec == std::errc() && ptr == name.data() + name.size()) ? n : -1;
}

void
requireDirectory(const std::string& dir)
{
  if (!std::filesystem::is_directory(dir))
    throw DatasetFormatError(dir, 0, "not a directory");
}

} // namespace

std::vector<Eigen::Vector3d>
readShrecCloud(const std::string& path)
{
  Cursor c(path, readWholeFile(path));
  std::vector<Eigen::Vector3d> points;
  while (!c.atEnd()) {
    Eigen::Vector3d p;
    p.x() = c.number("the x coordinate", false);
    c.expect(",", "after the x coordinate", false);
    p.y() = c.number("the y coordinate", false);
    c.expect(",", "after the y coordinate", false);
    p.z() = c.number("the z coordinate", false);
    c.endOfLine("the z coordinate");
    points.push_back(p);
  }
  if (points.empty())
    throw DatasetFormatError(path, 0, "no points");
  return points;
}

ShrecGroundTruth
readShrecGroundTruth(const std::string& path, const std::vector<Eigen::Vector3d>* cloud)
{
  Cursor c(path, readWholeFile(path));
  if (c.atEnd())
    throw DatasetFormatError(path, 0, "empty file");
  const std::size_t code_line = c.line();
  const double code_value = c.number("the type code");
  c.endOfLine("the type code");
  static const std::size_t kValues[] = { 0, 6, 7, 4, 7, 8 };
  if (code_value != std::floor(code_value) || code_value < 1 || code_value > 5)
    c.failAt(code_line, "type code must be 1 (plane), 2 (cylinder), 3 (sphere), 4 (cone) or "
                        "5 (torus), is " +
                            std::to_string(code_value));
  ShrecGroundTruth gt;
  gt.shrec_code = static_cast<int>(code_value);
  std::vector<double> v;
  std::vector<std::size_t> lines;
  while (!c.atEnd()) {
    lines.push_back(c.line());
    v.push_back(c.number("a value"));
    c.endOfLine("a value");
  }
  if (v.size() != kValues[gt.shrec_code])
    c.failAt(lines.empty() ? code_line : lines.back(),
             "type " + std::to_string(gt.shrec_code) + " needs " +
                 std::to_string(kValues[gt.shrec_code]) + " values after the code, found " +
                 std::to_string(v.size()));
  switch (gt.shrec_code) {
  case 1: {
    Plane plane;
    plane.normal = unitVector(c, lines[0], &v[0], "the plane normal");
    plane.d = -plane.normal.dot(Eigen::Vector3d(v[3], v[4], v[5]));
    gt.primitive = plane;
    break;
  }
  case 2: {
    Cylinder cylinder;
    requirePositive(c, lines[0], v[0], "the cylinder radius");
    cylinder.radius = v[0];
    cylinder.axis_dir = unitVector(c, lines[1], &v[1], "the cylinder axis");
    cylinder.axis_point = Eigen::Vector3d(v[4], v[5], v[6]);
    gt.primitive = cylinder;
    break;
  }
  case 3: {
    Sphere sphere;
    requirePositive(c, lines[0], v[0], "the sphere radius");
    sphere.radius = v[0];
    sphere.center = Eigen::Vector3d(v[1], v[2], v[3]);
    gt.primitive = sphere;
    break;
  }
  case 4: {
    Cone cone;
    if (!(v[0] > 0 && v[0] < 1.5707963267948966))
      c.failAt(lines[0],
               "the cone half-angle must be in (0, pi/2) radians, is " + std::to_string(v[0]));
    cone.half_angle = v[0];
    cone.axis_dir = unitVector(c, lines[1], &v[1], "the cone axis");
    cone.apex = Eigen::Vector3d(v[4], v[5], v[6]);
    if (cloud && !cloud->empty()) {
      double h = 0;
      for (const Eigen::Vector3d& p : *cloud)
        h += (p - cone.apex).dot(cone.axis_dir);
      if (h < 0)
        cone.axis_dir = -cone.axis_dir;
    }
    gt.primitive = cone;
    break;
  }
  default: {
    Torus torus;
    requirePositive(c, lines[0], v[0], "the torus major radius");
    requirePositive(c, lines[1], v[1], "the torus minor radius");
    torus.major_radius = v[0];
    torus.minor_radius = v[1];
    torus.axis_dir = unitVector(c, lines[2], &v[2], "the torus axis");
    torus.center = Eigen::Vector3d(v[5], v[6], v[7]);
    gt.primitive = torus;
    break;
  }
  }
  gt.type = typeOf(gt.primitive);
  return gt;
}

namespace {
double
lineAngle(const Eigen::Vector3d& a, const Eigen::Vector3d& b)
{
  // atan2 of sine and cosine: acos loses half the digits near 0.
  const Eigen::Vector3d u = a.normalized(), v = b.normalized();
  return std::atan2(u.cross(v).norm(), std::abs(u.dot(v)));
}

double
relativeError(double value, double truth)
{
  return std::abs(value - truth) / std::abs(truth);
}

/// The point of the line through q with unit direction d nearest to p.
Eigen::Vector3d
nearestOnLine(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& d)
{
  return q + (p - q).dot(d) * d;
}
} // namespace

ParameterErrors
parameterErrors(const Primitive& fitted, const Primitive& truth, double diagonal,
                const Eigen::Vector3d& reference)
{
  if (fitted.index() != truth.index())
    throw std::invalid_argument(std::string("parameterErrors: a ") + toString(typeOf(fitted)) +
                                " compared with a " + toString(typeOf(truth)));
  if (!(diagonal > 0))
    throw std::invalid_argument("parameterErrors: the diagonal must be > 0");
  ParameterErrors e;
  switch (typeOf(truth)) {
  case PrimitiveType::Plane: {
    const Plane& f = std::get<Plane>(fitted);
    const Plane& t = std::get<Plane>(truth);
    e.axis_angle = lineAngle(f.normal, t.normal);
    e.position = f.distance(t.project(reference)) / diagonal;
    break;
  }
  case PrimitiveType::Sphere: {
    const Sphere& f = std::get<Sphere>(fitted);
    const Sphere& t = std::get<Sphere>(truth);
    e.radius = relativeError(f.radius, t.radius);
    e.position = (f.center - t.center).norm() / diagonal;
    break;
  }
  case PrimitiveType::Cylinder: {
    const Cylinder& f = std::get<Cylinder>(fitted);
    const Cylinder& t = std::get<Cylinder>(truth);
    e.radius = relativeError(f.radius, t.radius);
    e.axis_angle = lineAngle(f.axis_dir, t.axis_dir);
    const Eigen::Vector3d on_truth = nearestOnLine(reference, t.axis_point, t.axis_dir);
    e.position =
        (on_truth - nearestOnLine(on_truth, f.axis_point, f.axis_dir)).norm() / diagonal;
    break;
  }
  case PrimitiveType::Cone: {
    const Cone& f = std::get<Cone>(fitted);
    const Cone& t = std::get<Cone>(truth);
    e.axis_angle = lineAngle(f.axis_dir, t.axis_dir);
    e.position = (f.apex - t.apex).norm() / diagonal;
    e.half_angle = std::abs(f.half_angle - t.half_angle);
    break;
  }
  case PrimitiveType::Torus: {
    const Torus& f = std::get<Torus>(fitted);
    const Torus& t = std::get<Torus>(truth);
    e.radius = relativeError(f.major_radius, t.major_radius);
    e.minor_radius = relativeError(f.minor_radius, t.minor_radius);
    e.axis_angle = lineAngle(f.axis_dir, t.axis_dir);
    e.position = (f.center - t.center).norm() / diagonal;
    break;
  }
  }
  return e;
}

SinglePrimitiveFit
fitSinglePrimitive(const std::vector<Eigen::Vector3d>& cloud, const Primitive& truth,
                   const SegmentationParameters& params)
{
  if (cloud.empty())
    throw std::invalid_argument("fitSinglePrimitive: the cloud is empty");
  SinglePrimitiveFit out;
  const NormalisedFrame frame = NormalisedFrame::of(cloud);
  out.diagonal = frame.scale;
  std::vector<Eigen::Vector3d> framed(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    framed[i] = frame.toFrame(cloud[i]);
    out.centroid += cloud[i];
  }
  out.centroid /= static_cast<double>(cloud.size());
  const KnnTable table =
      computeKnnTable(framed, knnColumns(params), params.threads);
  const PointGeometry geometry = computePointGeometry(std::move(framed), frame, table, params);
  const PointSubset all = PointSubset::all(geometry.data);

  Primitive fitted;
  out.status = fitPrimitive(typeOf(truth), all, fitted);
  if (out.status == FitStatus::Ok) {
    out.closed_form_errors =
        parameterErrors(frame.toInput(fitted), truth, out.diagonal, out.centroid);
    refineGeometrically(fitted, all);
    out.fitted = frame.toInput(fitted);
    out.errors = parameterErrors(out.fitted, truth, out.diagonal, out.centroid);
  }
  // The options segmentTree() fits every segment with.
  out.selected = fitSegment(all, segmentFitOptions(params));
  if (out.selected.ok()) {
    out.selected.primitive = frame.toInput(out.selected.primitive);
    out.selected.residual = frame.residualToInput(out.selected.residual);
  }
  return out;
}

std::vector<int>
listShrecClouds(const std::string& dir)
{
  requireDirectory(dir);
  std::vector<int> ids;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    const std::string prefix = "pointCloud", suffix = ".txt";
    if (name.size() <= prefix.size() + suffix.size() ||
        name.compare(0, prefix.size(), prefix) ||
        name.compare(name.size() - suffix.size(), suffix.size(), suffix))
      continue;
    const std::string digits =
        name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
    int id = 0;
    const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), id);
    if (ec != std::errc() || ptr != digits.data() + digits.size())
      continue;
    if (std::filesystem::is_regular_file(joinPath(dir, "GT" + name)))
      ids.push_back(id);
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

std::vector<LabelledSegment>
Fit4CadCloud::groundTruth() const
{
  std::vector<LabelledSegment> out;
  out.reserve(primitives.size());
  for (const Fit4CadPrimitive& p : primitives)
    out.push_back(p.segment);
  return out;
}

namespace {
/// Same coefficients up to a non-zero factor (either sign).
bool
sameImplicitSurface(const std::vector<double>& a, const std::vector<double>& b)
{
  if (a.size() != b.size() || a.empty())
    return false;
  const Eigen::Map<const Eigen::VectorXd> x(a.data(), static_cast<Eigen::Index>(a.size()));
  const Eigen::Map<const Eigen::VectorXd> y(b.data(), static_cast<Eigen::Index>(b.size()));
  const double nx = x.norm(), ny = y.norm();
  if (!(nx > 0 && ny > 0))
    return false;
  const double d = std::min((x / nx - y / ny).norm(), (x / nx + y / ny).norm());
  return d < 1e-6;
}

bool
withinGap(const std::vector<Eigen::Vector3d>& points, const std::vector<PointIndex>& a,
          const std::vector<PointIndex>& b, double max_gap)
{
  const double g2 = max_gap * max_gap;
  for (PointIndex i : a)
    for (PointIndex j : b)
      if ((points[i] - points[j]).squaredNorm() <= g2)
        return true;
  return false;
}

std::size_t
findRoot(std::vector<std::size_t>& parent, std::size_t i)
{
  while (parent[i] != i)
    i = parent[i] = parent[parent[i]];
  return i;
}
} // namespace

std::vector<LabelledSegment>
joinSplitFaces(const Fit4CadCloud& cloud, double max_gap)
{
  if (max_gap <= 0 && cloud.points.size() >= 2) {
    const KnnTable table = computeKnnTable(cloud.points, 1);
    std::vector<float> d = table.sq_distances;
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
    max_gap = 3.0 * std::sqrt(static_cast<double>(d[d.size() / 2]));
  }
  const std::vector<Fit4CadPrimitive>& prims = cloud.primitives;
  std::vector<std::size_t> parent(prims.size());
  for (std::size_t i = 0; i < parent.size(); ++i)
    parent[i] = i;
  for (std::size_t a = 0; a < prims.size(); ++a)
    for (std::size_t b = a + 1; b < prims.size(); ++b)
      if (prims[a].segment.type == prims[b].segment.type &&
          findRoot(parent, a) != findRoot(parent, b) &&
          sameImplicitSurface(prims[a].coefficients, prims[b].coefficients) &&
          withinGap(cloud.points, prims[a].segment.points, prims[b].segment.points, max_gap))
        parent[findRoot(parent, b)] = findRoot(parent, a);
  std::vector<LabelledSegment> out;
  std::vector<std::size_t> slot(prims.size(), prims.size());
  for (std::size_t i = 0; i < prims.size(); ++i) {
    const std::size_t root = findRoot(parent, i);
    if (slot[root] == prims.size()) {
      slot[root] = out.size();
      out.push_back(LabelledSegment{ {}, prims[i].segment.type });
    }
    std::vector<PointIndex>& pts = out[slot[root]].points;
    pts.insert(pts.end(), prims[i].segment.points.begin(), prims[i].segment.points.end());
  }
  for (LabelledSegment& s : out) {
    std::sort(s.points.begin(), s.points.end());
    s.points.erase(std::unique(s.points.begin(), s.points.end()), s.points.end());
  }
  return out;
}

Fit4CadCloud
readFit4Cad(const std::string& dir, const std::string& name)
{
  Fit4CadCloud cloud;
  cloud.name = name;
  cloud.points = readFit4CadPoints(joinPath(dir, name + ".txt"));
  const std::string membership_path = joinPath(dir, name + "_primitives.txt");
  const std::string implicit_path = joinPath(dir, name + "_implicit.txt");
  auto membership = readFit4CadMembership(membership_path, cloud.points.size());
  auto implicit = readFit4CadImplicit(implicit_path);
  for (const auto& [id, entry] : implicit)
    if (!membership.count(id))
      throw DatasetFormatError(implicit_path, entry.line,
                               "Primitive" + std::to_string(id) + " has no points in " +
                                   membership_path);
  for (auto& [id, entry] : membership) {
    const auto it = implicit.find(id);
    if (it == implicit.end())
      throw DatasetFormatError(membership_path, entry.second,
                               "Primitive" + std::to_string(id) + " has no type in " +
                                   implicit_path);
    Fit4CadPrimitive p;
    p.id = id;
    p.type_name = it->second.type_name;
    p.segment.type = it->second.type;
    p.segment.points = std::move(entry.first);
    p.coefficients = std::move(it->second.coefficients);
    cloud.primitives.push_back(std::move(p));
  }
  return cloud;
}

std::vector<std::string>
listFit4CadClouds(const std::string& dir)
{
  requireDirectory(dir);
  std::vector<std::pair<long long, std::string>> found;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".txt")
      continue;
    const std::string name = entry.path().stem().string();
    const long long n = fit4CadNumber(name);
    if (n >= 0 && std::filesystem::is_regular_file(joinPath(dir, name + "_primitives.txt")) &&
        std::filesystem::is_regular_file(joinPath(dir, name + "_implicit.txt")))
      found.emplace_back(n, name);
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> names;
  for (auto& f : found)
    names.push_back(std::move(f.second));
  return names;
}

} // namespace hps
