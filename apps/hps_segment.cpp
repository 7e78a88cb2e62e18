// hps_segment: segments a point cloud into planes, spheres, cylinders, cones and tori with
// pcl::HierarchicalPrimitiveSegmentation and writes the labelled cloud (PCD: x y z rgb label),
// optionally the segments' primitives (JSON) and the cluster tree (JSON). The method lives in
// the library; this file parses arguments, reports and writes.

#include <pcl_hierarchical_seg/hierarchical_primitive_segmentation.h>
#include <pcl_hierarchical_seg/io/cloud_io.h>
#include <pcl_hierarchical_seg/io/config.h>
#include <pcl_hierarchical_seg/io/mesh_io.h>
#include <pcl_hierarchical_seg/io/segment_json.h>
#include <pcl_hierarchical_seg/io/segmentation_job.h>

#include <pcl/console/parse.h>
#include <pcl/console/print.h>
#include <pcl/console/time.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <unistd.h>
#include <vector>

#include "dendrogram/dendrogram.h"

using namespace pcl::console;

namespace {

namespace fs = std::filesystem;

// Exit codes (docs/APPS.md).
constexpr int kExitUsage = 1;
constexpr int kExitInput = 2;
constexpr int kExitProcessing = 3;

const hps::SegmentationParameters kDefaults;

// --quiet: PCL 1.13's print_highlight and print_value print at every verbosity level
// (print_info honours it), so they go through these.
bool g_quiet = false;

template <typename... Args>
void
highlight(const char* format, Args... args)
{
  if (!g_quiet)
    print_highlight(format, args...);
}

template <typename... Args>
void
value(const char* format, Args... args)
{
  if (!g_quiet)
    print_value(format, args...);
}

/// A one-line error, as PCL's tools print them; returns the exit status.
int
failure(int status, const std::string& message)
{
  print_error("[hps_segment] %s\n", message.c_str());
  return status;
}

/// One option of the help text; `default_value` is printed highlighted, as PCL's tools do.
void
printOption(const char* option, const char* what, const std::string& default_value = "")
{
  print_info("    %-22s  %s", option, what);
  if (!default_value.empty()) {
    print_info(" (default: ");
    print_value("%s", default_value.c_str());
    print_info(")");
  }
  print_info("\n");
}

std::string
text(const hps::ParameterValue& value)
{
  if (const auto* list = std::get_if<std::vector<std::string>>(&value)) {
    std::string joined;
    for (const std::string& item : *list)
      joined += (joined.empty() ? "" : ",") + item;
    return joined;
  }
  return std::visit(
      [](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, bool>)
          return v ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::string>)
          return v;
        else if constexpr (std::is_same_v<T, std::int64_t>)
          return std::to_string(v);
        else if constexpr (std::is_same_v<T, double>) {
          char buffer[32];
          std::snprintf(buffer, sizeof buffer, "%g", v);
          return buffer;
        } else
          return "";
      },
      value);
}

/// The default of a parameter as help text shows it.
std::string
defaultOf(const std::string& name)
{
  for (const hps::NamedParameter& p : hps::listParameters(kDefaults))
    if (p.name == name)
      return text(p.value);
  return "";
}

void
printHelp(const char* program)
{
  print_info(
      "Segments a point cloud into planes, spheres, cylinders, cones and tori\n"
      "(\"Hierarchical Structure Recovery of Point-Sampled Surfaces\") and writes every\n"
      "point's segment label, and optionally each segment's primitive and the cluster "
      "tree.\n\n");
  print_info("Syntax is: %s INPUT -o OUTPUT.pcd [options]\n", program);
  print_info("  INPUT is a .pcd (any point type with x y z; normal_x/y/z are used), .ply, or\n"
             "  .xyz/.txt (x y z [nx ny nz] a line) cloud, or an .stl/.off mesh, sampled\n"
             "  uniformly by area (--mesh-points; OUTPUT then holds the samples). Options:\n");
  printOption("-o OUTPUT.pcd", "the labelled cloud: x y z rgb label, one point per input");
  printOption("", "point in input order; label 4294967295 where there is no segment");
  printOption("--json FILE.json", "the segments: type, named parameters, PCL coefficients,");
  printOption("", "size, RMS; the parameters used, the timings");
  printOption("--tree-out FILE.json", "the cluster tree of Algorithm 1 (inner nodes)");
  printOption("--dendrogram-out F", "a picture of the tree's last 300 merges, .png or .svg");
  printOption("--ascii", "write an ASCII PCD", "binary");
  printOption("--mesh-points N", "points sampled from an .stl or .off INPUT", "100000");
  printOption("--config FILE.yaml",
              "parameters from a YAML file (config/default.yaml lists all)");
  printOption("--cut NAME", "inlier_test | stop_at_first_violation |", defaultOf("cut"));
  printOption("", "skip_violating_merges | segment_count");
  printOption("--epsilon E", "relative RMS threshold (fraction of the bbox diagonal);",
              defaultOf("epsilon"));
  printOption("", "selects --cut stop_at_first_violation unless a cut is given");
  printOption("--segments N", "number of segments; selects --cut segment_count");
  printOption("--k-graph K", "neighbours of the connectivity graph", defaultOf("k_graph"));
  printOption("--k-normals K", "neighbours for normals (20 clean, 40 noisy)",
              defaultOf("k_normals"));
  printOption("--primitives LIST", "types to use, e.g. plane,cylinder", "all");
  printOption("--threads T", "OpenMP threads, 0 for all cores", defaultOf("threads"));
  printOption("--set NAME=VALUE", "any parameter of config/default.yaml (repeatable)");
  printOption("--estimate-normals", "ignore the file's normals and estimate them");
  printOption("--print-config", "print the effective parameters as YAML and exit");
  printOption("-q, --quiet", "print errors only");
  printOption("-v, --verbose", "also print the parameters, the stage timings, the segments");
  printOption("-h, --help", "this text");
  print_info("  Command-line options override the config file. Exit status: 0 success, 1 bad\n"
             "  arguments or config, 2 bad input file, 3 segmentation or writing failed.\n");
}

const std::set<std::string> kValueOptions = {
  "-o",        "--json",     "--tree-out",       "--config",      "--cut",
  "--epsilon", "--segments", "--k-graph",        "--k-normals",   "--primitives",
  "--threads", "--set",      "--dendrogram-out", "--mesh-points",
};
const std::set<std::string> kSwitches = {
  "--ascii", "--estimate-normals", "--print-config", "-q", "--quiet", "-v", "--verbose", "-h",
  "--help"
};

/// The command line checked for shape: every option known and given at most once (--set
/// may repeat), every value present, exactly one input (unless --print-config).
struct Arguments
{
  std::vector<std::string> inputs;
  std::vector<std::string> settings; ///< --set values, in order
  std::string error;
};

Arguments
checkArguments(int argc, char** argv)
{
  Arguments args;
  std::set<std::string> seen;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool value_option = kValueOptions.count(a) > 0;
    if (!value_option && !kSwitches.count(a)) {
      if (a.size() > 1 && a[0] == '-' && !(std::isdigit(static_cast<unsigned char>(a[1])))) {
        args.error = "unknown option '" + a + "' (see --help)";
        return args;
      }
      args.inputs.push_back(a);
      continue;
    }
    if (a != "--set" && !seen.insert(a).second) {
      args.error = "option " + a + " is given twice";
      return args;
    }
    if (!value_option)
      continue;
    if (i + 1 >= argc) {
      args.error = "option " + a + " needs a value";
      return args;
    }
    ++i;
    if (a == "--set")
      args.settings.push_back(argv[i]);
  }
  return args;
}

/// Sets a parameter from command-line text; throws std::invalid_argument naming the option.
void
setFromText(hps::SegmentationParameters& params, const std::string& option,
            const std::string& name, const std::string& value)
{
  try {
    hps::setParameter(params, name, hps::parameterValueFromText(value));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(option + ": " + e.what());
  }
}

/// The parameters: the defaults, then the config file, then the command line.
/// \throws hps::FileError (the config file), std::invalid_argument (an option)
hps::SegmentationParameters
effectiveParameters(int argc, char** argv, const Arguments& args)
{
  hps::SegmentationParameters params;
  std::string config;
  if (parse_argument(argc, argv, "--config", config) >= 0)
    params = hps::readConfigFile(config);
  const std::pair<const char*, const char*> kOptions[] = {
    { "--k-graph", "k_graph" }, { "--k-normals", "k_normals" },
    { "--threads", "threads" }, { "--primitives", "primitives" },
    { "--epsilon", "epsilon" }, { "--segments", "segment_count" },
    { "--cut", "cut" },
  };
  std::string value;
  for (const auto& [option, name] : kOptions)
    if (parse_argument(argc, argv, option, value) >= 0)
      setFromText(params, option, name, value);
  for (const std::string& setting : args.settings) {
    const auto eq = setting.find('=');
    if (eq == std::string::npos || eq == 0)
      throw std::invalid_argument("--set: expected NAME=VALUE, got '" + setting + "'");
    setFromText(params, "--set " + setting.substr(0, eq), setting.substr(0, eq),
                setting.substr(eq + 1));
  }
  // --epsilon and --segments choose the cut that reads them, unless a cut is named.
  const bool cut_given = find_argument(argc, argv, "--cut") >= 0;
  if (!cut_given && find_argument(argc, argv, "--segments") >= 0)
    params.cut = hps::CutMethod::SegmentCount;
  else if (!cut_given && find_argument(argc, argv, "--epsilon") >= 0 &&
           params.cut == hps::CutMethod::InlierTest)
    params.cut = hps::CutMethod::StopAtFirstViolation;
  if (find_argument(argc, argv, "--segments") >= 0 &&
      params.cut != hps::CutMethod::SegmentCount)
    throw std::invalid_argument("--segments needs --cut segment_count (or no --cut)");
  try {
    hps::validateParameters(params);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(e.what()) +
                                (config.empty() ? "" : " (after " + config + ")"));
  }
  return params;
}

/// Checks an output path before the work starts: its directory exists, it is not a
/// directory, and it is none of the other paths.
std::string
checkOutput(const std::string& option, const std::string& path, std::vector<std::string>& taken)
{
  std::error_code ec;
  const fs::path parent = fs::absolute(fs::path(path), ec).parent_path();
  if (!fs::is_directory(parent, ec))
    return option + " " + path + ": no such directory '" + parent.string() + "'";
  if (fs::is_directory(path, ec))
    return option + " " + path + ": is a directory";
  for (const std::string& other : taken)
    if (fs::weakly_canonical(other, ec) == fs::weakly_canonical(path, ec))
      return option + " " + path + " would overwrite " + other;
  taken.push_back(path);
  return "";
}

/// Progress of the class's stages on stderr: one line a stage, or an updating percentage on
/// a terminal.
class Progress
{
public:
  explicit Progress(bool enabled) : enabled_(enabled), tty_(isatty(fileno(stderr)) != 0)
  {}

  void
  operator()(const std::string& stage, double fraction)
  {
    if (!enabled_)
      return;
    const int percent = static_cast<int>(fraction * 100);
    if (stage != stage_) {
      if (tty_ && !stage_.empty())
        std::fprintf(stderr, "\n");
      stage_ = stage;
      last_percent_ = -1;
      if (!tty_)
        std::fprintf(stderr, "[hps_segment] %s\n", stage.c_str());
    }
    if (tty_ && percent != last_percent_) {
      std::fprintf(stderr, "\r[hps_segment] %-12s %3d%%", stage.c_str(), percent);
      last_percent_ = percent;
    }
    std::fflush(stderr);
  }
  /// Ends an open terminal line.
  void
  finish()
  {
    if (enabled_ && tty_ && !stage_.empty())
      std::fprintf(stderr, "\n");
    stage_.clear();
  }

private:
  bool enabled_, tty_;
  std::string stage_;
  int last_percent_ = -1;
};

void
printTimings(const hps::StageTimings& t)
{
  print_info("  stage seconds: ");
  std::size_t column = 17;
  for (const auto& [name, seconds] : hps::namedStageTimes(t)) {
    if (column > 72) {
      print_info(",\n    ");
      column = 4;
    } else if (column > 17) {
      print_info(", ");
    }
    print_info("%s ", name.c_str());
    value("%.3f", seconds);
    column += name.size() + 8;
  }
  print_info(", total ");
  value("%.3f", t.total());
  print_info("\n");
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
  const Arguments args = checkArguments(argc, argv);
  if (!args.error.empty())
    return failure(kExitUsage, args.error);
  const bool quiet = find_switch(argc, argv, "-q") || find_switch(argc, argv, "--quiet");
  const bool verbose = find_switch(argc, argv, "-v") || find_switch(argc, argv, "--verbose");
  if (quiet && verbose)
    return failure(kExitUsage, "--quiet and --verbose contradict each other");
  // Quiet: PCL's errors and ours only.
  setVerbosityLevel(quiet ? L_ERROR : L_INFO);
  g_quiet = quiet;

  hps::SegmentationParameters params;
  try {
    params = effectiveParameters(argc, argv, args);
  } catch (const std::exception& e) { // a bad config file or option
    return failure(kExitUsage, e.what());
  }
  if (find_switch(argc, argv, "--print-config")) {
    std::printf("%s", hps::parametersToYaml(params).c_str());
    return 0;
  }

  if (args.inputs.size() != 1)
    return failure(kExitUsage, args.inputs.empty()
                                   ? "missing INPUT (see --help)"
                                   : "one INPUT expected, got " +
                                         std::to_string(args.inputs.size()) + " ('" +
                                         args.inputs[0] + "', '" + args.inputs[1] + "', ...)");
  const std::string input = args.inputs[0];
  std::string output, json_output, tree_output, dendrogram_output;
  parse_argument(argc, argv, "-o", output);
  parse_argument(argc, argv, "--json", json_output);
  parse_argument(argc, argv, "--tree-out", tree_output);
  parse_argument(argc, argv, "--dendrogram-out", dendrogram_output);
  if (!dendrogram_output.empty() && hps::lowerCaseExtension(dendrogram_output) != ".png" &&
      hps::lowerCaseExtension(dendrogram_output) != ".svg")
    return failure(kExitUsage,
                   "--dendrogram-out " + dendrogram_output + ": name it .png or .svg");
  std::size_t mesh_points = hps::kDefaultMeshPoints;
  if (std::string text; parse_argument(argc, argv, "--mesh-points", text) >= 0) {
    try {
      mesh_points = hps::meshPointsFromText(text);
    } catch (const std::invalid_argument& e) {
      return failure(kExitUsage, std::string("--mesh-points: ") + e.what());
    }
  }
  if (output.empty())
    return failure(kExitUsage, "missing -o OUTPUT.pcd");
  if (hps::lowerCaseExtension(output) != ".pcd")
    return failure(kExitUsage, "-o " + output +
                                   ": the labelled cloud is written as PCD; name "
                                   "it .pcd");
  std::vector<std::string> taken = { input };
  for (const auto& [option, path] :
       { std::make_pair("-o", output), std::make_pair("--json", json_output),
         std::make_pair("--tree-out", tree_output),
         std::make_pair("--dendrogram-out", dendrogram_output) }) {
    if (path.empty())
      continue;
    const std::string problem = checkOutput(option, path, taken);
    if (!problem.empty())
      return failure(kExitUsage, problem);
  }
  if (verbose) {
    highlight("Parameters:\n");
    print_info("%s", hps::parametersToYaml(params, false).c_str());
  }

  // ---- the input ----------------------------------------------------------------------
  pcl::console::TicToc tt;
  tt.tic();
  highlight("Loading ");
  value("%s ", input.c_str());
  hps::LoadedCloud cloud;
  try {
    cloud = hps::loadCloudOrMesh(input, mesh_points);
  } catch (const hps::FileError& e) {
    print_info("[failed]\n");
    return failure(kExitInput, e.what());
  } catch (const std::exception& e) { // e.g. out of memory
    print_info("[failed]\n");
    return failure(kExitInput, input + ": " + e.what());
  }
  const bool estimate_normals = find_switch(argc, argv, "--estimate-normals");
  const bool use_normals = hps::usesFileNormals(cloud, estimate_normals);
  print_info("[done, ");
  value("%g", tt.toc());
  print_info(" ms : ");
  value("%zu", cloud.points->size());
  print_info(" points (");
  value("%zu", cloud.valid_points);
  print_info(" valid), %s, normals ", cloud.format.c_str());
  value("%s", use_normals ? "from the file" : "estimated");
  print_info("]\n");
  if (cloud.hasNormals() && !cloud.normalsComplete() && !estimate_normals)
    print_warn("[hps_segment] %s: %zu valid points have no usable normal; estimating all "
               "normals\n",
               input.c_str(), cloud.valid_points - cloud.valid_normals);
  try {
    hps::checkEnoughPoints(cloud, params, input);
  } catch (const hps::FileError& e) {
    return failure(kExitInput, e.what());
  }

  // ---- the segmentation ---------------------------------------------------------------
  pcl::HierarchicalPrimitiveSegmentation<pcl::PointXYZ> seg;
  seg.setInputCloud(cloud.points);
  if (use_normals)
    seg.setInputNormals(cloud.normals);
  seg.setParameters(params);
  Progress progress(!quiet);
  seg.setProgressCallback(
      [&progress](const std::string& stage, double fraction) { progress(stage, fraction); });
  std::vector<pcl::PointIndices> clusters;
  tt.tic();
  highlight("Segmenting ");
  print_info("(cut ");
  value("%s", hps::toString(params.cut));
  print_info(") ");
  std::fflush(stdout);
  try {
    seg.extract(clusters);
  } catch (const std::exception& e) {
    progress.finish();
    print_info("[failed]\n");
    return failure(kExitProcessing, std::string("segmentation failed: ") + e.what());
  }
  progress.finish();
  if (clusters.empty()) {
    print_info("[failed]\n");
    return failure(kExitProcessing,
                   "segmentation of " + input + " failed (see the message above)");
  }
  const std::vector<std::uint32_t>& labels = seg.getPointLabels();
  const std::size_t unassigned =
      static_cast<std::size_t>(std::count(labels.begin(), labels.end(), hps::kUnlabelled));
  print_info("[done, ");
  value("%g", tt.toc());
  print_info(" ms : ");
  value("%zu", clusters.size());
  print_info(" segments (%s), ",
             hps::typeSummary(hps::segmentTypeCounts(seg.getSegmentPrimitives())).c_str());
  value("%zu", unassigned);
  print_info(" points without a segment]\n");
  if (verbose) {
    printTimings(seg.getTimings());
    print_info("  measured on the cloud (fractions of the diagonal): noise level ");
    value("%.3g", seg.getPointGeometry().noise_level);
    print_info(", point spacing ");
    value("%.3g", seg.getPointGeometry().spacing);
    print_info("\n");
    for (std::size_t s = 0; s < clusters.size(); ++s) {
      const pcl::SegmentPrimitive& p = seg.getSegmentPrimitives()[s];
      print_info("  segment %zu: ", s);
      value("%s", p.fitted ? hps::toString(p.type) : "unfitted");
      print_info(", %zu points, rms %.3g of the diagonal, coefficients [", p.size, p.rms);
      for (std::size_t c = 0; c < p.coefficients.values.size(); ++c)
        print_info(c ? ", %g" : "%g", p.coefficients.values[c]);
      print_info("]\n");
    }
  }

  // ---- the outputs --------------------------------------------------------------------
  const bool binary = !find_switch(argc, argv, "--ascii");
  std::vector<hps::OutputWriter> writers;
  writers.emplace_back(
      output, [&] { hps::saveLabelledCloud(output, *cloud.points, labels, {}, binary); });
  if (!json_output.empty())
    writers.emplace_back(json_output, [&] {
      hps::writeSegmentsJson(
          json_output, hps::segmentsDocument(seg, *cloud.points, clusters, input, use_normals));
    });
  if (!tree_output.empty())
    writers.emplace_back(tree_output, [&] {
      static_assert(std::is_same_v<pcl::Indices, std::vector<int>>,
                    "the tree writer takes int indices");
      hps::writeTreeJson(tree_output, seg.getHierarchy(), seg.getFrame(),
                         seg.getTreePointIndices());
    });
  if (!dendrogram_output.empty())
    writers.emplace_back(dendrogram_output, [&] {
      std::vector<std::uint32_t> tree_labels; // the segment of every tree point
      for (const pcl::index_t i : seg.getTreePointIndices())
        tree_labels.push_back(labels[static_cast<std::size_t>(i)]);
      hps_dendrogram::PictureOptions picture;
      const bool epsilon_cut = params.cut == hps::CutMethod::StopAtFirstViolation ||
                               params.cut == hps::CutMethod::SkipViolatingMerges;
      picture.cut_rms = epsilon_cut ? params.epsilon : 0;
      picture.title = fs::path(input).filename().string() + ": the last merges of " +
                      std::to_string(seg.getTreePointIndices().size()) + " points, " +
                      std::to_string(clusters.size()) + " segments (" +
                      hps::toString(params.cut) + ")";
      hps_dendrogram::writeDendrogram(
          dendrogram_output,
          hps_dendrogram::layoutDendrogram(seg.getHierarchy(), tree_labels, 300), picture);
    });
  // "Writing PATH [done, T ms]" a file; all or none of them stay.
  for (auto& [path, write] : writers)
    write = [&tt, path = path, write = std::move(write)] {
      tt.tic();
      highlight("Writing ");
      value("%s ", path.c_str());
      write();
    };
  try {
    hps::writeAllOrNone(writers, [&tt](const std::string&) {
      print_info("[done, ");
      value("%g", tt.toc());
      print_info(" ms]\n");
    });
  } catch (const std::exception& e) {
    print_info("[failed]\n");
    return failure(kExitProcessing, e.what());
  }
  return 0;
}
