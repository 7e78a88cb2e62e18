// hps_viewer: segments a point cloud with pcl::HierarchicalPrimitiveSegmentation and shows
// it coloured by segment, with a selection that walks the cluster tree (paper section 6.1):
// Shift+click a point, Ctrl+wheel to grow or shrink the selected cluster along its
// leaf-to-root path, its boundary refined on the fly. --screenshot renders one image and
// exits. This file parses arguments and reports; the window is apps/viewer/, the method the
// library.

#include <pcl_hierarchical_seg/hierarchical_primitive_segmentation.h>
#include <pcl_hierarchical_seg/io/cloud_io.h>
#include <pcl_hierarchical_seg/io/config.h>

#include <pcl/common/point_tests.h>
#include <pcl/console/parse.h>
#include <pcl/console/print.h>
#include <pcl/console/time.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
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
  print_info("  INPUT is a .pcd, .ply or .xyz/.txt cloud (as for hps_segment). Options:\n");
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

/// The defaults, then --config, then the options; --epsilon and --segments pick their cut
/// unless --cut names one (as hps_segment does).
hps::SegmentationParameters
parameters(int argc, char** argv)
{
  hps::SegmentationParameters params;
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
    if (parse_argument(argc, argv, option, value) >= 0) {
      try {
        hps::setParameter(params, name, hps::parameterValueFromText(value));
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string(option) + ": " + e.what());
      }
    }
  const bool cut_named = find_argument(argc, argv, "--cut") >= 0;
  if (find_argument(argc, argv, "--segments") >= 0) {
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

/// "#rrggbb" of a segment's colour.
std::string
hexColour(std::uint32_t label)
{
  const pcl::RGB c = pcl::segmentColour(label);
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", c.r, c.g, c.b);
  return buffer;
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
  hps::SegmentationParameters params;
  ViewOptions view;
  try {
    params = parameters(argc, argv);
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
    cloud = hps::loadCloud(input);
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
  print_info(" segments]\n");

  hps_viewer::ViewerOptions options;
  options.input = input;
  options.width = view.width;
  options.height = view.height;
  options.offscreen = !view.screenshot.empty();
  options.text = !find_switch(argc, argv, "--no-text");
  options.back_faces = find_switch(argc, argv, "--back-faces");
  options.turn = view.turn;
  hps_viewer::HierarchyViewer viewer(seg, cloud.points, std::move(clusters), options);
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
      colours += (s ? "," : "") + hexColour(static_cast<std::uint32_t>(s));
    std::printf("segments: %zu\nsegment colours: %s\nselected points: %zu\n",
                viewer.segmentCount(), colours.c_str(), viewer.selection().size());
    return 0;
  }
  hps_viewer::HierarchyViewer::printKeys();
  viewer.run();
  return 0;
}
