#include <pcl_hierarchical_seg/io/cloud_io.h>
#include <pcl_hierarchical_seg/segmentation_result.h>

#include <pcl/PCLPointCloud2.h>
#include <pcl/common/point_tests.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string_view>

namespace hps {

namespace {

namespace fs = std::filesystem;

/// The longest header line we accept: a PCD or PLY header line is short; a longer "line" is
/// binary data, and reading on would only waste memory.
constexpr std::size_t kMaxHeaderLine = 1 << 16;
/// The most header lines we read before deciding there is no end of header.
constexpr std::size_t kMaxHeaderLines = 10000;

[[noreturn]] void
fail(const std::string& path, const std::string& problem)
{
  throw FileError(path, problem);
}

/// PCL reports its problems through its console; ours go into the FileError instead.
class SilencePclConsole
{
public:
  SilencePclConsole() : saved_(pcl::console::getVerbosityLevel())
  {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  }
  ~SilencePclConsole()
  {
    pcl::console::setVerbosityLevel(saved_);
  }
  SilencePclConsole(const SilencePclConsole&) = delete;
  SilencePclConsole&
  operator=(const SilencePclConsole&) = delete;

private:
  pcl::console::VERBOSITY_LEVEL saved_;
};

/// The whole file as bytes.
std::string
readFile(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
    fail(path, "cannot open the file");
  std::string bytes;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0)
    fail(path, "cannot read the file");
  bytes.resize(static_cast<std::size_t>(size));
  in.seekg(0, std::ios::beg);
  if (size > 0 && !in.read(&bytes[0], size))
    fail(path, "cannot read the file");
  return bytes;
}

// ---- text scanning -----------------------------------------------------------------------

/// Splits text into lines ('\n', with a trailing '\r' removed), counting them from 1.
class LineScanner
{
public:
  LineScanner(std::string_view text, std::size_t first_line_number = 1) :
    text_(text), next_number_(first_line_number)
  {}
  /// The next line; false at the end of the text.
  bool
  next(std::string_view& line)
  {
    if (pos_ >= text_.size())
      return false;
    std::size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos)
      end = text_.size();
    line = text_.substr(pos_, end - pos_);
    if (!line.empty() && line.back() == '\r')
      line.remove_suffix(1);
    terminated_ = end < text_.size();
    pos_ = end + 1;
    number_ = next_number_++;
    return true;
  }
  std::size_t
  lineNumber() const
  {
    return number_;
  }
  /// Whether the last line ended with '\n' (a file cut short ends in an open line).
  bool
  terminated() const
  {
    return terminated_;
  }

private:
  std::string_view text_;
  bool terminated_ = true;
  std::size_t pos_ = 0;
  std::size_t next_number_;
  std::size_t number_ = 0;
};

bool
isBlank(char c)
{
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

/// The values of a line: separated by blanks, and also by commas when `commas` is set
/// (then "1,,2" has an empty value, reported as such). Returns an error text or "".
std::string
splitValues(std::string_view line, bool commas, std::vector<std::string_view>& values)
{
  values.clear();
  std::size_t i = 0;
  const std::size_t n = line.size();
  bool expect_value = false; // after a comma
  while (true) {
    while (i < n && isBlank(line[i]))
      ++i;
    if (i >= n) {
      if (expect_value)
        return "a comma with no value after it";
      return "";
    }
    if (commas && line[i] == ',') {
      if (values.empty() || expect_value)
        return "a comma with no value before it";
      expect_value = true;
      ++i;
      continue;
    }
    const std::size_t start = i;
    while (i < n && !isBlank(line[i]) && !(commas && line[i] == ','))
      ++i;
    values.push_back(line.substr(start, i - start));
    expect_value = false;
  }
}

/// Strict number parsing of a whole token (a leading '+' allowed; "nan" and "inf" too).
bool
parseNumber(std::string_view token, double& value)
{
  if (!token.empty() && token.front() == '+')
    token.remove_prefix(1);
  if (token.empty())
    return false;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec == std::errc::result_out_of_range) {
    value = (token.front() == '-') ? -std::numeric_limits<double>::infinity()
                                   : std::numeric_limits<double>::infinity();
    return end == token.data() + token.size();
  }
  return ec == std::errc() && end == token.data() + token.size();
}

/// "1 value", "3 values".
std::string
valueCount(std::size_t n)
{
  return std::to_string(n) + (n == 1 ? " value" : " values");
}

std::string
quote(std::string_view token)
{
  constexpr std::size_t kMax = 40;
  std::string t(token.substr(0, kMax));
  if (token.size() > kMax)
    t += "...";
  return "'" + t + "'";
}

/// A float coordinate of a finite value that float cannot hold is an error, not an infinity.
float
toFloat(double value, const std::string& path, const std::string& where)
{
  if (std::isfinite(value) && std::abs(value) > std::numeric_limits<float>::max())
    fail(path, where + "value " + std::to_string(value) + " is out of the float range");
  return static_cast<float>(value);
}

// ---- the result --------------------------------------------------------------------------

/// Accumulates points (x y z and optional normals) into a LoadedCloud.
class CloudBuilder
{
public:
  CloudBuilder(const std::string& path, bool with_normals, std::size_t reserve) : path_(path)
  {
    cloud_.points.reset(new pcl::PointCloud<pcl::PointXYZ>);
    cloud_.points->reserve(reserve);
    if (with_normals) {
      cloud_.normals.reset(new pcl::PointCloud<pcl::Normal>);
      cloud_.normals->reserve(reserve);
    }
  }
  /// `where` prefixes a range error ("line 7: ").
  void
  add(const double* xyz, const double* normal, const std::string& where = "")
  {
    pcl::PointXYZ p;
    p.x = toFloat(xyz[0], path_, where);
    p.y = toFloat(xyz[1], path_, where);
    p.z = toFloat(xyz[2], path_, where);
    cloud_.points->push_back(p);
    if (cloud_.normals) {
      pcl::Normal n;
      n.normal_x = toFloat(normal[0], path_, where);
      n.normal_y = toFloat(normal[1], path_, where);
      n.normal_z = toFloat(normal[2], path_, where);
      n.curvature = 0;
      cloud_.normals->push_back(n);
    }
  }
  /// Checks the cloud, counts its valid points and sets width, height and is_dense.
  LoadedCloud
  finish(std::vector<std::string> fields, std::string format, std::uint32_t width = 0,
         std::uint32_t height = 0)
  {
    pcl::PointCloud<pcl::PointXYZ>& points = *cloud_.points;
    const std::size_t n = points.size();
    if (n == 0)
      fail(path_, "the cloud has no points");
    if (width == 0 || std::size_t{ width } * height != n) {
      width = static_cast<std::uint32_t>(n);
      height = 1;
    }
    points.width = width;
    points.height = height;
    std::size_t valid = 0, valid_normals = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!pcl::isFinite(points[i]))
        continue;
      ++valid;
      if (cloud_.normals) {
        const pcl::Normal& nn = (*cloud_.normals)[i];
        if (std::isfinite(nn.normal_x) && std::isfinite(nn.normal_y) &&
            std::isfinite(nn.normal_z) &&
            (nn.normal_x != 0 || nn.normal_y != 0 || nn.normal_z != 0))
          ++valid_normals;
      }
    }
    if (valid == 0)
      fail(path_, "none of its " + std::to_string(n) + " points has finite x, y and z");
    points.is_dense = valid == n;
    if (cloud_.normals) {
      cloud_.normals->width = width;
      cloud_.normals->height = height;
      cloud_.normals->is_dense = valid_normals == n;
    }
    cloud_.valid_points = valid;
    cloud_.valid_normals = valid_normals;
    cloud_.fields = std::move(fields);
    cloud_.format = std::move(format);
    return std::move(cloud_);
  }

private:
  const std::string& path_;
  LoadedCloud cloud_;
};

/// Which of `names` hold x, y, z and (all three, or none) the normal.
struct ColumnMap
{
  std::array<int, 3> xyz{ -1, -1, -1 };
  std::array<int, 3> normal{ -1, -1, -1 };
  bool
  hasNormals() const
  {
    return normal[0] >= 0 && normal[1] >= 0 && normal[2] >= 0;
  }
};

ColumnMap
mapColumns(const std::vector<std::string>& names)
{
  static const char* const kXyz[] = { "x", "y", "z" };
  static const char* const kNormal[] = { "normal_x", "normal_y", "normal_z" };
  static const char* const kPlyNormal[] = { "nx", "ny", "nz" };
  ColumnMap map;
  for (std::size_t i = 0; i < names.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      if (names[i] == kXyz[c] && map.xyz[c] < 0)
        map.xyz[c] = static_cast<int>(i);
      if ((names[i] == kNormal[c] || names[i] == kPlyNormal[c]) && map.normal[c] < 0)
        map.normal[c] = static_cast<int>(i);
    }
  return map;
}

void
requireXyz(const std::string& path, const ColumnMap& map, const std::string& what)
{
  static const char* const kXyz[] = { "x", "y", "z" };
  for (int c = 0; c < 3; ++c)
    if (map.xyz[c] < 0)
      fail(path, std::string("no ") + what + " '" + kXyz[c] + "' (a cloud needs x, y and z)");
}

// ---- XYZ text ----------------------------------------------------------------------------

LoadedCloud
loadXyz(const std::string& path)
{
  const std::string text = readFile(path);
  LineScanner lines(text);
  std::string_view line;
  std::vector<std::string_view> values;
  std::size_t columns = 0, first_line = 0;
  std::vector<double> numbers; // the whole file, row-major
  while (lines.next(line)) {
    const std::size_t hash = line.find('#');
    if (hash != std::string_view::npos)
      line = line.substr(0, hash);
    const std::string at = "line " + std::to_string(lines.lineNumber()) + ": ";
    const std::string split_error = splitValues(line, true, values);
    if (!split_error.empty())
      fail(path, at + split_error);
    if (values.empty())
      continue;
    if (columns == 0) {
      if (values.size() != 3 && values.size() != 6)
        fail(path,
             at + valueCount(values.size()) + "; expected 3 (x y z) or 6 (x y z nx ny nz)");
      columns = values.size();
      first_line = lines.lineNumber();
      numbers.reserve(columns * (text.size() / (columns * 8) + 1));
    } else if (values.size() != columns) {
      fail(path, at + valueCount(values.size()) + ", but line " + std::to_string(first_line) +
                     " has " + std::to_string(columns));
    }
    for (const std::string_view v : values) {
      double number = 0;
      if (!parseNumber(v, number))
        fail(path, at + quote(v) + " is not a number");
      numbers.push_back(number);
    }
  }
  if (columns == 0)
    fail(path, "the file has no points");
  const std::size_t n = numbers.size() / columns;
  CloudBuilder builder(path, columns == 6, n);
  for (std::size_t i = 0; i < n; ++i)
    builder.add(&numbers[i * columns], columns == 6 ? &numbers[i * columns + 3] : nullptr,
                "point " + std::to_string(i + 1) + ": ");
  std::vector<std::string> fields = { "x", "y", "z" };
  if (columns == 6)
    fields.insert(fields.end(), { "nx", "ny", "nz" });
  return builder.finish(std::move(fields), "xyz");
}

// ---- headers -----------------------------------------------------------------------------

/// Reads the header lines of a PCD or PLY file: lines up to and including the one
/// `is_last` accepts. Returns the lines and the byte offset of the body.
struct HeaderLines
{
  std::vector<std::string> lines; ///< without '\r'
  std::size_t body_offset = 0;
  bool complete = false; ///< whether the last line was found
};

template <typename IsLast>
HeaderLines
readHeaderLines(const std::string& path, const IsLast& is_last)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
    fail(path, "cannot open the file");
  HeaderLines header;
  std::string line;
  std::size_t offset = 0;
  while (header.lines.size() < kMaxHeaderLines) {
    line.clear();
    char c = 0;
    bool newline = false;
    while (in.get(c)) {
      ++offset;
      if (c == '\n') {
        newline = true;
        break;
      }
      if (c == '\0' || line.size() >= kMaxHeaderLine)
        return header; // binary data before the end of the header: not a header
      line.push_back(c);
    }
    if (!newline && line.empty())
      return header; // end of file
    if (!line.empty() && line.back() == '\r')
      line.pop_back();
    header.lines.push_back(line);
    if (is_last(line)) {
      header.complete = true;
      header.body_offset = offset;
      return header;
    }
    if (!newline)
      return header;
  }
  return header;
}

std::vector<std::string>
splitWords(const std::string& line)
{
  std::vector<std::string> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && isBlank(line[i]))
      ++i;
    const std::size_t start = i;
    while (i < line.size() && !isBlank(line[i]))
      ++i;
    if (i > start)
      words.push_back(line.substr(start, i - start));
  }
  return words;
}

bool
parseCount(const std::string& text, std::uint64_t& value)
{
  if (text.empty() || text[0] == '-' || text[0] == '+')
    return false;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc() && end == text.data() + text.size();
}

// ---- PCD ---------------------------------------------------------------------------------

struct PcdField
{
  std::string name;
  std::uint64_t size = 4;
  char type = 'F';
  std::uint64_t count = 1;
};

struct PcdHeader
{
  std::vector<PcdField> fields;
  std::uint64_t width = 0, height = 1, points = 0;
  std::string data; ///< ascii, binary, binary_compressed
  std::size_t body_offset = 0;

  std::uint64_t
  pointStep() const
  {
    std::uint64_t step = 0;
    for (const PcdField& f : fields)
      step += f.size * f.count;
    return step;
  }
};

/// Parses and checks a PCD header the way PCL's reader needs it to be (PCL 1.13's
/// PCDReader would otherwise crash on a file with no header, allocate POINTS x point size
/// bytes before reading anything, or overrun a short binary body).
PcdHeader
parsePcdHeader(const std::string& path, std::uintmax_t file_size)
{
  const HeaderLines lines = readHeaderLines(
      path, [](const std::string& line) { return line.compare(0, 4, "DATA") == 0; });
  PcdHeader h;
  bool have_fields = false, have_size = false, have_type = false, have_width = false,
       have_points = false, have_height = false;
  std::size_t entries = 0;
  for (std::size_t i = 0; i < lines.lines.size(); ++i) {
    const std::vector<std::string> w = splitWords(lines.lines[i]);
    if (w.empty() || w[0][0] == '#')
      continue;
    const std::string at = "PCD header line " + std::to_string(i + 1) + ": ";
    const std::string& key = w[0];
    const std::size_t nvalues = w.size() - 1;
    auto checkCount = [&](const char* what) {
      if (!have_fields)
        fail(path, at + what + " before FIELDS");
      if (nvalues != h.fields.size())
        fail(path, at + std::to_string(nvalues) + " " + what + " values for " +
                       std::to_string(h.fields.size()) + " FIELDS");
    };
    ++entries;
    if (key == "VERSION") {
      continue;
    } else if (key == "FIELDS" || key == "COLUMNS") {
      if (nvalues == 0)
        fail(path, at + "FIELDS lists no field");
      h.fields.assign(nvalues, PcdField());
      for (std::size_t f = 0; f < nvalues; ++f)
        h.fields[f].name = w[f + 1];
      have_fields = true;
    } else if (key == "SIZE") {
      checkCount("SIZE");
      for (std::size_t f = 0; f < nvalues; ++f) {
        std::uint64_t size = 0;
        if (!parseCount(w[f + 1], size) || (size != 1 && size != 2 && size != 4 && size != 8))
          fail(path, at + "SIZE of field '" + h.fields[f].name + "' is " + quote(w[f + 1]) +
                         ", not 1, 2, 4 or 8");
        h.fields[f].size = size;
      }
      have_size = true;
    } else if (key == "TYPE") {
      checkCount("TYPE");
      if (!have_size)
        fail(path, at + "TYPE before SIZE");
      for (std::size_t f = 0; f < nvalues; ++f) {
        const std::string& t = w[f + 1];
        const char type = t.size() == 1 ? t[0] : '?';
        const std::uint64_t size = h.fields[f].size;
        if (!((type == 'I' || type == 'U') || (type == 'F' && (size == 4 || size == 8))))
          fail(path, at + "field '" + h.fields[f].name + "' has TYPE " + quote(t) +
                         " with SIZE " + std::to_string(size) +
                         " (expected I or U, or F with SIZE 4 or 8)");
        h.fields[f].type = type;
      }
      have_type = true;
    } else if (key == "COUNT") {
      checkCount("COUNT");
      if (!have_type)
        fail(path, at + "COUNT before TYPE");
      for (std::size_t f = 0; f < nvalues; ++f) {
        std::uint64_t count = 0;
        if (!parseCount(w[f + 1], count) || count < 1 || count > (1u << 20))
          fail(path, at + "COUNT of field '" + h.fields[f].name + "' is " + quote(w[f + 1]));
        h.fields[f].count = count;
      }
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      std::uint64_t value = 0;
      if (nvalues != 1 || !parseCount(w[1], value))
        fail(path, at + key + " is not a whole number");
      if (key == "WIDTH") {
        h.width = value;
        have_width = true;
      } else if (key == "HEIGHT") {
        h.height = value;
        have_height = true;
      } else {
        h.points = value;
        have_points = true;
      }
    } else if (key == "VIEWPOINT") {
      double v = 0;
      if (nvalues != 7 || !std::all_of(w.begin() + 1, w.end(),
                                       [&](const std::string& s) { return parseNumber(s, v); }))
        fail(path, at + "VIEWPOINT needs 7 numbers (tx ty tz qw qx qy qz)");
    } else if (key == "DATA") {
      if (nvalues != 1 || (w[1] != "ascii" && w[1] != "binary" && w[1] != "binary_compressed"))
        fail(path, at + "DATA is " + (nvalues ? quote(w[1]) : std::string("empty")) +
                       ", not ascii, binary or binary_compressed");
      h.data = w[1];
    } else {
      if (entries == 1)
        fail(path, "not a PCD file (it does not start with a PCD header)");
      fail(path, at + "unknown header entry " + quote(key));
    }
  }
  if (!lines.complete) {
    if (entries == 0 || !have_fields)
      fail(path, "not a PCD file (it does not start with a PCD header)");
    fail(path, "the PCD header has no DATA line (truncated or damaged header)");
  }
  if (!have_fields || !have_size || !have_type)
    fail(path, "the PCD header lacks FIELDS, SIZE or TYPE");
  if (!have_width && !have_points)
    fail(path, "the PCD header gives neither WIDTH nor POINTS");
  if (!have_width)
    h.width = h.points;
  if (!have_height)
    h.height = 1;
  if (!have_points)
    h.points = h.width * h.height;
  if (h.height != 0 && h.width > std::numeric_limits<std::uint32_t>::max() / h.height)
    fail(path, "WIDTH x HEIGHT is too large");
  if (h.width * h.height != h.points)
    fail(path, "WIDTH x HEIGHT (" + std::to_string(h.width) + " x " + std::to_string(h.height) +
                   ") is not POINTS (" + std::to_string(h.points) + ")");
  h.body_offset = lines.body_offset;
  // The body must be able to hold POINTS points, so that a damaged POINTS cannot make the
  // reader allocate gigabytes for a small file.
  const std::uint64_t body = file_size > h.body_offset ? file_size - h.body_offset : 0;
  const std::uint64_t step = h.pointStep();
  if (h.points > 0 && step > std::numeric_limits<std::uint32_t>::max() / h.points)
    fail(path, "POINTS x point size exceeds 4 GB, more than PCL can read");
  if (h.data == "binary" && body < h.points * step)
    fail(path, "truncated: the binary body needs " + std::to_string(h.points * step) +
                   " bytes for " + std::to_string(h.points) + " points, the file has " +
                   std::to_string(body));
  if (h.data == "ascii" && body + 1 < 2 * h.points) // at least a value and a newline each
    fail(path, "truncated: " + std::to_string(body) + " bytes cannot hold " +
                   std::to_string(h.points) + " ASCII points");
  return h;
}

/// A numeric value of a PCD or PCLPointCloud2 field as double.
double
readScalar(const std::uint8_t* p, char type, std::uint64_t size)
{
  auto as = [p](auto value) {
    std::memcpy(&value, p, sizeof value);
    return static_cast<double>(value);
  };
  switch (type) {
  case 'F':
    return size == 4 ? as(float{}) : as(double{});
  case 'I':
    return size == 1   ? as(std::int8_t{})
           : size == 2 ? as(std::int16_t{})
           : size == 4 ? as(std::int32_t{})
                       : as(std::int64_t{});
  default:
    return size == 1   ? as(std::uint8_t{})
           : size == 2 ? as(std::uint16_t{})
           : size == 4 ? as(std::uint32_t{})
                       : as(std::uint64_t{});
  }
}

/// Requires the x y z (and, when all three are present, the normal) fields to hold a
/// single number each.
ColumnMap
pcdColumns(const std::string& path, const PcdHeader& h)
{
  std::vector<std::string> names;
  for (const PcdField& f : h.fields)
    names.push_back(f.name);
  ColumnMap map = mapColumns(names);
  requireXyz(path, map, "field");
  for (const std::array<int, 3>* columns : { &map.xyz, &map.normal })
    for (int c : *columns)
      if (c >= 0 && h.fields[c].count != 1)
        fail(path, "field '" + h.fields[c].name + "' has COUNT " +
                       std::to_string(h.fields[c].count) + ", expected 1");
  return map;
}

/// ASCII PCD: read here, with a line and value count check that PCL's reader does not make
/// (it skips a malformed line and leaves a zero point in its place).
LoadedCloud
loadAsciiPcd(const std::string& path, const PcdHeader& h, const std::vector<std::string>& names)
{
  const ColumnMap map = pcdColumns(path, h);
  // Value index of each field's first element on a line.
  std::vector<std::size_t> first_value(h.fields.size());
  std::size_t values_per_point = 0;
  for (std::size_t f = 0; f < h.fields.size(); ++f) {
    first_value[f] = values_per_point;
    values_per_point += h.fields[f].count;
  }
  const std::string text = readFile(path);
  const std::string_view body = std::string_view(text).substr(h.body_offset);
  // Count the header's lines so that errors name the file's line numbers.
  const std::size_t header_lines =
      static_cast<std::size_t>(std::count(text.begin(), text.begin() + h.body_offset, '\n'));
  LineScanner lines(body, header_lines + 1);
  std::string_view line;
  std::vector<std::string_view> values;
  CloudBuilder builder(path, map.hasNormals(), h.points);
  std::uint64_t read = 0;
  while (read < h.points && lines.next(line)) {
    const std::string at = "line " + std::to_string(lines.lineNumber()) + ": ";
    splitValues(line, false, values);
    if (values.empty())
      continue;
    if (values.size() != values_per_point && !lines.terminated())
      fail(path, "truncated: the last line (" + std::to_string(lines.lineNumber()) +
                     ") is incomplete");
    if (values.size() != values_per_point)
      fail(path, at + valueCount(values.size()) + ", expected " +
                     std::to_string(values_per_point) + " (one per field element)");
    double xyz[3], normal[3];
    for (int c = 0; c < 3; ++c) {
      const std::string_view v = values[first_value[map.xyz[c]]];
      if (!parseNumber(v, xyz[c]))
        fail(path, at + quote(v) + " is not a number");
      if (map.hasNormals()) {
        const std::string_view nv = values[first_value[map.normal[c]]];
        if (!parseNumber(nv, normal[c]))
          fail(path, at + quote(nv) + " is not a number");
      }
    }
    builder.add(xyz, normal, at);
    ++read;
  }
  if (read < h.points)
    fail(path, "truncated: POINTS is " + std::to_string(h.points) + " but the file has " +
                   std::to_string(read) + " point lines");
  return builder.finish(names, "pcd ascii", static_cast<std::uint32_t>(h.width),
                        static_cast<std::uint32_t>(h.height));
}

/// Positions and normals out of a PCL blob, whatever the numeric types of the fields.
LoadedCloud
fromBlob(const std::string& path, const pcl::PCLPointCloud2& blob,
         std::vector<std::string> field_names, std::string format)
{
  std::vector<std::string> blob_names;
  for (const pcl::PCLPointField& f : blob.fields)
    blob_names.push_back(f.name);
  const ColumnMap map = mapColumns(blob_names);
  requireXyz(path, map, "field");
  struct Column
  {
    std::uint32_t offset;
    char type;
    std::uint64_t size;
  };
  auto column = [&](int index) {
    const pcl::PCLPointField& f = blob.fields[static_cast<std::size_t>(index)];
    const std::uint64_t size = static_cast<std::uint64_t>(pcl::getFieldSize(f.datatype));
    const char type = pcl::getFieldType(f.datatype);
    if (size == 0 || type == 'B' || f.count != 1)
      fail(path, "field '" + f.name + "' is not a single number");
    return Column{ f.offset, type, size };
  };
  Column xyz[3], normal[3];
  for (int c = 0; c < 3; ++c) {
    xyz[c] = column(map.xyz[c]);
    if (map.hasNormals())
      normal[c] = column(map.normal[c]);
  }
  const std::size_t n = std::size_t{ blob.width } * blob.height;
  if (n > 0 && (blob.point_step == 0 || blob.data.size() < n * blob.point_step))
    fail(path, "the reader returned less data than the header announces (corrupt file?)");
  CloudBuilder builder(path, map.hasNormals(), n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* p = blob.data.data() + i * blob.point_step;
    double position[3], direction[3];
    for (int c = 0; c < 3; ++c) {
      position[c] = readScalar(p + xyz[c].offset, xyz[c].type, xyz[c].size);
      if (map.hasNormals())
        direction[c] = readScalar(p + normal[c].offset, normal[c].type, normal[c].size);
    }
    builder.add(position, direction, "point " + std::to_string(i + 1) + ": ");
  }
  return builder.finish(std::move(field_names), std::move(format), blob.width, blob.height);
}

LoadedCloud
loadPcd(const std::string& path, std::uintmax_t file_size)
{
  const PcdHeader h = parsePcdHeader(path, file_size);
  std::vector<std::string> names;
  for (const PcdField& f : h.fields)
    names.push_back(f.name);
  if (h.points == 0)
    fail(path, "the cloud has no points (POINTS 0)");
  if (h.data == "ascii")
    return loadAsciiPcd(path, h, names);
  pcdColumns(path, h);
  if (h.data == "binary_compressed") {
    // PCL trusts the two sizes in front of the compressed data; check them first.
    std::ifstream in(path, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(h.body_offset));
    std::uint32_t sizes[2] = { 0, 0 };
    if (!in.read(reinterpret_cast<char*>(sizes), sizeof sizes))
      fail(path, "truncated: the compressed body is missing");
    const std::uint64_t expected = h.points * h.pointStep();
    if (sizes[1] != expected)
      fail(path, "corrupt compressed body: it unpacks to " + std::to_string(sizes[1]) +
                     " bytes, " + std::to_string(h.points) + " points need " +
                     std::to_string(expected));
    if (h.body_offset + 8 + std::uint64_t{ sizes[0] } > file_size)
      fail(path, "truncated: the compressed body needs " + std::to_string(sizes[0]) +
                     " bytes, the file has " + std::to_string(file_size - h.body_offset - 8));
  }
  pcl::PCLPointCloud2 blob;
  int status = 0;
  {
    SilencePclConsole quiet;
    pcl::PCDReader reader;
    status = reader.read(path, blob);
  }
  if (status < 0)
    fail(path, "PCL cannot read the body (corrupt or truncated file?)");
  return fromBlob(path, blob, names, "pcd " + h.data);
}

// ---- PLY ---------------------------------------------------------------------------------

struct PlyProperty
{
  std::string name;
  std::size_t size = 0;      ///< bytes of a scalar (or of a list's entries)
  std::size_t list_size = 0; ///< bytes of a list's count; 0 for a scalar
};

struct PlyElement
{
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

struct PlyHeader
{
  std::string format; ///< ascii, binary_little_endian, binary_big_endian
  std::vector<PlyElement> elements;
  std::size_t body_offset = 0;
  std::size_t header_lines = 0;
};

std::size_t
plyTypeSize(const std::string& type)
{
  static const std::pair<const char*, std::size_t> kTypes[] = {
    { "char", 1 },  { "int8", 1 },    { "uchar", 1 },  { "uint8", 1 },
    { "short", 2 }, { "int16", 2 },   { "ushort", 2 }, { "uint16", 2 },
    { "int", 4 },   { "int32", 4 },   { "uint", 4 },   { "uint32", 4 },
    { "float", 4 }, { "float32", 4 }, { "double", 8 }, { "float64", 8 },
  };
  for (const auto& [name, size] : kTypes)
    if (type == name)
      return size;
  return 0;
}

PlyHeader
parsePlyHeader(const std::string& path, std::uintmax_t file_size)
{
  const HeaderLines lines =
      readHeaderLines(path, [](const std::string& line) { return line == "end_header"; });
  if (lines.lines.empty() || lines.lines[0] != "ply")
    fail(path, "not a PLY file (it does not start with 'ply')");
  if (!lines.complete)
    fail(path, "the PLY header has no 'end_header' line (truncated or damaged header)");
  PlyHeader h;
  h.body_offset = lines.body_offset;
  h.header_lines = lines.lines.size();
  for (std::size_t i = 1; i + 1 < lines.lines.size(); ++i) {
    const std::vector<std::string> w = splitWords(lines.lines[i]);
    const std::string at = "PLY header line " + std::to_string(i + 1) + ": ";
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info")
      continue;
    if (w[0] == "format") {
      if (w.size() != 3 ||
          (w[1] != "ascii" && w[1] != "binary_little_endian" && w[1] != "binary_big_endian"))
        fail(path, at + "unknown format line");
      h.format = w[1];
    } else if (w[0] == "element") {
      std::uint64_t count = 0;
      if (w.size() != 3 || !parseCount(w[2], count))
        fail(path, at + "an element needs a name and a count");
      h.elements.push_back({ w[1], count, {} });
    } else if (w[0] == "property") {
      if (h.elements.empty())
        fail(path, at + "a property before any element");
      PlyProperty p;
      if (w.size() == 5 && w[1] == "list") {
        p.list_size = plyTypeSize(w[2]);
        p.size = plyTypeSize(w[3]);
        p.name = w[4];
        if (p.list_size == 0 || p.size == 0)
          fail(path, at + "unknown property type");
      } else if (w.size() == 3) {
        p.size = plyTypeSize(w[1]);
        p.name = w[2];
        if (p.size == 0)
          fail(path, at + "unknown property type " + quote(w[1]));
      } else {
        fail(path, at + "cannot read the property");
      }
      h.elements.back().properties.push_back(p);
    } else {
      fail(path, at + "unknown header entry " + quote(w[0]));
    }
  }
  if (h.format.empty())
    fail(path, "the PLY header has no format line");
  // The body must be able to hold every element (lists at least their counts), so that a
  // damaged count cannot make the reader allocate or loop without bound.
  const std::uint64_t body = file_size > h.body_offset ? file_size - h.body_offset : 0;
  std::uint64_t needed = 0;
  for (const PlyElement& e : h.elements) {
    std::uint64_t per_item = 0;
    if (h.format == "ascii") // at least a value and a separator, and the line checks say more
      per_item = e.properties.empty() ? 0 : 2;
    else
      for (const PlyProperty& p : e.properties)
        per_item += p.list_size ? p.list_size : p.size;
    if (per_item > 0 && e.count > (std::uint64_t{ 1 } << 40) / per_item)
      fail(path, "element '" + e.name + "' count " + std::to_string(e.count) + " is too large");
    needed += e.count * per_item;
  }
  if (needed > body + 1)
    fail(path, "truncated: the PLY header announces at least " + std::to_string(needed) +
                   " bytes of data, the file has " + std::to_string(body));
  return h;
}

/// ASCII PLY whose first element is the vertex list of scalars (the usual layout): every
/// vertex line must have one number per property. PCL's reader takes "abc" as 0.
void
checkAsciiPlyVertices(const std::string& path, const PlyHeader& h)
{
  const PlyElement& vertex = h.elements.front();
  if (vertex.name != "vertex" ||
      std::any_of(vertex.properties.begin(), vertex.properties.end(),
                  [](const PlyProperty& p) { return p.list_size != 0; }))
    return;
  const std::string text = readFile(path);
  LineScanner lines(std::string_view(text).substr(h.body_offset), h.header_lines + 1);
  std::string_view line;
  std::vector<std::string_view> values;
  std::uint64_t read = 0;
  while (read < vertex.count && lines.next(line)) {
    splitValues(line, false, values);
    if (values.empty())
      continue;
    const std::string at = "line " + std::to_string(lines.lineNumber()) + ": ";
    if (values.size() != vertex.properties.size() && !lines.terminated())
      fail(path, "truncated: the last line (" + std::to_string(lines.lineNumber()) +
                     ") is incomplete");
    if (values.size() != vertex.properties.size())
      fail(path, at + valueCount(values.size()) + ", the vertex has " +
                     std::to_string(vertex.properties.size()) + " properties");
    double number = 0;
    for (const std::string_view v : values)
      if (!parseNumber(v, number))
        fail(path, at + quote(v) + " is not a number");
    ++read;
  }
  if (read < vertex.count)
    fail(path, "truncated: the header announces " + std::to_string(vertex.count) +
                   " vertices, the file has " + std::to_string(read));
}

LoadedCloud
loadPly(const std::string& path, std::uintmax_t file_size)
{
  const PlyHeader h = parsePlyHeader(path, file_size);
  const auto vertex = std::find_if(h.elements.begin(), h.elements.end(),
                                   [](const PlyElement& e) { return e.name == "vertex"; });
  if (vertex == h.elements.end())
    fail(path, "the PLY file has no vertex element");
  std::vector<std::string> names;
  for (const PlyProperty& p : vertex->properties)
    names.push_back(p.name);
  requireXyz(path, mapColumns(names), "vertex property");
  if (vertex->count == 0)
    fail(path, "the cloud has no points (0 vertices)");
  if (h.format == "ascii")
    checkAsciiPlyVertices(path, h);
  pcl::PCLPointCloud2 blob;
  int status = 0;
  {
    SilencePclConsole quiet;
    status = pcl::io::loadPLYFile(path, blob);
  }
  if (status < 0)
    fail(path, "PCL cannot read the PLY body (corrupt or truncated file?)");
  return fromBlob(path, blob, names, "ply " + h.format);
}

} // namespace

std::string
lowerCaseExtension(const std::string& path)
{
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

const std::vector<std::string>&
cloudExtensions()
{
  static const std::vector<std::string> kExtensions = { ".pcd", ".ply", ".xyz", ".txt" };
  return kExtensions;
}

LoadedCloud
loadCloud(const std::string& path)
{
  if (path.empty())
    fail("(no file name)", "no input file given");
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status))
    fail(path, "no such file");
  if (fs::is_directory(status))
    fail(path, "is a directory, not a file");
  if (!fs::is_regular_file(status))
    fail(path, "not a regular file");
  const std::string ext = lowerCaseExtension(path);
  const auto& known = cloudExtensions();
  if (std::find(known.begin(), known.end(), ext) == known.end())
    fail(path, (ext.empty() ? std::string("no extension") : "unknown extension '" + ext + "'") +
                   " (expected .pcd, .ply, .xyz or .txt)");
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe)
      fail(path, "cannot open the file (permission denied?)");
  }
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec)
    fail(path, "cannot read the file size");
  if (size == 0)
    fail(path, "the file is empty");
  if (ext == ".pcd")
    return loadPcd(path, size);
  if (ext == ".ply")
    return loadPly(path, size);
  return loadXyz(path);
}

void
saveLabelledCloud(const std::string& path, const pcl::PointCloud<pcl::PointXYZ>& points,
                  const std::vector<std::uint32_t>& labels,
                  const std::vector<std::uint32_t>& colours, bool binary)
{
  const std::size_t n = points.size();
  if (labels.size() != n)
    throw std::invalid_argument("saveLabelledCloud: " + std::to_string(labels.size()) +
                                " labels for " + std::to_string(n) + " points");
  if (!colours.empty() && colours.size() != n)
    throw std::invalid_argument("saveLabelledCloud: " + std::to_string(colours.size()) +
                                " colours for " + std::to_string(n) + " points");
  // A packed blob (x y z rgb label, 20 bytes a point): pcl::PointXYZRGBL itself would be
  // written with padding fields and its colour as "rgba", which PCL's tools read as well,
  // but "rgb" is what pcl_viewer and PointXYZRGB write.
  pcl::PCLPointCloud2 blob;
  const char* const names[] = { "x", "y", "z", "rgb", "label" };
  for (std::uint32_t f = 0; f < 5; ++f) {
    pcl::PCLPointField field;
    field.name = names[f];
    field.offset = 4 * f;
    field.datatype = f == 4 ? pcl::PCLPointField::UINT32 : pcl::PCLPointField::FLOAT32;
    field.count = 1;
    blob.fields.push_back(field);
  }
  const bool organised = points.height > 1 && std::size_t{ points.width } * points.height == n;
  blob.width = organised ? points.width : static_cast<std::uint32_t>(n);
  blob.height = organised ? points.height : 1;
  blob.point_step = 20;
  blob.row_step = blob.point_step * blob.width;
  blob.is_dense = points.is_dense;
  blob.data.resize(n * blob.point_step);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint8_t* p = blob.data.data() + i * blob.point_step;
    std::uint32_t rgb = 0;
    if (!colours.empty()) {
      rgb = colours[i] & 0xFFFFFFu;
    } else {
      const pcl::RGB c = pcl::segmentColour(labels[i]); // the PCL class's colours
      rgb = (std::uint32_t{ c.r } << 16) | (std::uint32_t{ c.g } << 8) | c.b;
    }
    std::memcpy(p + 0, &points[i].x, 4);
    std::memcpy(p + 4, &points[i].y, 4);
    std::memcpy(p + 8, &points[i].z, 4);
    std::memcpy(p + 12, &rgb, 4);
    std::memcpy(p + 16, &labels[i], 4);
  }
  writeFileAtomicallyOrThrow(path, [&](const std::string& temporary) {
    pcl::PCDWriter writer;
    const Eigen::Vector4f origin = Eigen::Vector4f::Zero();
    const Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
    if (!binary) {
      int status = 0;
      {
        SilencePclConsole quiet;
        status = writer.writeASCII(temporary, blob, origin, orientation, 9);
      }
      if (status < 0)
        throw std::runtime_error("the PCD writer failed");
      return;
    }
    // PCL's binary writer for a PCLPointCloud2 sizes the file as a page plus the data, which
    // leaves zero bytes after the points; the header and the body are written here instead.
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out)
      throw std::runtime_error("cannot create the file");
    out << writer.generateHeaderBinary(blob, origin, orientation) << "DATA binary\n";
    out.write(reinterpret_cast<const char*>(blob.data.data()),
              static_cast<std::streamsize>(blob.data.size()));
    out.close();
    if (!out)
      throw std::runtime_error("writing failed (disk full?)");
  });
}

} // namespace hps
