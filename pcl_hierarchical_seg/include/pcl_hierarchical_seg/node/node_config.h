#pragma once
/// \file node_config.h
/// \brief The configuration of hps_node: where clouds come from, where results go, and the
/// segmentation parameters, read from one YAML file (config/node.yaml).
///
/// \code
/// input:
///   source: directory             # directory | stdin
///   directory: /data/scans        # the watched directory (source: directory)
///   patterns: ["*.pcd", "*.ply", "*.xyz", "*.txt"]  # file names taken (case-insensitive)
///   watch: auto                   # auto | inotify | poll
///   poll_interval: 0.5            # seconds between directory scans
///   settle_time: 1.0              # seconds a file must stay unchanged to count as complete
///   stdin_name: stdin             # source stdin: clouds are named stdin_000001, ...
///   estimate_normals: false       # ignore the files' normals
/// output:
///   directory: /data/segmented
///   labelled_cloud: true          # NAME.labelled.pcd
///   segments_json: true           # NAME.segments.json
///   tree_json: false              # NAME.tree.json
///   binary: true                  # binary PCD (false: ASCII)
/// segmentation:                   # io/config.h: any key of config/default.yaml
///   k_normals: 20
/// \endcode
/// Every key is optional (the defaults are those above; input.directory and
/// output.directory have none, the command line may give them). Relative paths are taken
/// relative to the current directory, as on the command line. Unknown keys, values of the
/// wrong kind, keys given twice and values out of range are errors naming the file, the line
/// and the key; the segmentation section has the messages of io/config.h, with the lines of
/// the node file.

#include <pcl_hierarchical_seg/core/mesh_sampling.h>
#include <pcl_hierarchical_seg/core/segmentation_pipeline.h>
#include <pcl_hierarchical_seg/io/file_error.h>

#include <string>
#include <vector>

namespace hps::node {

/// Where clouds come from.
enum class InputSource
{
  Directory, ///< files dropped into input.directory
  Stdin      ///< PCD clouds one after another on standard input
};

/// How the input directory is watched.
enum class WatchMode
{
  Auto,    ///< inotify where it works, else polling
  Inotify, ///< inotify, or fail at startup
  Poll     ///< a scan every poll_interval
};

/// Everything hps_node is configured with.
struct NodeConfig
{
  InputSource source = InputSource::Directory;
  std::string input_directory;
  /// Shell patterns (fnmatch) of the file names taken, matched case-insensitively.
  std::vector<std::string> patterns = { "*.pcd", "*.ply", "*.xyz", "*.txt", "*.stl", "*.off" };
  WatchMode watch = WatchMode::Auto;
  double poll_interval = 0.5; ///< seconds, > 0
  double settle_time = 1.0;   ///< seconds, >= 0
  std::string stdin_name = "stdin";
  bool estimate_normals = false;
  /// Points sampled from an .stl or .off input (io/mesh_io.h), 1 to 100,000,000.
  std::size_t mesh_points = kDefaultMeshPoints;

  std::string output_directory;
  bool labelled_cloud = true;
  bool segments_json = true;
  bool tree_json = false;
  bool binary = true;

  SegmentationParameters segmentation;
};

/// "directory", "stdin".
const char*
toString(InputSource source);
/// "auto", "inotify", "poll".
const char*
toString(WatchMode mode);

/// Reads node configuration text (see the file comment); `source` names it in errors.
/// Keys not given keep their defaults. Does not check that the directories are given: see
/// checkNodeConfig().
/// \throws FileError naming `source` and the problem, with the line where there is one.
NodeConfig
parseNodeConfig(const std::string& yaml, const std::string& source);

/// parseNodeConfig() of a file. \throws FileError
NodeConfig
readNodeConfigFile(const std::string& path);

/// Checks a configuration after the command line has had its say: a directory input needs
/// input.directory, every run needs output.directory and at least one output, and the output
/// directory must not be the input directory.
/// \throws std::invalid_argument saying what is missing or wrong.
void
checkNodeConfig(const NodeConfig& config);

/// The configuration as YAML that parseNodeConfig() reads back to the same configuration.
std::string
nodeConfigToYaml(const NodeConfig& config);

} // namespace hps::node
