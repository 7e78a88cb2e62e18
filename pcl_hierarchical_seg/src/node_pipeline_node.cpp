#include <pcl_hierarchical_seg/io/cloud_io.h>
#include <pcl_hierarchical_seg/io/mesh_io.h>
#include <pcl_hierarchical_seg/node/directory_watcher.h>
#include <pcl_hierarchical_seg/node/input_queue.h>
#include <pcl_hierarchical_seg/node/job_directories.h>
#include <pcl_hierarchical_seg/node/pcd_stream.h>
#include <pcl_hierarchical_seg/node/pipeline_node.h>

#include <pcl/console/print.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdarg>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <poll.h>
#include <set>
#include <thread>
#include <unistd.h>

namespace hps::node {

namespace fs = std::filesystem;

namespace {

/// The node cannot go on (runNode returns kNodeExitFatal).
class FatalError : public std::runtime_error
{
  using std::runtime_error::runtime_error;
};

double
steadySeconds()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// Seconds for a record: to the microsecond (the clocks promise no more).
double
roundedSeconds(double seconds)
{
  return std::round(seconds * 1e6) / 1e6;
}

std::int64_t
wallNanoseconds()
{
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

/// "scan.pcd" -> "scan", "a.b.ply" -> "a.b".
std::string
stemOf(const std::string& name)
{
  const std::string stem = fs::path(name).stem().string();
  return stem.empty() ? name : stem;
}

const char*
signalName(int signal_number)
{
  switch (signal_number) {
  case SIGINT:
    return "SIGINT";
  case SIGTERM:
    return "SIGTERM";
  default:
    return "a stop request";
  }
}

/// What the loop shares: the configuration, the options, where records and the log go.
class Context
{
public:
  Context(const NodeConfig& config, const NodeOptions& options, std::FILE* records,
          const StopSignal& stop) :
    config(config),
    options(options), stop(stop), records_(records)
  {}

  const NodeConfig& config;
  const NodeOptions& options;
  const StopSignal& stop;
  std::size_t processed = 0, failed = 0;

  /// A log line on stderr, "[hps_node] ...", when the verbosity is at least `level`.
  __attribute__((format(printf, 3, 4))) void
  log(Verbosity level, const char* format, ...) const
  {
    if (options.verbosity < level)
      return;
    std::va_list args;
    va_start(args, format);
    std::string line = "[hps_node] ";
    char buffer[2048];
    std::vsnprintf(buffer, sizeof buffer, format, args);
    va_end(args);
    line += buffer;
    line += "\n";
    std::fputs(line.c_str(), stderr);
    std::fflush(stderr);
  }
  void
  error(const std::string& message) const
  {
    std::fprintf(stderr, "[hps_node] error: %s\n", message.c_str());
    std::fflush(stderr);
  }

  /// One JSON line on the records stream.
  void
  emit(const nlohmann::ordered_json& record)
  {
    const std::string line = record.dump() + "\n";
    if (std::fputs(line.c_str(), records_) < 0 || std::fflush(records_) != 0) {
      if (!records_failed_)
        error(std::string("cannot write the records to stdout: ") + std::strerror(errno));
      records_failed_ = true;
    }
  }

  void
  debugDelay() const
  {
    if (options.debug_delay_ms > 0) // sleep_for resumes after a signal: the job goes on
      std::this_thread::sleep_for(std::chrono::milliseconds(options.debug_delay_ms));
  }

private:
  std::FILE* records_;
  bool records_failed_ = false;
};

/// One cloud to process: how the record names it and where it is read from.
struct Job
{
  std::string input;     ///< the record's "input": the file as it arrived, or "stdin"
  std::string name;      ///< the outputs' base name
  std::string load_path; ///< where loadCloud reads it
  bool recovered = false;
  std::size_t stdin_index = 0; ///< 1, 2, ... for stdin clouds
};

/// How the log names a job: its input file, or its name for a stdin cloud.
const char*
logName(const Job& job)
{
  return job.stdin_index > 0 ? job.name.c_str() : job.input.c_str();
}

/// Where a finished job's input goes: done() / failed(error_json) move it and return its new
/// path. They throw FatalError when they cannot.
struct Disposal
{
  std::function<std::string()> done;
  std::function<std::string(const std::string&)> failed;
  std::string error_file;
};

nlohmann::ordered_json
startRecord(const Job& job)
{
  nlohmann::ordered_json record;
  record["input"] = job.input;
  if (job.stdin_index > 0)
    record["index"] = job.stdin_index;
  record["name"] = job.name;
  if (job.recovered)
    record["recovered"] = true;
  return record;
}

/// Per-stage progress on stderr when verbose: one line when a stage starts.
pcl::SegmentationProgressCallback
progressLog(const Context& context, const std::string& name)
{
  if (context.options.verbosity < Verbosity::Verbose)
    return {};
  auto stage = std::make_shared<std::string>();
  return [&context, name, stage](const std::string& now, double) {
    if (now != *stage) {
      *stage = now;
      context.log(Verbosity::Verbose, "%s: %s", name.c_str(), now.c_str());
    }
  };
}

/// Fills a failure into the record, hands the input to disposal.failed and emits.
void
recordFailure(Context& context, const Job& job, nlohmann::ordered_json& record, JobStage stage,
              const std::string& message, const Disposal& disposal)
{
  record["status"] = "failed";
  record["stage"] = toString(stage);
  record["error"] = message;
  if (!disposal.error_file.empty())
    record["error_file"] = disposal.error_file;
  ++context.failed;
  context.log(Verbosity::Quiet, "%s: failed: %s", logName(job), message.c_str());
  const std::string moved = disposal.failed(record.dump(2) + "\n");
  if (!moved.empty())
    record["moved_to"] = moved;
  context.emit(record);
}

/// Loads, segments and writes one cloud, moves its input, emits its record.
void
processJob(Context& context, const Job& job, const Disposal& disposal)
{
  const NodeConfig& config = context.config;
  nlohmann::ordered_json record = startRecord(job);
  const double start = steadySeconds();
  ++context.processed;
  context.debugDelay();
  LoadedCloud cloud;
  try {
    cloud = loadCloudOrMesh(job.load_path, config.mesh_points);
  } catch (const FileError& e) {
    recordFailure(context, job, record, JobStage::Input, job.input + ": " + e.problem(),
                  disposal);
    return;
  } catch (const std::exception& e) { // out of memory, ...
    recordFailure(context, job, record, JobStage::Input, job.input + ": " + e.what(), disposal);
    return;
  }
  const double load_seconds = steadySeconds() - start;

  const SegmentationOutputs outputs = outputsFor(config, job.name);
  SegmentationJobOptions options;
  options.input_path = job.input;
  options.estimate_normals = config.estimate_normals;
  options.progress = progressLog(context, logName(job));
  options.written = [&context](const std::string&) { context.debugDelay(); };
  SegmentationSummary summary;
  try {
    summary = runSegmentationJob(cloud, config.segmentation, outputs, options);
  } catch (const SegmentationJobError& e) {
    recordFailure(context, job, record, e.stage(), e.what(), disposal);
    return;
  } catch (const std::exception& e) {
    recordFailure(context, job, record, JobStage::Segmentation,
                  std::string("segmentation failed: ") + e.what(), disposal);
    return;
  }

  record["status"] = "done";
  record["format"] = cloud.format;
  record["points"] = summary.points;
  record["valid_points"] = summary.valid_points;
  record["normals"] = summary.normals_from_file ? "from file" : "estimated";
  record["segments"] = summary.segments;
  record["unassigned"] = summary.unassigned;
  record["types"] = summary.types;
  nlohmann::ordered_json timings;
  timings["load"] = roundedSeconds(load_seconds);
  for (const auto& [stage, seconds] : namedStageTimes(summary.timings))
    timings[stage] = roundedSeconds(seconds);
  timings["segmentation"] = roundedSeconds(summary.segmentation_seconds);
  timings["write"] = roundedSeconds(summary.writing_seconds);
  timings["total"] = roundedSeconds(steadySeconds() - start);
  record["timings"] = timings;
  nlohmann::ordered_json paths = nlohmann::ordered_json::object();
  for (const auto& [key, path] : { std::make_pair("labelled_cloud", outputs.labelled_cloud),
                                   std::make_pair("segments_json", outputs.segments_json),
                                   std::make_pair("tree_json", outputs.tree_json) })
    if (!path.empty())
      paths[key] = path;
  record["outputs"] = paths;
  const std::string moved = disposal.done();
  if (!moved.empty())
    record["moved_to"] = moved;
  context.log(Verbosity::Normal, "%s: %zu segments (%s) in %.2f s", logName(job),
              summary.segments, typeSummary(summary.types).c_str(),
              timings["total"].get<double>());
  context.emit(record);
}

/// Makes a directory (and its parents). \throws FileError
void
makeDirectory(const std::string& directory)
{
  std::error_code ec;
  fs::create_directories(directory, ec);
  if (!fs::is_directory(directory, ec))
    throw FileError(directory, "cannot create the directory" + (ec ? ": " + ec.message() : ""));
}

void
removeTemporaries(const Context& context, const std::string& directory)
{
  for (const std::string& name : removeStaleTemporaries(directory))
    context.log(Verbosity::Normal, "removed %s, a temporary file of a killed run",
                (fs::path(directory) / name).c_str());
}

// ---- directory input ------------------------------------------------------------------

Job
directoryJob(const JobDirectories& dirs, const std::string& name, bool recovered)
{
  Job job;
  job.input = dirs.inputPath(name);
  job.name = stemOf(name);
  job.load_path = dirs.processingPath(name);
  job.recovered = recovered;
  return job;
}

Disposal
directoryDisposal(const JobDirectories& dirs, const std::string& name)
{
  Disposal disposal;
  disposal.error_file = dirs.errorPath(name);
  disposal.done = [&dirs, name] {
    try {
      return dirs.markDone(name);
    } catch (const FileError& e) {
      throw FatalError(e.what());
    }
  };
  disposal.failed = [&dirs, name](const std::string& error_json) {
    try {
      return dirs.markFailed(name, error_json);
    } catch (const FileError& e) {
      throw FatalError(e.what());
    }
  };
  return disposal;
}

int
runDirectory(Context& context)
{
  const NodeConfig& config = context.config;
  const JobDirectories dirs(config.input_directory);
  dirs.create();
  makeDirectory(config.output_directory);
  const DirectoryLock input_lock(config.input_directory);
  const DirectoryLock output_lock(config.output_directory);
  removeTemporaries(context, config.output_directory);
  removeTemporaries(context, (fs::path(config.input_directory) / "failed").string());
  DirectoryWatcher watcher(config.input_directory, config.watch);
  if (watcher.usesInotify())
    context.log(Verbosity::Normal, "watching %s (inotify), writing to %s",
                config.input_directory.c_str(), config.output_directory.c_str());
  else
    context.log(Verbosity::Normal, "watching %s (a scan every %g s), writing to %s",
                config.input_directory.c_str(), config.poll_interval,
                config.output_directory.c_str());

  // What a killed node held: processed again, first.
  const std::vector<std::string> leftovers = dirs.leftovers();
  if (!leftovers.empty())
    context.log(Verbosity::Normal,
                "%zu input(s) left in %s by an earlier run: processing again", leftovers.size(),
                dirs.processingPath("").c_str());
  for (const std::string& name : leftovers) {
    if (context.stop.requested())
      break;
    processJob(context, directoryJob(dirs, name, true), directoryDisposal(dirs, name));
  }

  InputQueue queue(config.settle_time);
  std::set<std::string> snapshot; // --once: the inputs there at the start
  if (context.options.once)
    for (const FileObservation& file : scanDirectory(config.input_directory, config.patterns))
      snapshot.insert(file.name);
  std::set<std::string> unclaimable; // reported once, then left alone
  std::vector<std::string> renamed;
  while (!context.stop.requested()) {
    for (const std::string& name : renamed)
      queue.markRenamedIn(name);
    queue.observe(scanDirectory(config.input_directory, config.patterns), steadySeconds());
    std::vector<std::string> ready = queue.ready(steadySeconds(), wallNanoseconds());
    if (context.options.once) {
      for (auto it = snapshot.begin(); it != snapshot.end();)
        it =
            queue.contains(*it) && !unclaimable.count(*it) ? std::next(it) : snapshot.erase(it);
      if (snapshot.empty())
        break;
      ready.erase(std::remove_if(ready.begin(), ready.end(),
                                 [&](const std::string& n) { return !snapshot.count(n); }),
                  ready.end());
    }
    ready.erase(std::remove_if(ready.begin(), ready.end(),
                               [&](const std::string& n) { return unclaimable.count(n) > 0; }),
                ready.end());
    if (!ready.empty()) {
      const std::string name = ready.front();
      queue.remove(name);
      snapshot.erase(name);
      bool claimed = false;
      try {
        claimed = dirs.claim(name);
      } catch (const FileError& e) {
        context.error(std::string(e.what()) + "; leaving it where it is");
        unclaimable.insert(name);
      }
      if (claimed)
        processJob(context, directoryJob(dirs, name, false), directoryDisposal(dirs, name));
      renamed.clear();
      continue;
    }
    renamed = watcher.wait(config.poll_interval, context.stop);
  }
  return kNodeExitOk;
}

// ---- stdin input ------------------------------------------------------------------------

/// Reads the node's stdin: blocks until bytes come, the stream ends, or a stop is requested
/// between clouds (then it reports the end).
class StdinSource
{
public:
  StdinSource(const Context& context, const PcdStreamSplitter*& splitter) :
    context_(context), splitter_(splitter)
  {}

  std::size_t
  operator()(char* buffer, std::size_t size) const
  {
    for (;;) {
      const bool stopping = context_.stop.requested();
      if (stopping && !(splitter_ && splitter_->inCloud()))
        return 0;
      pollfd fds[2] = { { context_.options.stdin_fd, POLLIN, 0 },
                        { context_.stop.fd(), POLLIN, 0 } };
      // Once stopping, the stop pipe stays readable: wait for the cloud's bytes only.
      if (::poll(fds, stopping ? 1 : 2, -1) < 0 && errno != EINTR)
        return 0;
      if (fds[0].revents & POLLNVAL) {
        context_.error("stdin is closed");
        return 0;
      }
      if (!(fds[0].revents & (POLLIN | POLLHUP | POLLERR)))
        continue;
      const ssize_t got = ::read(context_.options.stdin_fd, buffer, size);
      if (got >= 0)
        return static_cast<std::size_t>(got);
      if (errno != EINTR && errno != EAGAIN) {
        context_.error(std::string("cannot read stdin: ") + std::strerror(errno));
        return 0;
      }
    }
  }

private:
  const Context& context_;
  const PcdStreamSplitter*& splitter_;
};

int
runStdin(Context& context)
{
  const NodeConfig& config = context.config;
  makeDirectory(config.output_directory);
  const DirectoryLock output_lock(config.output_directory);
  const std::string failed_dir = (fs::path(config.output_directory) / "failed").string();
  removeTemporaries(context, config.output_directory);
  removeTemporaries(context, failed_dir);
  // The cloud being read, as a file for loadCloud; hidden, and ours alone (the lock).
  const std::string staging =
      (fs::path(config.output_directory) / ".hps_node_stdin.pcd").string();
  context.log(Verbosity::Normal, "reading PCD clouds from stdin, writing to %s",
              config.output_directory.c_str());

  const PcdStreamSplitter* splitter_ref = nullptr;
  PcdStreamSplitter splitter{ StdinSource(context, splitter_ref) };
  splitter_ref = &splitter;
  for (std::size_t index = 1; !context.stop.requested(); ++index) {
    PcdStreamSplitter::Result cut;
    {
      // Unbuffered: the staging file holds what has been read of the cloud, no less (the
      // splitter writes whole chunks, so this costs few system calls).
      std::ofstream out;
      out.rdbuf()->pubsetbuf(nullptr, 0);
      out.open(staging, std::ios::binary | std::ios::trunc);
      if (!out)
        throw FatalError("cannot create " + staging);
      cut = splitter.next(out);
      out.close();
      if (!out)
        throw FatalError("cannot write " + staging + " (disk full?)");
    }
    if (cut.status == PcdStreamSplitter::Status::End)
      break;
    char number[32];
    std::snprintf(number, sizeof number, "_%06zu", index);
    Job job;
    job.input = "stdin";
    job.stdin_index = index;
    job.name = config.stdin_name + number;
    job.load_path = staging;
    Disposal disposal;
    const std::string kept = (fs::path(failed_dir) / (job.name + ".pcd")).string();
    disposal.error_file = kept + ".error.json";
    disposal.done = [&staging] {
      std::error_code ignored;
      fs::remove(staging, ignored);
      return std::string();
    };
    disposal.failed = [&, kept](const std::string& error_json) {
      try {
        makeDirectory(failed_dir);
        writeTextFileAtomicallyOrThrow(kept + ".error.json", error_json);
      } catch (const FileError& e) {
        throw FatalError(e.what());
      }
      if (std::rename(staging.c_str(), kept.c_str()) != 0)
        throw FatalError("cannot move " + staging + " to " + kept + ": " +
                         std::strerror(errno));
      return kept;
    };
    if (cut.status == PcdStreamSplitter::Status::Error) {
      nlohmann::ordered_json record = startRecord(job);
      recordFailure(context, job, record, JobStage::Input,
                    "stdin cloud " + std::to_string(index) + ": " + cut.error, disposal);
      ++context.processed;
      continue;
    }
    processJob(context, job, disposal);
  }
  std::error_code ignored;
  fs::remove(staging, ignored);
  return kNodeExitOk;
}

} // namespace

SegmentationOutputs
outputsFor(const NodeConfig& config, const std::string& input_name)
{
  const fs::path base = fs::path(config.output_directory) / stemOf(input_name);
  SegmentationOutputs outputs;
  if (config.labelled_cloud)
    outputs.labelled_cloud = base.string() + ".labelled.pcd";
  if (config.segments_json)
    outputs.segments_json = base.string() + ".segments.json";
  if (config.tree_json)
    outputs.tree_json = base.string() + ".tree.json";
  outputs.binary = config.binary;
  return outputs;
}

int
runNode(const NodeConfig& config, const NodeOptions& options, std::FILE* records,
        const StopSignal& stop)
{
  // PCL's info lines go to stdout, which is the records' stream: warnings and errors only
  // (those go to stderr).
  pcl::console::setVerbosityLevel(options.verbosity == Verbosity::Quiet ? pcl::console::L_ERROR
                                                                        : pcl::console::L_WARN);
  Context context(config, options, records, stop);
  int status = kNodeExitOk;
  try {
    status = config.source == InputSource::Stdin ? runStdin(context) : runDirectory(context);
  } catch (const FatalError& e) {
    context.error(std::string(e.what()) + "; stopping");
    return kNodeExitFatal;
  } catch (const FileError& e) {
    context.error(e.what());
    return context.processed > 0 ? kNodeExitFatal : kNodeExitStartup;
  }
  if (stop.requested())
    context.log(Verbosity::Normal, "stopped on %s after %zu cloud(s), %zu failed",
                signalName(stop.signalNumber()), context.processed, context.failed);
  else
    context.log(Verbosity::Normal, "done: %zu cloud(s), %zu failed", context.processed,
                context.failed);
  return status;
}

} // namespace hps::node
