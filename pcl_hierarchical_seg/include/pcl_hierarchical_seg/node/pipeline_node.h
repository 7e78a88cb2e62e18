#pragma once
/// \file pipeline_node.h
/// \brief hps_node's loop: clouds in (a watched directory, or PCD clouds on stdin), the
/// segmentation, outputs out, one JSON record per cloud (docs/APPS.md, hps_node).
///
/// Directory input: at the start, what a killed node left in processing/ is processed again
/// (job_directories.h), and temporaries it left in the output directory are removed; then
/// every complete input (input_queue.h) is claimed, segmented, its outputs written
/// atomically, and moved to done/ (or to failed/ with NAME.error.json). Stdin input: the
/// clouds are cut from the stream (pcd_stream.h) and named STDIN_NAME_000001, ...; a cloud
/// that fails is kept as OUTPUT/failed/NAME.pcd beside NAME.pcd.error.json.
///
/// For an input NAME.EXT the outputs are OUTPUT/NAME.labelled.pcd, NAME.segments.json and
/// NAME.tree.json (those the configuration asks for), SEGMENTS.json last. A bad input never
/// stops the node: its record says why and the node goes on. A stop request (SIGINT,
/// SIGTERM) lets the cloud in hand finish, then the node returns.

#include <pcl_hierarchical_seg/io/segmentation_job.h>
#include <pcl_hierarchical_seg/node/node_config.h>
#include <pcl_hierarchical_seg/node/stop_signal.h>

#include <cstdio>
#include <string>

namespace hps::node {

/// How much the node says on stderr.
enum class Verbosity
{
  Quiet,  ///< errors only
  Normal, ///< start, one line per cloud, stop
  Verbose ///< also the stages of each cloud
};

/// How the node runs (the command line's part; the rest is NodeConfig).
struct NodeOptions
{
  /// Process the inputs there at the start (and what processing/ holds), then return; for
  /// stdin, the stream ends the run anyway.
  bool once = false;
  /// Test aid: sleep this long after claiming each input and after each output file, so that
  /// a test can kill the node while it holds an input.
  int debug_delay_ms = 0;
  Verbosity verbosity = Verbosity::Normal;
  /// Where stdin clouds are read from.
  int stdin_fd = 0;
};

/// The exit statuses of runNode().
constexpr int kNodeExitOk = 0;      ///< finished, or stopped on request
constexpr int kNodeExitStartup = 2; ///< directories missing or locked, inotify unavailable
constexpr int kNodeExitFatal = 3;   ///< the node cannot go on (an input cannot be moved, the
                                    ///< input directory vanished)

/// Runs the node until it is done (options.once, end of stdin) or `stop` is requested; one
/// JSON line per cloud goes to `records`, the log to stderr. `config` must have passed
/// checkNodeConfig(). Returns an exit status (kNodeExit*).
int
runNode(const NodeConfig& config, const NodeOptions& options, std::FILE* records,
        const StopSignal& stop);

/// The outputs of an input (file name NAME.EXT, or a stdin cloud's name) for a configuration:
/// OUTPUT/NAME.labelled.pcd, NAME.segments.json, NAME.tree.json; empty where not asked for.
SegmentationOutputs
outputsFor(const NodeConfig& config, const std::string& input_name);

} // namespace hps::node
