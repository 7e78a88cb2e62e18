// hps_node: a long-running segmentation node without ROS. Clouds come from a watched
// directory (or PCD clouds on stdin), are segmented with the configured parameters, and their
// outputs are written atomically; one JSON line per cloud on stdout, the log on stderr. The
// loop lives in the library (node/pipeline_node.h); this file parses the command line and
// turns SIGINT/SIGTERM into a stop request.

#include <pcl_hierarchical_seg/node/node_config.h>
#include <pcl_hierarchical_seg/node/pipeline_node.h>
#include <pcl_hierarchical_seg/node/stop_signal.h>

#include <pcl/console/print.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

constexpr int kExitUsage = 1;

hps::node::StopSignal* g_stop = nullptr;

/// SIGINT/SIGTERM: the first asks the node to finish the cloud in hand and stop; a second
/// ends the process at once (what it held is redone by the next start).
extern "C" void
onStopSignal(int signal_number)
{
  if (g_stop->requested())
    _exit(128 + signal_number);
  g_stop->request(signal_number);
}

int
failure(int status, const std::string& message)
{
  std::fprintf(stderr, "[hps_node] %s\n", message.c_str());
  return status;
}

void
printHelp(const char* program)
{
  const hps::node::NodeConfig d;
  using pcl::console::print_info;
  print_info(
      "Segments every point cloud dropped into a directory (or streamed as PCD on stdin)\n"
      "with pcl::HierarchicalPrimitiveSegmentation, writes the results atomically and\n"
      "prints one JSON line per cloud on stdout (the log goes to stderr).\n\n");
  print_info("Syntax is: %s --config NODE.yaml [options]\n", program);
  print_info(
      "  --config FILE.yaml     the node's configuration: input, output, segmentation\n"
      "                         (config/node.yaml documents every key)\n"
      "  --input-dir DIR        watch DIR (overrides input.directory; source directory)\n"
      "  --stdin                read PCD clouds from stdin (input.source stdin)\n"
      "  --output-dir DIR       write the outputs to DIR (overrides output.directory)\n"
      "  --once                 process the inputs there now, then exit\n"
      "  --print-config         print the effective configuration as YAML and exit\n"
      "  --debug-delay-ms MS    test aid: pause MS after each claim and each output\n"
      "  -q, --quiet            log errors only\n"
      "  -v, --verbose          also log each cloud's stages\n"
      "  -h, --help             this text\n");
  print_info("  Defaults: patterns ");
  std::string patterns;
  for (const std::string& p : d.patterns)
    patterns += (patterns.empty() ? "" : ",") + p;
  pcl::console::print_value("%s", patterns.c_str());
  print_info(", watch ");
  pcl::console::print_value("%s", hps::node::toString(d.watch));
  print_info(", poll_interval ");
  pcl::console::print_value("%g s", d.poll_interval);
  print_info(", settle_time ");
  pcl::console::print_value("%g s", d.settle_time);
  print_info(
      ";\n  outputs NAME.labelled.pcd and NAME.segments.json (tree_json off), binary PCD.\n");
  print_info(
      "  Inputs move to DIR/processing/ while they are worked on, then to DIR/done/, or\n"
      "  to DIR/failed/ with NAME.error.json; a restart redoes what processing/ holds.\n"
      "  SIGINT/SIGTERM finish the cloud in hand and exit 0 (a second one exits at once).\n"
      "  Exit status: 0 done or stopped, 1 bad arguments or config, 2 cannot start\n"
      "  (directories, lock), 3 the node could not go on.\n");
}

/// The command line: options with values, switches; every option at most once.
struct Arguments
{
  std::map<std::string, std::string> values;
  std::map<std::string, bool> switches;
  std::string error;

  bool
  has(const std::string& option) const
  {
    return values.count(option) || switches.count(option);
  }
};

Arguments
parseArguments(int argc, char** argv)
{
  static const std::vector<std::string> kValueOptions = { "--config", "--input-dir",
                                                          "--output-dir", "--debug-delay-ms" };
  static const std::map<std::string, std::string> kSwitches = {
    { "--stdin", "--stdin" },
    { "--once", "--once" },
    { "--print-config", "--print-config" },
    { "-q", "--quiet" },
    { "--quiet", "--quiet" },
    { "-v", "--verbose" },
    { "--verbose", "--verbose" },
    { "-h", "--help" },
    { "--help", "--help" },
  };
  Arguments args;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto sw = kSwitches.find(a);
    if (sw != kSwitches.end()) {
      if (args.switches.count(sw->second)) {
        args.error = "option " + a + " is given twice";
        return args;
      }
      args.switches[sw->second] = true;
      continue;
    }
    if (std::find(kValueOptions.begin(), kValueOptions.end(), a) == kValueOptions.end()) {
      args.error =
          (a.size() > 1 && a[0] == '-' ? "unknown option '" : "unexpected argument '") + a +
          "' (see --help)";
      return args;
    }
    if (args.values.count(a)) {
      args.error = "option " + a + " is given twice";
      return args;
    }
    if (i + 1 >= argc) {
      args.error = "option " + a + " needs a value";
      return args;
    }
    args.values[a] = argv[++i];
  }
  return args;
}

/// A whole number of milliseconds in [0, 600000], or nullopt.
std::optional<int>
milliseconds(const std::string& text)
{
  if (text.empty() || text.size() > 6 ||
      text.find_first_not_of("0123456789") != std::string::npos)
    return std::nullopt;
  const int value = std::stoi(text);
  return value <= 600000 ? std::optional<int>(value) : std::nullopt;
}

} // namespace

int
main(int argc, char** argv)
{
  if (argc < 2) {
    printHelp(argv[0]);
    return kExitUsage;
  }
  const Arguments args = parseArguments(argc, argv);
  if (!args.error.empty())
    return failure(kExitUsage, args.error);
  if (args.has("--help")) {
    printHelp(argv[0]);
    return 0;
  }
  if (args.has("--quiet") && args.has("--verbose"))
    return failure(kExitUsage, "--quiet and --verbose contradict each other");
  if (args.has("--stdin") && args.has("--input-dir"))
    return failure(kExitUsage, "--stdin and --input-dir contradict each other");

  hps::node::NodeConfig config;
  try {
    if (args.has("--config"))
      config = hps::node::readNodeConfigFile(args.values.at("--config"));
  } catch (const hps::FileError& e) {
    return failure(kExitUsage, e.what());
  }
  if (args.has("--input-dir")) {
    config.source = hps::node::InputSource::Directory;
    config.input_directory = args.values.at("--input-dir");
  }
  if (args.has("--stdin"))
    config.source = hps::node::InputSource::Stdin;
  if (args.has("--output-dir"))
    config.output_directory = args.values.at("--output-dir");
  if (args.has("--print-config")) {
    std::printf("%s", hps::node::nodeConfigToYaml(config).c_str());
    return 0;
  }
  try {
    hps::node::checkNodeConfig(config);
  } catch (const std::invalid_argument& e) {
    return failure(kExitUsage, e.what());
  }

  hps::node::NodeOptions options;
  options.once = args.has("--once");
  options.verbosity = args.has("--quiet")     ? hps::node::Verbosity::Quiet
                      : args.has("--verbose") ? hps::node::Verbosity::Verbose
                                              : hps::node::Verbosity::Normal;
  if (args.has("--debug-delay-ms")) {
    const std::optional<int> delay = milliseconds(args.values.at("--debug-delay-ms"));
    if (!delay)
      return failure(kExitUsage, "--debug-delay-ms: expected 0 to 600000 milliseconds, got '" +
                                     args.values.at("--debug-delay-ms") + "'");
    options.debug_delay_ms = *delay;
  }

  // stdout carries the records only: they get their own descriptor, and anything else a
  // library prints to stdout goes to stderr with the log.
  std::fflush(stdout);
  const int records_fd = ::dup(STDOUT_FILENO);
  std::FILE* records = records_fd >= 0 ? ::fdopen(records_fd, "w") : nullptr;
  if (!records || ::dup2(STDERR_FILENO, STDOUT_FILENO) < 0)
    return failure(hps::node::kNodeExitStartup, "cannot set up stdout for the records");

  hps::node::StopSignal stop;
  g_stop = &stop;
  struct sigaction action
  {
  };
  action.sa_handler = onStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART; // waits use poll(), which a signal ends anyway
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  std::signal(SIGPIPE, SIG_IGN); // a closed stdout is reported, not fatal

  const int status = hps::node::runNode(config, options, records, stop);
  std::fclose(records);
  return status;
}
