// hps_viewer: segments a point cloud with pcl::HierarchicalPrimitiveSegmentation and shows
// it coloured by segment, with a selection that walks the cluster tree (paper section 6.1):
// Shift+click a point, Ctrl+wheel to grow or shrink the selected cluster along its
// leaf-to-root path, its boundary refined on the fly. --screenshot renders one image and
// exits. A saved result (hps_segment's labelled PCD, with its SEGMENTS.json or not) is shown
// as it was saved, over a recomputed tree. This file parses arguments, loads and reports;
// the window is apps/viewer/, the method the library.

#include <pcl_hierarchical_seg/core/segmentation.h>
#include <pcl_hierarchical_seg/hierarchical_primitive_segmentation.h>
#include <pcl_hierarchical_seg/io/cloud_io.h>
#include <pcl_hierarchical_seg/io/config.h>
#include <pcl_hierarchical_seg/io/mesh_io.h>
#include <pcl_hierarchical_seg/io/segment_json.h>
#include <pcl_hierarchical_seg/primitive_coefficients.h>

#include <pcl/PCLPointCloud2.h>
#include <pcl/common/point_tests.h>
#include <pcl/console/parse.h>
#include <pcl/console/print.h>
#include <pcl/console/time.h>
#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "viewer/hierarchy_viewer.h"
#include "viewer/x_display.h"

using namespace pcl::console;

namespace {

namespace fs = std::filesystem;

// Exit codes (docs/APPS.md): as hps_segment's, and 4 when no window can be opened.
constexpr int kExitUsage = 1;
constexpr int kExitInput = 2;
constexpr int kExitProcessing = 3;
constexpr int kExitDisplay = 4;

int
failure(int status, const std::string& message)
{
  print_error("[hps_viewer] %s\n", message.c_str());
  return status;
}

/// The options: whether each takes a value. Every one may be given once.
const std::map<std::string, bool> kOptions = {
  { "--config", true },
  { "--cut", true },
  { "--epsilon", true },
  { "--segments", true },
  { "--k-graph", true },
  { "--k-normals", true },
  { "--primitives", true },
  { "--threads", true },
  { "--screenshot", true },
  { "--select", true },
  { "--level", true },
  { "--size", true },
  { "--turn", true },
  { "--keys", true },
  { "--no-text", false },
  { "--back-faces", false },
  { "--estimate-normals", false },
  { "-h", false },
  { "--help", false },
};

void
printHelp(const char* program)
{
  const hps::SegmentationParameters defaults;
  print_info("Shows a point cloud segmented into planes, spheres, cylinders, cones and tori\n"
             "(\"Hierarchical Structure Recovery of Point-Sampled Surfaces\"), coloured by\n"
             "segment, and selects clusters of the hierarchy: Shift+click a point, then\n"
             "Ctrl+wheel (or PageUp/PageDown) to grow or shrink the selection along the\n"
             "cluster tree.\n\n");
  print_info("Syntax is: %s INPUT [options]\n", program);
  print_info(
      "  INPUT is a .pcd, .ply or .xyz/.txt cloud (as for hps_segment), an .stl/.off mesh\n"
      "  (100,000 points sampled, as hps_segment does by default), or hps_segment's\n"
      "  labelled PCD (label and rgb fields): its saved segments are shown, over a\n"
      "  recomputed tree. Options:\n");
  const auto option = [](const char* name, const char* what, const std::string& fallback) {
    print_info("    %-22s  %s", name, what);
    if (!fallback.empty()) {
      print_info(" (default: ");
      print_value("%s", fallback.c_str());
      print_info(")");
    }
    print_info("\n");
  };
  option("--config FILE.yaml", "parameters from a YAML file", "");
  option("--cut NAME", "inlier_test | stop_at_first_violation |", hps::toString(defaults.cut));
  option("", "skip_violating_merges | segment_count", "");
  option("--epsilon E", "relative RMS threshold; selects stop_at_first_violation",
         std::to_string(defaults.epsilon).substr(0, 4));
  option("--segments N", "number of segments; selects segment_count", "");
  option("--segments FILE.json", "hps_segment's SEGMENTS.json of a labelled INPUT", "");
  option("--k-graph K", "neighbours of the connectivity graph",
         std::to_string(defaults.k_graph));
  option("--k-normals K", "neighbours for normals", std::to_string(defaults.k_normals));
  option("--primitives LIST", "types to use, e.g. plane,cylinder", "all");
  option("--threads T", "OpenMP threads, 0 for all cores", std::to_string(defaults.threads));
  option("--estimate-normals", "ignore the file's normals and estimate them", "");
  option("--screenshot OUT.png", "render one image, print the segments, and exit", "");
  option("--select INDEX", "select input point INDEX, as Shift+clicking it does", "");
  option("--level L", "then walk L steps up the tree (negative: down)", "0");
  option("--keys K1,K2,...", "press these keys first (VTK names: v, n, bracketleft, Prior)",
         "");
  option("--turn DEG", "turn the first view about the vertical (180: from the back)", "0");
  option("--back-faces", "show the points facing away from the camera (key b)", "");
  option("--no-text", "no legend, selection or status text", "");
  option("--size WxH", "window or image size in pixels", "1280x1024");
  option("-h, --help", "this text", "");
  print_info("  The window needs an X display (for scripts: xvfb-run -a -s \"-screen 0 "
             "1280x1024x24\"\n  %s INPUT --screenshot OUT.png). Exit status: 0 success, 1 bad "
             "arguments or\n  config, 2 bad input file, 3 segmentation or screenshot failed, 4 "
             "no X display.\n\n",
             program);
  hps_viewer::HierarchyViewer::printKeys();
}

/// Every argument is a known option (once, with its value) or the one input.
std::string
checkArguments(int argc, char** argv, std::string& input)
{
  std::vector<std::string> seen;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto known = kOptions.find(a);
    if (known == kOptions.end()) {
      if (a.size() > 1 && a[0] == '-' && !std::isdigit(static_cast<unsigned char>(a[1])))
        return "unknown option '" + a + "' (see --help)";
      if (!input.empty())
        return "one INPUT expected, got '" + input + "' and '" + a + "'";
      input = a;
      continue;
    }
    if (std::count(seen.begin(), seen.end(), a) > 0)
      return "option " + a + " is given twice";
    seen.push_back(a);
    if (known->second && ++i >= argc)
      return "option " + a + " needs a value";
  }
  return input.empty() ? "missing INPUT (see --help)" : "";
}

/// The value of --segments when it names a SEGMENTS.json (ends in .json), else "".
std::string
segmentsJsonPath(int argc, char** argv)
{
  std::string value;
  if (parse_argument(argc, argv, "--segments", value) < 0 ||
      hps::lowerCaseExtension(value) != ".json")
    return "";
  return value;
}

/// `base` (the defaults, or a SEGMENTS.json's), then --config, then the options; --epsilon
/// and --segments pick their cut unless --cut names one (as hps_segment does).
hps::SegmentationParameters
parameters(int argc, char** argv, const hps::SegmentationParameters& base)
{
  hps::SegmentationParameters params = base;
  const bool segments_count =
      segmentsJsonPath(argc, argv).empty() && find_argument(argc, argv, "--segments") >= 0;
  std::string value;
  if (parse_argument(argc, argv, "--config", value) >= 0)
    params = hps::readConfigFile(value);
  const std::pair<const char*, const char*> kNamed[] = {
    { "--cut", "cut" },
    { "--epsilon", "epsilon" },
    { "--segments", "segment_count" },
    { "--k-graph", "k_graph" },
    { "--k-normals", "k_normals" },
    { "--primitives", "primitives" },
    { "--threads", "threads" },
  };
  for (const auto& [option, name] : kNamed)
    if ((std::strcmp(option, "--segments") != 0 || segments_count) &&
        parse_argument(argc, argv, option, value) >= 0) {
      try {
        hps::setParameter(params, name, hps::parameterValueFromText(value));
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string(option) + ": " + e.what());
      }
    }
  const bool cut_named = find_argument(argc, argv, "--cut") >= 0;
  if (segments_count) {
    if (cut_named && params.cut != hps::CutMethod::SegmentCount)
      throw std::invalid_argument("--segments needs --cut segment_count (or no --cut)");
    params.cut = hps::CutMethod::SegmentCount;
  } else if (!cut_named && find_argument(argc, argv, "--epsilon") >= 0 &&
             params.cut == hps::CutMethod::InlierTest) {
    params.cut = hps::CutMethod::StopAtFirstViolation;
  }
  hps::validateParameters(params);
  return params;
}

/// A whole number from an option's text; throws std::invalid_argument naming the option.
long
wholeNumber(const std::string& option, const std::string& text)
{
  std::size_t used = 0;
  long n = 0;
  try {
    n = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size())
    throw std::invalid_argument(option + ": '" + text + "' is not a whole number");
  return n;
}

struct ViewOptions
{
  std::string screenshot;
  long select = -1;
  long level = 0;
  int width = 1280, height = 1024;
  double turn = 0;
  std::vector<std::string> keys;
};

ViewOptions
viewOptions(int argc, char** argv)
{
  ViewOptions view;
  std::string text;
  parse_argument(argc, argv, "--screenshot", view.screenshot);
  if (!view.screenshot.empty()) {
    std::error_code ec;
    const fs::path parent = fs::absolute(view.screenshot, ec).parent_path();
    if (hps::lowerCaseExtension(view.screenshot) != ".png")
      throw std::invalid_argument("--screenshot " + view.screenshot + ": name it .png");
    if (!fs::is_directory(parent, ec))
      throw std::invalid_argument("--screenshot " + view.screenshot + ": no such directory '" +
                                  parent.string() + "'");
  }
  if (parse_argument(argc, argv, "--select", text) >= 0) {
    view.select = wholeNumber("--select", text);
    if (view.select < 0)
      throw std::invalid_argument("--select: the index must not be negative");
  }
  if (parse_argument(argc, argv, "--level", text) >= 0) {
    if (view.select < 0)
      throw std::invalid_argument("--level needs --select INDEX");
    view.level = wholeNumber("--level", text);
  }
  if (parse_argument(argc, argv, "--turn", text) >= 0) {
    std::size_t used = 0;
    try {
      view.turn = std::stod(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != text.size() || !std::isfinite(view.turn))
      throw std::invalid_argument("--turn: '" + text + "' is not a number of degrees");
  }
  if (parse_argument(argc, argv, "--keys", text) >= 0) {
    std::size_t start = 0;
    while (start <= text.size()) {
      const std::size_t comma = std::min(text.find(',', start), text.size());
      const std::string key = text.substr(start, comma - start);
      if (key.empty())
        throw std::invalid_argument("--keys: an empty key in '" + text + "'");
      if (!hps_viewer::HierarchyViewer::isKey(key))
        throw std::invalid_argument("--keys: '" + key +
                                    "' is not a key of hps_viewer (see --help)");
      view.keys.push_back(key);
      start = comma + 1;
    }
  }
  if (parse_argument(argc, argv, "--size", text) >= 0) {
    const auto x = text.find('x');
    if (x == std::string::npos)
      throw std::invalid_argument("--size: expected WxH, e.g. 1280x1024, got '" + text + "'");
    view.width = static_cast<int>(wholeNumber("--size", text.substr(0, x)));
    view.height = static_cast<int>(wholeNumber("--size", text.substr(x + 1)));
    if (view.width < 64 || view.height < 64 || view.width > 8192 || view.height > 8192)
      throw std::invalid_argument("--size: width and height must be in [64, 8192]");
  }
  return view;
}

/// "#rrggbb" of a colour.
std::string
hexColour(const pcl::RGB& c)
{
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", c.r, c.g, c.b);
  return buffer;
}

// ---- a saved result ----------------------------------------------------------------------

/// The label (and rgb) field of a labelled PCD, one value per point in file order.
struct FileLabels
{
  std::vector<std::uint32_t> labels;
  std::vector<std::uint32_t> rgb; ///< packed 0xRRGGBB; empty when the file has no rgb
};

bool
hasField(const hps::LoadedCloud& cloud, const std::string& name)
{
  return std::find(cloud.fields.begin(), cloud.fields.end(), name) != cloud.fields.end();
}

/// Reads the label and rgb fields of a PCD that hps::loadCloud() has already checked.
/// \throws hps::FileError
FileLabels
readFileLabels(const std::string& path, std::size_t points)
{
  pcl::PCLPointCloud2 blob;
  const auto verbosity = pcl::console::getVerbosityLevel();
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  const int status = pcl::PCDReader().read(path, blob);
  pcl::console::setVerbosityLevel(verbosity);
  if (status < 0)
    throw hps::FileError(path, "PCL cannot read its label field");
  if (static_cast<std::size_t>(blob.width) * blob.height != points)
    throw hps::FileError(path, "the label field has " +
                                   std::to_string(blob.width * blob.height) + " values for " +
                                   std::to_string(points) + " points");
  const pcl::PCLPointField* label = nullptr;
  const pcl::PCLPointField* rgb = nullptr;
  for (const pcl::PCLPointField& f : blob.fields) {
    if (f.name == "label")
      label = &f;
    else if (f.name == "rgb" || f.name == "rgba")
      rgb = &f;
  }
  using F = pcl::PCLPointField;
  if (label == nullptr || label->count != 1 ||
      (label->datatype != F::UINT32 && label->datatype != F::INT32 &&
       label->datatype != F::UINT16 && label->datatype != F::UINT8))
    throw hps::FileError(path, "the label field is not one unsigned integer per point "
                               "(hps_segment writes U 4)");
  if (rgb != nullptr &&
      (rgb->count != 1 || (rgb->datatype != F::UINT32 && rgb->datatype != F::FLOAT32)))
    rgb = nullptr; // not PCL's packed colour: colour by label
  FileLabels out;
  out.labels.resize(points);
  if (rgb != nullptr)
    out.rgb.resize(points);
  for (std::size_t p = 0; p < points; ++p) {
    const std::uint8_t* point = blob.data.data() + p * blob.point_step;
    std::uint32_t value = 0;
    if (label->datatype == F::UINT8)
      value = point[label->offset];
    else if (label->datatype == F::UINT16) {
      std::uint16_t v16;
      std::memcpy(&v16, point + label->offset, sizeof v16);
      value = v16;
    } else
      std::memcpy(&value, point + label->offset, sizeof value); // -1 (I 4) is kUnlabelled
    out.labels[p] = value;
    if (rgb != nullptr) {
      std::memcpy(&value, point + rgb->offset, sizeof value);
      out.rgb[p] = value & 0xFFFFFFu;
    }
  }
  return out;
}

/// The saved segments of a labelled cloud, checked against the cloud and against
/// SEGMENTS.json (when given), without primitives yet. \throws hps::FileError
hps_viewer::SavedSegmentation
savedSegments(const std::string& input, const hps::LoadedCloud& cloud, const FileLabels& file,
              const std::string& json_path, const hps::SegmentsDocument* json)
{
  hps_viewer::SavedSegmentation saved;
  const std::size_t n = cloud.points->size();
  std::map<std::uint32_t, std::size_t> counts; // saved label -> points
  std::size_t unassigned = 0;
  for (std::size_t p = 0; p < n; ++p) {
    const std::uint32_t l = file.labels[p];
    if (l == hps::kUnlabelled) {
      ++unassigned;
      continue;
    }
    if (!pcl::isFinite((*cloud.points)[p]))
      throw hps::FileError(input, "point " + std::to_string(p) + " has the label " +
                                      std::to_string(l) + " but no finite coordinates");
    ++counts[l];
  }
  if (counts.empty())
    throw hps::FileError(input, "every point is unassigned (label 4294967295): no saved "
                                "segment to show");
  std::map<std::uint32_t, std::uint32_t> index; // saved label -> segment here
  for (const auto& [label, count] : counts) {
    index[label] = static_cast<std::uint32_t>(saved.ids.size());
    saved.ids.push_back(label);
  }
  saved.labels.assign(n, hps::kUnlabelled);
  saved.clusters.resize(saved.ids.size());
  for (std::size_t p = 0; p < n; ++p)
    if (file.labels[p] != hps::kUnlabelled) {
      saved.labels[p] = index[file.labels[p]];
      saved.clusters[saved.labels[p]].indices.push_back(static_cast<pcl::index_t>(p));
    }
  // Colours: the file's rgb of each segment (the most common one), else segmentColour.
  for (std::size_t s = 0; s < saved.ids.size(); ++s) {
    pcl::RGB colour = pcl::segmentColour(saved.ids[s]);
    if (!file.rgb.empty()) {
      std::map<std::uint32_t, std::size_t> seen;
      for (const pcl::index_t p : saved.clusters[s].indices)
        ++seen[file.rgb[static_cast<std::size_t>(p)]];
      const auto most = std::max_element(seen.begin(), seen.end(), [](auto& a, auto& b) {
                          return a.second < b.second;
                        })->first;
      colour = pcl::RGB((most >> 16) & 0xFF, (most >> 8) & 0xFF, most & 0xFF);
    }
    saved.colours.push_back(colour);
  }
  const std::string name = fs::path(input).filename().string();
  saved.source = name + " labels" + (file.rgb.empty() ? "" : " and colours");
  if (unassigned > 0)
    saved.source += ", " + std::to_string(unassigned) + " unassigned (grey)";
  if (json == nullptr)
    return saved;

  // SEGMENTS.json must describe this very result.
  const std::string json_name = fs::path(json_path).filename().string();
  if (json->input.points != n)
    throw hps::FileError(json_path, "describes a cloud of " +
                                        std::to_string(json->input.points) + " points, " +
                                        input + " has " + std::to_string(n));
  if (json->segments.size() != saved.ids.size())
    throw hps::FileError(json_path, "has " + std::to_string(json->segments.size()) +
                                        " segments, the labels of " + input + " " +
                                        std::to_string(saved.ids.size()));
  saved.primitives.resize(saved.ids.size());
  std::set<std::uint32_t> done;
  for (const hps::SegmentRecord& record : json->segments) {
    const auto it = index.find(record.id);
    if (it == index.end() || !done.insert(record.id).second)
      throw hps::FileError(json_path, "segment " + std::to_string(record.id) +
                                          (it == index.end() ? " labels no point of " + input
                                                             : " is listed twice"));
    const std::size_t s = it->second;
    if (record.n_points != counts[record.id])
      throw hps::FileError(json_path, "segment " + std::to_string(record.id) + " has " +
                                          std::to_string(record.n_points) + " points, " +
                                          input + " labels " +
                                          std::to_string(counts[record.id]) + " with it");
    pcl::SegmentPrimitive& primitive = saved.primitives[s];
    primitive.size = record.n_points;
    if (record.primitive) {
      primitive.type = hps::typeOf(*record.primitive);
      primitive.coefficients = hps::toModelCoefficients(*record.primitive);
      primitive.rms = record.rms;
      primitive.fitted = true;
    }
  }
  saved.details = "types, sizes and RMS from " + json_name;
  return saved;
}

/// Fits every saved segment's primitive with the library's segment fit (as the method's
/// final fits: the same types, floor and polish), on the recomputed geometry.
void
fitSavedSegments(const pcl::HierarchicalPrimitiveSegmentation<pcl::PointXYZ>& seg,
                 const hps::SegmentationParameters& params,
                 hps_viewer::SavedSegmentation& saved)
{
  const hps::SegmentFitOptions fit = hps::segmentFitOptions(params);
  const hps::PointData& data = seg.getPointGeometry().data;
  saved.primitives.assign(saved.ids.size(), pcl::SegmentPrimitive());
  for (std::size_t s = 0; s < saved.ids.size(); ++s) {
    std::vector<hps::PointIndex> points; // tree points
    double weight = 0;
    for (const pcl::index_t i : saved.clusters[s].indices) {
      const std::int64_t p = seg.getTreePointOfIndex(i);
      if (p < 0)
        continue;
      points.push_back(static_cast<hps::PointIndex>(p));
      weight += data.weights.empty() ? 1.0 : data.weights[points.back()];
    }
    std::sort(points.begin(), points.end()); // as the method's own fits read them
    pcl::SegmentPrimitive& primitive = saved.primitives[s];
    primitive.size = saved.clusters[s].indices.size();
    const hps::PrimitiveFit result =
        hps::fitSegment(hps::PointSubset::of(data, points.data(), points.size()), fit);
    if (!result.ok() || weight <= 0)
      continue;
    primitive.type = result.type();
    primitive.coefficients = hps::toModelCoefficients(seg.getFrame().toInput(result.primitive));
    primitive.rms = std::sqrt(result.residual / weight); // the frame's diagonal is 1
    primitive.fitted = true;
  }
  saved.details = "types fitted here (no SEGMENTS.json given)";
}

} // namespace

int
main(int argc, char** argv)
{
  if (argc < 2) {
    printHelp(argv[0]);
    return kExitUsage;
  }
  if (find_switch(argc, argv, "-h") || find_switch(argc, argv, "--help")) {
    printHelp(argv[0]);
    return 0;
  }
  std::string input;
  const std::string problem = checkArguments(argc, argv, input);
  if (!problem.empty())
    return failure(kExitUsage, problem);
  // A saved SEGMENTS.json: read first, its parameters are the base of the recomputation.
  const std::string json_path = segmentsJsonPath(argc, argv);
  std::optional<hps::SegmentsDocument> json;
  if (!json_path.empty()) {
    try {
      json = hps::readSegmentsJson(json_path);
    } catch (const std::exception& e) {
      return failure(kExitInput, e.what());
    }
  }
  hps::SegmentationParameters params;
  ViewOptions view;
  try {
    params = parameters(argc, argv, json ? json->parameters : hps::SegmentationParameters());
    view = viewOptions(argc, argv);
  } catch (const std::exception& e) { // a bad option or config file
    return failure(kExitUsage, e.what());
  }

  pcl::console::TicToc tt;
  tt.tic();
  print_highlight("Loading ");
  print_value("%s ", input.c_str());
  hps::LoadedCloud cloud;
  try {
    // A mesh: the 100,000 points hps_segment samples from it by default (the same seed).
    cloud = hps::loadCloudOrMesh(input);
  } catch (const std::exception& e) {
    print_info("[failed]\n");
    return failure(kExitInput, e.what()); // FileError: "FILE: problem"
  }
  const bool use_normals =
      cloud.normalsComplete() && !find_switch(argc, argv, "--estimate-normals");
  print_info("[done, ");
  print_value("%g", tt.toc());
  print_info(" ms : ");
  print_value("%zu", cloud.points->size());
  print_info(" points (%zu valid), normals %s]\n", cloud.valid_points,
             use_normals ? "from the file" : "estimated");
  // A saved result: hps_segment's labelled PCD (label and rgb fields; the generator's
  // ground truth has a label but no rgb), or any labelled PCD with its SEGMENTS.json; checked
  // against the cloud and the JSON before the long part.
  std::optional<hps_viewer::SavedSegmentation> saved;
  try {
    const bool labelled = hasField(cloud, "label") && cloud.format.rfind("pcd", 0) == 0;
    if (!labelled && json)
      throw hps::FileError(input, "has no label field: --segments " + json_path +
                                      " needs hps_segment's labelled PCD (its -o output)");
    if (labelled && !json && !hasField(cloud, "rgb"))
      print_info("(%s: a label field without rgb is not hps_segment's output: segmenting "
                 "it)\n",
                 input.c_str());
    else if (labelled)
      saved = savedSegments(input, cloud, readFileLabels(input, cloud.points->size()),
                            json_path, json ? &*json : nullptr);
  } catch (const std::exception& e) {
    return failure(kExitInput, e.what());
  }
  if (saved) {
    print_highlight("Saved result ");
    print_info("(");
    print_value("%zu", saved->ids.size());
    print_info(" segments: %s%s%s): shown as saved; the hierarchy is recomputed for the "
               "walk%s\n",
               saved->source.c_str(), json ? ", " : "",
               json ? ("segments from " + json_path).c_str() : "",
               json ? " with its parameters" : "");
    if (json && json->input.normals == "from file" && !use_normals)
      print_warn("[hps_viewer] %s was segmented with its file's normals; the labelled cloud "
                 "has none, so the recomputed tree uses estimated ones and may differ from "
                 "hps_segment's\n",
                 json->input.path.c_str());
  }
  if (view.select >= static_cast<long>(cloud.points->size()))
    return failure(kExitUsage, "--select " + std::to_string(view.select) + ": " + input +
                                   " has " + std::to_string(cloud.points->size()) + " points");
  if (view.select >= 0 && !pcl::isFinite((*cloud.points)[view.select]))
    return failure(kExitUsage, "--select " + std::to_string(view.select) +
                                   ": the point has no finite coordinates");
  std::string why;
  if (!hps_viewer::xDisplayAvailable(why)) // before the long part: VTK would abort later
    return failure(kExitDisplay,
                   "cannot open a window: " + why +
                       " (for an image without a screen: xvfb-run -a -s \"-screen 0 "
                       "1280x1024x24\" hps_viewer INPUT --screenshot OUT.png)");

  pcl::HierarchicalPrimitiveSegmentation<pcl::PointXYZ> seg;
  seg.setInputCloud(cloud.points);
  if (use_normals)
    seg.setInputNormals(cloud.normals);
  seg.setParameters(params);
  std::string stage;
  seg.setProgressCallback([&stage](const std::string& now, double) {
    if (now != stage)
      std::fprintf(stderr, "[hps_viewer] %s\n", (stage = now).c_str());
  });
  std::vector<pcl::PointIndices> clusters;
  tt.tic();
  print_highlight("Segmenting ");
  print_info("(cut ");
  print_value("%s", hps::toString(params.cut));
  print_info(") ");
  std::fflush(stdout);
  try {
    seg.extract(clusters);
  } catch (const std::exception& e) {
    print_info("[failed]\n");
    return failure(kExitProcessing, std::string("segmentation failed: ") + e.what());
  }
  if (clusters.empty()) {
    print_info("[failed]\n");
    return failure(kExitProcessing,
                   "segmentation of " + input + " failed (see the message above)");
  }
  print_info("[done, ");
  print_value("%g", tt.toc());
  print_info(" ms : ");
  print_value("%zu", clusters.size());
  print_info(" segments%s]\n", saved ? " in the live cut of the recomputed tree" : "");
  if (saved && !json) {
    tt.tic();
    print_highlight("Fitting ");
    print_info("the saved segments ");
    fitSavedSegments(seg, params, *saved);
    print_info("[done, ");
    print_value("%g", tt.toc());
    print_info(" ms]\n");
  }
  if (saved)
    print_info("Showing the SAVED segmentation (%zu segments, %s); the cut keys [ ] m switch "
               "to a live cut of the recomputed tree\n",
               saved->ids.size(), saved->details.c_str());

  hps_viewer::ViewerOptions options;
  options.input = input;
  options.width = view.width;
  options.height = view.height;
  options.offscreen = !view.screenshot.empty();
  options.text = !find_switch(argc, argv, "--no-text");
  options.back_faces = find_switch(argc, argv, "--back-faces");
  options.turn = view.turn;
  hps_viewer::HierarchyViewer viewer(seg, cloud.points, std::move(clusters), options,
                                     std::move(saved));
  if (view.select >= 0) {
    if (!viewer.selectPoint(static_cast<pcl::index_t>(view.select)))
      return failure(kExitUsage, "--select " + std::to_string(view.select) +
                                     ": the point is not in the tree");
    viewer.walk(static_cast<int>(view.level));
  }
  for (const std::string& key : view.keys)
    if (!viewer.pressKey(key))
      return failure(kExitUsage,
                     "--keys: '" + key + "' is not a key of hps_viewer (see --help)");

  if (!view.screenshot.empty()) {
    tt.tic();
    print_highlight("Writing ");
    print_value("%s ", view.screenshot.c_str());
    if (!viewer.saveScreenshot(view.screenshot)) {
      print_info("[failed]\n");
      return failure(kExitProcessing, view.screenshot + ": the screenshot was not written");
    }
    print_info("[done, ");
    print_value("%g", tt.toc());
    print_info(" ms : %dx%d]\n", view.width, view.height);
    // For scripts: what the image should show.
    std::string colours;
    for (std::size_t s = 0; s < viewer.segmentCount(); ++s)
      colours += (s ? "," : "") + hexColour(viewer.segmentColour(s));
    std::printf("segmentation: %s\nsegments: %zu\nsegment colours: %s\nselected points: "
                "%zu\n",
                viewer.showingSaved() ? "saved" : "live", viewer.segmentCount(),
                colours.c_str(), viewer.selection().size());
    return 0;
  }
  hps_viewer::HierarchyViewer::printKeys();
  viewer.run();
  return 0;
}
