#include <pcl_hierarchical_seg/node/pcd_stream.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <sstream>
#include <vector>

namespace hps::node {

namespace {

constexpr std::size_t kChunk = 1 << 16;
/// A "line" longer than this (binary data, a damaged stream) is cut into pieces.
constexpr std::size_t kMaxLine = 1 << 20;
/// A header with more lines than this is not one.
constexpr int kMaxHeaderLines = 256;

bool
isBlank(const std::string& line)
{
  return line.find_first_not_of(" \t\r") == std::string::npos;
}

bool
startsHeader(const std::string& line)
{
  return line.compare(0, 6, "# .PCD") == 0 || line.compare(0, 7, "VERSION") == 0;
}

/// A line for a message: printable, at most 40 characters.
std::string
shown(const std::string& line)
{
  std::string text;
  for (const char c : line.substr(0, 40))
    text += (c >= 32 && c < 127) ? c : '?';
  return line.size() > 40 ? text + "..." : text;
}

bool
parseCount(const std::string& token, std::uint64_t& value)
{
  if (token.empty() || token.find_first_not_of("0123456789") != std::string::npos ||
      token.size() > 18)
    return false;
  value = std::stoull(token);
  return true;
}

/// The numbers after a header keyword; false if one is not a whole number.
bool
parseCounts(std::istringstream& tokens, std::vector<std::uint64_t>& values)
{
  for (std::string token; tokens >> token;) {
    std::uint64_t value = 0;
    if (!parseCount(token, value))
      return false;
    values.push_back(value);
  }
  return !values.empty();
}

/// What the cut needs of a header.
struct HeaderFacts
{
  std::vector<std::uint64_t> sizes, counts;
  std::uint64_t width = 0, height = 0, points = 0;
  bool has_width = false, has_height = false, has_points = false;
  std::string data;
};

/// Reads one header line into `facts`; an error message, or "" when fine.
std::string
readHeaderLine(const std::string& line, HeaderFacts& facts)
{
  std::istringstream tokens(line);
  std::string keyword;
  tokens >> keyword;
  if (keyword.empty() || keyword[0] == '#')
    return "";
  std::vector<std::uint64_t> values;
  if (keyword == "VERSION" || keyword == "FIELDS" || keyword == "TYPE" ||
      keyword == "VIEWPOINT")
    return "";
  if (keyword == "DATA") {
    tokens >> facts.data;
    if (facts.data != "ascii" && facts.data != "binary" && facts.data != "binary_compressed")
      return "unknown DATA '" + shown(facts.data) + "' (ascii, binary or binary_compressed)";
    return "";
  }
  if (keyword == "SIZE" || keyword == "COUNT") {
    if (!parseCounts(tokens, values))
      return keyword + " must list whole numbers";
    (keyword == "SIZE" ? facts.sizes : facts.counts) = values;
    return "";
  }
  if (keyword == "WIDTH" || keyword == "HEIGHT" || keyword == "POINTS") {
    if (!parseCounts(tokens, values) || values.size() != 1)
      return keyword + " must be one whole number";
    if (keyword == "WIDTH")
      facts.width = values[0], facts.has_width = true;
    else if (keyword == "HEIGHT")
      facts.height = values[0], facts.has_height = true;
    else
      facts.points = values[0], facts.has_points = true;
    return "";
  }
  return "unknown header line '" + shown(line) + "'";
}

/// The points the body holds, or an error message.
std::string
pointCount(const HeaderFacts& facts, std::uint64_t& points)
{
  if (facts.has_points) {
    points = facts.points;
    return "";
  }
  if (!facts.has_width || !facts.has_height)
    return "the header has neither POINTS nor WIDTH and HEIGHT";
  if (facts.height != 0 &&
      facts.width > std::numeric_limits<std::uint64_t>::max() / facts.height)
    return "WIDTH x HEIGHT is too large";
  points = facts.width * facts.height;
  return "";
}

/// The bytes of a binary body, or an error message.
std::string
binaryBytes(const HeaderFacts& facts, std::uint64_t points, std::uint64_t limit,
            std::uint64_t& bytes)
{
  if (facts.sizes.empty())
    return "DATA binary without SIZE";
  if (!facts.counts.empty() && facts.counts.size() != facts.sizes.size())
    return "COUNT and SIZE differ in length";
  std::uint64_t point_bytes = 0;
  for (std::size_t i = 0; i < facts.sizes.size(); ++i) {
    const std::uint64_t count = facts.counts.empty() ? 1 : facts.counts[i];
    if (facts.sizes[i] > 8 || count > (std::uint64_t{ 1 } << 24))
      return "SIZE or COUNT out of range";
    point_bytes += facts.sizes[i] * count;
  }
  if (point_bytes != 0 && points > limit / point_bytes)
    return "the body of " + std::to_string(points) + " points of " +
           std::to_string(point_bytes) + " bytes is larger than " + std::to_string(limit) +
           " bytes";
  bytes = points * point_bytes;
  return "";
}

} // namespace

bool
PcdStreamSplitter::fill()
{
  if (ended_)
    return false;
  if (position_ > kChunk) { // drop what was consumed
    buffer_.erase(0, position_);
    position_ = 0;
  }
  const std::size_t old = buffer_.size();
  buffer_.resize(old + kChunk);
  const std::size_t got = source_(&buffer_[old], kChunk);
  buffer_.resize(old + got);
  if (got == 0)
    ended_ = true;
  return got > 0;
}

bool
PcdStreamSplitter::readLine(std::string& line)
{
  std::size_t scanned = position_;
  for (;;) {
    const std::size_t newline = buffer_.find('\n', scanned);
    if (newline != std::string::npos && newline - position_ <= kMaxLine) {
      line.assign(buffer_, position_, newline - position_);
      position_ = newline + 1;
      return true;
    }
    if (buffer_.size() - position_ >= kMaxLine) {
      line.assign(buffer_, position_, kMaxLine);
      position_ += kMaxLine;
      return true;
    }
    const std::size_t offset = buffer_.size() - position_;
    if (!fill()) {
      if (position_ == buffer_.size())
        return false;
      line.assign(buffer_, position_, std::string::npos); // a last line without '\n'
      position_ = buffer_.size();
      return true;
    }
    scanned = position_ + offset; // fill() may have moved the unread bytes to the front
  }
}

std::uint64_t
PcdStreamSplitter::copyBytes(std::uint64_t count, std::ostream& sink)
{
  std::uint64_t copied = 0;
  while (copied < count) {
    if (position_ == buffer_.size() && !fill())
      break;
    const std::size_t take = static_cast<std::size_t>(
        std::min<std::uint64_t>(count - copied, buffer_.size() - position_));
    sink.write(buffer_.data() + position_, static_cast<std::streamsize>(take));
    position_ += take;
    copied += take;
  }
  return copied;
}

void
PcdStreamSplitter::skipToHeader()
{
  std::string line;
  while (readLine(line))
    if (startsHeader(line)) {
      pending_line_ = line;
      has_pending_line_ = true;
      return;
    }
}

bool
PcdStreamSplitter::nextLine(std::string& line)
{
  if (has_pending_line_) {
    line = std::move(pending_line_);
    has_pending_line_ = false;
    return true;
  }
  return readLine(line);
}

PcdStreamSplitter::Result
PcdStreamSplitter::next(std::ostream& sink)
{
  Result result;
  in_cloud_ = false;
  auto fail = [&](const std::string& message, bool resync) {
    result.status = Status::Error;
    result.error = message;
    if (resync)
      skipToHeader();
    in_cloud_ = false;
    return result;
  };
  auto copyLine = [&](const std::string& line) {
    sink << line << '\n';
    result.bytes += line.size() + 1;
  };

  std::string line;
  do {
    if (!nextLine(line))
      return result;                             // End
    line.erase(0, line.find_first_not_of('\0')); // zero padding after a binary body
  } while (isBlank(line));
  in_cloud_ = true;
  if (!startsHeader(line))
    return fail("not the start of a PCD header: '" + shown(line) + "'", true);
  copyLine(line);

  HeaderFacts facts;
  for (int n = 1; facts.data.empty(); ++n) {
    if (n > kMaxHeaderLines)
      return fail("no DATA line in the first " + std::to_string(kMaxHeaderLines) +
                      " lines of the header",
                  true);
    if (!nextLine(line))
      return fail("the stream ended inside a PCD header", false);
    if (n > 1 && startsHeader(line)) { // a header cut short by the next cloud
      pending_line_ = line;
      has_pending_line_ = true;
      return fail("a PCD header without a DATA line (the next header follows)", false);
    }
    copyLine(line);
    const std::string problem = readHeaderLine(line, facts);
    if (!problem.empty())
      return fail(problem, true);
  }
  std::uint64_t points = 0;
  std::string problem = pointCount(facts, points);
  if (!problem.empty())
    return fail(problem, true);

  if (facts.data == "ascii") {
    for (std::uint64_t i = 0; i < points;) {
      if (!nextLine(line))
        return fail("the stream ended after " + std::to_string(i) + " of " +
                        std::to_string(points) + " points",
                    false);
      if (isBlank(line))
        continue;
      if (startsHeader(line)) { // the next cloud: this one is short
        pending_line_ = line;
        has_pending_line_ = true;
        return fail("the body ends after " + std::to_string(i) + " of " +
                        std::to_string(points) + " points (the next header follows)",
                    false);
      }
      copyLine(line);
      ++i;
    }
  } else {
    std::uint64_t bytes = 0;
    if (facts.data == "binary") {
      problem = binaryBytes(facts, points, max_cloud_bytes_, bytes);
      if (!problem.empty())
        return fail(problem, true);
    } else { // binary_compressed: compressed and uncompressed size (uint32 little endian)
      std::ostringstream prefix;
      const std::uint64_t got = copyBytes(8, prefix);
      sink << prefix.str();
      result.bytes += got;
      if (got < 8)
        return fail("the stream ended inside the compressed body's size", false);
      const std::string sizes = prefix.str();
      std::uint32_t compressed = 0;
      for (int b = 3; b >= 0; --b)
        compressed = (compressed << 8) | static_cast<unsigned char>(sizes[b]);
      bytes = compressed;
    }
    const std::uint64_t got = copyBytes(bytes, sink);
    result.bytes += got;
    if (got < bytes)
      return fail("the stream ended after " + std::to_string(got) + " of the body's " +
                      std::to_string(bytes) + " bytes",
                  false);
  }
  result.status = Status::Cloud;
  in_cloud_ = false;
  return result;
}

} // namespace hps::node
