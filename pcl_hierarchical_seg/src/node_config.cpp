#include <pcl_hierarchical_seg/io/config.h>
#include <pcl_hierarchical_seg/io/mesh_io.h>
#include <pcl_hierarchical_seg/node/node_config.h>

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <stdexcept>

namespace hps::node {

namespace {

std::string
lineOf(const YAML::Mark& mark)
{
  return mark.line >= 0 ? "line " + std::to_string(mark.line + 1) + ": " : std::string();
}

std::string
scalarOf(const YAML::Node& value)
{
  if (!value.IsScalar())
    throw std::invalid_argument("must be a single value");
  return value.Scalar();
}

bool
boolOf(const YAML::Node& value)
{
  const std::string text = scalarOf(value);
  if (text == "true")
    return true;
  if (text == "false")
    return false;
  throw std::invalid_argument("must be true or false, not '" + text + "'");
}

/// A number of seconds, at most an hour; more than 0 unless `zero_allowed`.
double
secondsOf(const YAML::Node& value, bool zero_allowed)
{
  const std::string text = scalarOf(value);
  double number = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), number);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(number))
    throw std::invalid_argument("must be a number of seconds, not '" + text + "'");
  if (number < 0 || (number == 0 && !zero_allowed) || number > 3600)
    throw std::invalid_argument(std::string("must be ") +
                                (zero_allowed ? "0 to 3600" : "more than 0 and at most 3600") +
                                " seconds, not " + text);
  return number;
}

/// A file name part: not empty, no '/'.
std::string
namePartOf(const YAML::Node& value)
{
  const std::string text = scalarOf(value);
  if (text.empty() || text.find('/') != std::string::npos)
    throw std::invalid_argument("must be a file name without '/', not '" + text + "'");
  return text;
}

std::vector<std::string>
patternsOf(const YAML::Node& value)
{
  std::vector<std::string> patterns;
  if (value.IsScalar()) {
    patterns.push_back(namePartOf(value));
    return patterns;
  }
  if (!value.IsSequence() || value.size() == 0)
    throw std::invalid_argument("must be a list of file name patterns, e.g. [\"*.pcd\"]");
  for (const YAML::Node& item : value)
    patterns.push_back(namePartOf(item));
  return patterns;
}

using Setter = std::function<void(NodeConfig&, const YAML::Node&)>;
using KeyTable = std::vector<std::pair<std::string, Setter>>;

const KeyTable&
inputKeys()
{
  static const KeyTable keys = {
    { "source",
      [](NodeConfig& c, const YAML::Node& v) {
        const std::string s = scalarOf(v);
        if (s == "directory")
          c.source = InputSource::Directory;
        else if (s == "stdin")
          c.source = InputSource::Stdin;
        else
          throw std::invalid_argument("must be directory or stdin, not '" + s + "'");
      } },
    { "directory",
      [](NodeConfig& c, const YAML::Node& v) { c.input_directory = scalarOf(v); } },
    { "patterns", [](NodeConfig& c, const YAML::Node& v) { c.patterns = patternsOf(v); } },
    { "watch",
      [](NodeConfig& c, const YAML::Node& v) {
        const std::string s = scalarOf(v);
        if (s == "auto")
          c.watch = WatchMode::Auto;
        else if (s == "inotify")
          c.watch = WatchMode::Inotify;
        else if (s == "poll")
          c.watch = WatchMode::Poll;
        else
          throw std::invalid_argument("must be auto, inotify or poll, not '" + s + "'");
      } },
    { "poll_interval",
      [](NodeConfig& c, const YAML::Node& v) { c.poll_interval = secondsOf(v, false); } },
    { "settle_time",
      [](NodeConfig& c, const YAML::Node& v) { c.settle_time = secondsOf(v, true); } },
    { "stdin_name", [](NodeConfig& c, const YAML::Node& v) { c.stdin_name = namePartOf(v); } },
    { "estimate_normals",
      [](NodeConfig& c, const YAML::Node& v) { c.estimate_normals = boolOf(v); } },
    { "mesh_points",
      [](NodeConfig& c, const YAML::Node& v) {
        c.mesh_points = meshPointsFromText(scalarOf(v));
      } },
  };
  return keys;
}

const KeyTable&
outputKeys()
{
  static const KeyTable keys = {
    { "directory",
      [](NodeConfig& c, const YAML::Node& v) { c.output_directory = scalarOf(v); } },
    { "labelled_cloud",
      [](NodeConfig& c, const YAML::Node& v) { c.labelled_cloud = boolOf(v); } },
    { "segments_json",
      [](NodeConfig& c, const YAML::Node& v) { c.segments_json = boolOf(v); } },
    { "tree_json", [](NodeConfig& c, const YAML::Node& v) { c.tree_json = boolOf(v); } },
    { "binary", [](NodeConfig& c, const YAML::Node& v) { c.binary = boolOf(v); } },
  };
  return keys;
}

std::string
knownKeys(const KeyTable& table)
{
  std::string names;
  for (const auto& entry : table)
    names += (names.empty() ? "" : ", ") + entry.first;
  return names;
}

/// Calls `visit(key, value, at)` for each entry of a map (`at`: "line N: " of the key),
/// rejecting keys that are not names or given twice; a null section has no entries.
/// `section` is empty for the top level.
void
forEachEntry(
    const YAML::Node& map, const std::string& section, const std::string& source,
    const std::function<void(const std::string&, const YAML::Node&, const std::string&)>& visit)
{
  if (map.IsNull())
    return;
  if (!map.IsMap())
    throw FileError(source, lineOf(map.Mark()) + "'" + section + "' must be a map of keys");
  const std::string prefix = section.empty() ? "" : section + ".";
  std::set<std::string> seen;
  for (const auto& entry : map) {
    const std::string at = lineOf(entry.first.Mark());
    if (!entry.first.IsScalar())
      throw FileError(source, at + "a key must be a name");
    const std::string key = entry.first.Scalar();
    if (!seen.insert(key).second)
      throw FileError(source, at + "'" + prefix + key + "' is given twice");
    visit(key, entry.second, at);
  }
}

void
applySection(NodeConfig& config, const YAML::Node& map, const std::string& section,
             const KeyTable& table, const std::string& source)
{
  forEachEntry(map, section, source,
               [&](const std::string& key, const YAML::Node& value, const std::string& at) {
                 const std::string name = "'" + section + "." + key + "'";
                 for (const auto& [known, set] : table)
                   if (known == key) {
                     if (value.IsNull())
                       throw FileError(source, at + name + " has no value");
                     try {
                       set(config, value);
                     } catch (const std::invalid_argument& e) {
                       throw FileError(source, at + name + " " + e.what());
                     }
                     return;
                   }
                 throw FileError(source, at + "unknown key " + name + " (known in " + section +
                                             ": " + knownKeys(table) + ")");
               });
}

/// The segmentation section through io/config.h's parseConfig(), on the section's own text
/// placed at its lines and columns, so that the messages give the lines of the node file.
SegmentationParameters
parseSegmentationSection(const std::string& yaml, const YAML::Node& section,
                         const std::string& source)
{
  if (section.IsNull())
    return {};
  if (!section.IsMap())
    throw FileError(source, lineOf(section.Mark()) +
                                "'segmentation' must be a map of parameter names to values");
  const YAML::Mark mark = section.Mark();
  if (mark.pos < 0 || static_cast<std::size_t>(mark.pos) > yaml.size())
    throw FileError(source, "cannot locate the segmentation section");
  // The section ends at the next line that starts in column 0 with anything but a comment
  // (the next top-level key or a document marker); its own lines are indented.
  std::size_t end = yaml.find('\n', static_cast<std::size_t>(mark.pos));
  while (end != std::string::npos && end + 1 < yaml.size()) {
    const char first = yaml[end + 1];
    if (first != ' ' && first != '\t' && first != '#' && first != '\n' && first != '\r')
      break;
    end = yaml.find('\n', end + 1);
  }
  if (end == std::string::npos)
    end = yaml.size();
  const std::string text =
      std::string(static_cast<std::size_t>(mark.line), '\n') +
      std::string(static_cast<std::size_t>(mark.column), ' ') +
      yaml.substr(static_cast<std::size_t>(mark.pos), end - static_cast<std::size_t>(mark.pos));
  return parseConfig(text, source);
}

/// A YAML double-quoted scalar.
std::string
quoted(const std::string& text)
{
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\')
      out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string
number(double value)
{
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

const char*
boolText(bool value)
{
  return value ? "true" : "false";
}

} // namespace

const char*
toString(InputSource source)
{
  return source == InputSource::Stdin ? "stdin" : "directory";
}

const char*
toString(WatchMode mode)
{
  switch (mode) {
  case WatchMode::Inotify:
    return "inotify";
  case WatchMode::Poll:
    return "poll";
  case WatchMode::Auto:
    break;
  }
  return "auto";
}

NodeConfig
parseNodeConfig(const std::string& yaml, const std::string& source)
{
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw FileError(source, lineOf(e.mark) + "not valid YAML (" + e.msg + ")");
  }
  NodeConfig config;
  if (root.IsNull())
    return config;
  if (!root.IsMap())
    throw FileError(source, lineOf(root.Mark()) +
                                "a node configuration must be a map with the sections input, "
                                "output and segmentation");
  forEachEntry(root, "", source,
               [&](const std::string& key, const YAML::Node& value, const std::string& at) {
                 if (key == "input")
                   applySection(config, value, key, inputKeys(), source);
                 else if (key == "output")
                   applySection(config, value, key, outputKeys(), source);
                 else if (key == "segmentation")
                   config.segmentation = parseSegmentationSection(yaml, value, source);
                 else
                   throw FileError(source, at + "unknown section '" + key +
                                               "' (known: input, output, segmentation)");
               });
  return config;
}

NodeConfig
readNodeConfigFile(const std::string& path)
{
  return parseNodeConfig(readTextFileOrThrow(path), path);
}

void
checkNodeConfig(const NodeConfig& config)
{
  if (config.source == InputSource::Directory && config.input_directory.empty())
    throw std::invalid_argument(
        "no input directory: give input.directory in the config or --input-dir "
        "(or read clouds from stdin: input.source stdin or --stdin)");
  if (config.output_directory.empty())
    throw std::invalid_argument(
        "no output directory: give output.directory in the config or --output-dir");
  if (!config.labelled_cloud && !config.segments_json && !config.tree_json)
    throw std::invalid_argument("no output: output.labelled_cloud, output.segments_json and "
                                "output.tree_json are all false");
  if (config.source == InputSource::Directory) {
    // The same directory however it is spelt: "in", "./in/", a link to it.
    const auto canonical = [](const std::string& path) {
      std::error_code ec;
      std::filesystem::path p = std::filesystem::weakly_canonical(path, ec);
      if (ec)
        p = std::filesystem::absolute(path, ec).lexically_normal();
      return p.filename().empty() ? p.parent_path() : p;
    };
    if (canonical(config.input_directory) == canonical(config.output_directory))
      throw std::invalid_argument("the output directory " + config.output_directory +
                                  " is the input directory: outputs would be taken as inputs");
  }
}

std::string
nodeConfigToYaml(const NodeConfig& config)
{
  std::ostringstream out;
  out << "input:\n"
      << "  source: " << toString(config.source) << "\n"
      << "  directory: " << quoted(config.input_directory) << "\n"
      << "  patterns: [";
  for (std::size_t i = 0; i < config.patterns.size(); ++i)
    out << (i ? ", " : "") << quoted(config.patterns[i]);
  out << "]\n"
      << "  watch: " << toString(config.watch) << "\n"
      << "  poll_interval: " << number(config.poll_interval) << "\n"
      << "  settle_time: " << number(config.settle_time) << "\n"
      << "  stdin_name: " << quoted(config.stdin_name) << "\n"
      << "  estimate_normals: " << boolText(config.estimate_normals) << "\n"
      << "  mesh_points: " << config.mesh_points << "\n"
      << "output:\n"
      << "  directory: " << quoted(config.output_directory) << "\n"
      << "  labelled_cloud: " << boolText(config.labelled_cloud) << "\n"
      << "  segments_json: " << boolText(config.segments_json) << "\n"
      << "  tree_json: " << boolText(config.tree_json) << "\n"
      << "  binary: " << boolText(config.binary) << "\n"
      << "segmentation:\n";
  std::istringstream parameters(parametersToYaml(config.segmentation, false));
  for (std::string line; std::getline(parameters, line);)
    if (!line.empty())
      out << "  " << line << "\n";
  return out.str();
}

} // namespace hps::node
