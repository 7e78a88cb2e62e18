// End-to-end speed of hps_segment as a user runs it (docs/SPEED.md): for each size, a
// generated part written as binary PCD (x y z only, so normals are estimated), then
// `hps_segment IN.pcd -o OUT.pcd --json OUT.json -v` run as a child process, R times. The
// parent measures wall time (monotonic clock from fork to reaping), CPU time and peak RSS
// (wait4's rusage); the stage times come from the child's SEGMENTS.json (method stages) and
// its stdout (reading and writing). One CSV row per size and mode: the median run's figures.
//
//   hps_bench_speed [--sizes 10000,100000,300000,1000000,2200000] [--model NAME]
//                   [--noise S] [--seed K] [--runs R | --runs R1,R2,...] [--warmup W]
//                   [--threads T] [--reference-max N] [--reference-runs R]
//                   [--set NAME=VALUE ...] [--timeout SECONDS] [--max-rss GIB]
//                   [--segment PATH/hps_segment] [--work-dir DIR] [--csv FILE]
#include <pcl_hierarchical_seg/generator/generator.h>
#include <pcl_hierarchical_seg/io/segment_json.h>

#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numeric>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include "bench_args.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// The CSV's columns: the method's stages are those of SEGMENTS.json (namedStageTimes), with
/// "_s", between the read and the write.
std::string
csvHeader()
{
  std::string header = "model,noise,mode,points,threads,runs,status,read_s,";
  for (const auto& stage : hps::namedStageTimes(hps::StageTimings()))
    header += stage.first + "_s,";
  return header + "write_s,other_s,wall_s,wall_min_s,wall_max_s,cpu_s,peak_rss_bytes,"
                  "bytes_per_point,segments,load_1min";
}

std::size_t
toCount(const std::string& option, const std::string& text)
{
  std::size_t used = 0;
  unsigned long long value = 0;
  try {
    value = std::stoull(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || text[0] == '-')
    throw std::invalid_argument(option + ": '" + text + "' is not a count");
  return static_cast<std::size_t>(value);
}

double
toNumber(const std::string& option, const std::string& text)
{
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty())
    throw std::invalid_argument(option + ": '" + text + "' is not a number");
  return value;
}

struct Args
{
  std::vector<std::size_t> sizes = { 10000, 100000, 300000, 1000000, 2200000 };
  std::string model = "stepped_shaft";
  double noise = 0;
  std::uint64_t seed = 1;
  std::vector<std::size_t> runs = { 3 }; ///< one for all sizes, or one per size
  std::size_t warmup = 1;
  int threads = 0;
  std::size_t reference_max = 0;
  std::size_t reference_runs = 1;
  std::vector<std::string> settings;
  double timeout = 3600;
  double max_rss_gib = 16;
  std::string segment = HPS_SEGMENT_EXE;
  std::string work_dir;
  std::string csv;
};

void
printHelp()
{
  std::printf(
      "hps_bench_speed: end-to-end time and peak memory of hps_segment on generated parts.\n"
      "  --sizes N1,N2,...    points per cloud (default 10000,100000,300000,1000000,2200000)\n"
      "  --model NAME         generator model (default stepped_shaft; hps_generate --list)\n"
      "  --noise S --seed K   generator noise (fraction of the diagonal, default 0), seed\n"
      "  --runs R | R1,R2,..  measured runs per size, one count or one per size (default 3);\n"
      "                       the median run (by wall time) is reported\n"
      "  --warmup W           unmeasured runs before the first measured one (default 1)\n"
      "  --threads T          hps_segment --threads (default 0: all cores)\n"
      "  --reference-max N    also run the reference Algorithm 1 (lazy_updates=false,\n"
      "                       sample_size=0) on sizes <= N (default 0: never)\n"
      "  --reference-runs R   runs of the reference mode per size (default 1)\n"
      "  --set NAME=VALUE     passed to hps_segment (repeatable)\n"
      "  --timeout S          a run longer than S seconds is killed: 'timeout' (default 3600)\n"
      "  --max-rss G          a run above G GiB resident is killed: 'memory_limit' (16)\n"
      "  --segment PATH       the hps_segment executable (default: this build's)\n"
      "  --work-dir DIR       keep the clouds and outputs there (default: a temporary dir)\n"
      "  --csv FILE           one row per size and mode (columns: docs/SPEED.md)\n");
}

Args
parse(int argc, char** argv)
{
  Args a;
  hps_bench::ArgReader args(argc, argv);
  while (args.next()) {
    if (args.is("--sizes")) {
      a.sizes.clear();
      for (const std::string& s : hps_bench::splitList(args.value()))
        a.sizes.push_back(toCount("--sizes", s));
    } else if (args.is("--model"))
      a.model = args.value();
    else if (args.is("--noise"))
      a.noise = toNumber("--noise", args.value());
    else if (args.is("--seed"))
      a.seed = toCount("--seed", args.value());
    else if (args.is("--runs")) {
      a.runs.clear();
      for (const std::string& s : hps_bench::splitList(args.value()))
        a.runs.push_back(toCount("--runs", s));
    } else if (args.is("--warmup"))
      a.warmup = toCount("--warmup", args.value());
    else if (args.is("--threads"))
      a.threads = static_cast<int>(toCount("--threads", args.value()));
    else if (args.is("--reference-max"))
      a.reference_max = toCount("--reference-max", args.value());
    else if (args.is("--reference-runs"))
      a.reference_runs = toCount("--reference-runs", args.value());
    else if (args.is("--set"))
      a.settings.push_back(args.value());
    else if (args.is("--timeout"))
      a.timeout = toNumber("--timeout", args.value());
    else if (args.is("--max-rss"))
      a.max_rss_gib = toNumber("--max-rss", args.value());
    else if (args.is("--segment"))
      a.segment = args.value();
    else if (args.is("--work-dir"))
      a.work_dir = args.value();
    else if (args.is("--csv"))
      a.csv = args.value();
    else if (args.is("-h") || args.is("--help")) {
      printHelp();
      std::exit(0);
    } else
      args.unknown();
  }
  if (a.sizes.empty())
    throw std::invalid_argument("--sizes: no size given");
  if (a.runs.size() != 1 && a.runs.size() != a.sizes.size())
    throw std::invalid_argument("--runs: give one count or one per size (" +
                                std::to_string(a.sizes.size()) + ")");
  for (std::size_t r : a.runs)
    if (r == 0)
      throw std::invalid_argument("--runs: at least 1 run");
  if (a.reference_runs == 0)
    throw std::invalid_argument("--reference-runs: at least 1 run");
  if (!(a.timeout > 0) || !(a.max_rss_gib > 0))
    throw std::invalid_argument("--timeout and --max-rss must be positive");
  if (access(a.segment.c_str(), X_OK) != 0)
    throw std::invalid_argument("hps_segment not found at " + a.segment + " (--segment)");
  return a;
}

/// Resident set (VmRSS) of a process in bytes, 0 when it cannot be read.
std::size_t
residentBytes(pid_t pid)
{
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmRSS:", 0) == 0)
      return static_cast<std::size_t>(std::stoull(line.substr(6))) * 1024;
  return 0;
}

/// Writes the model's positions as a binary PCD with x y z only, in a child process, so that
/// this process never holds the generated cloud: a child inherits its parent's resident set
/// in its peak (ru_maxrss), and this one must stay small. Generation is not timed.
void
writeModelCloud(const Args& args, std::size_t points, const std::string& path)
{
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0)
    throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    int code = 0;
    try {
      hps::generator::GeneratorOptions options;
      options.points = points;
      options.noise = args.noise;
      options.seed = args.seed;
      const hps::generator::GeneratedModel model =
          hps::generator::generateModel(args.model, options);
      pcl::PointCloud<pcl::PointXYZ> cloud;
      cloud.reserve(model.points.positions.size());
      for (const Eigen::Vector3d& p : model.points.positions)
        cloud.push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                      static_cast<float>(p.z())));
      if (pcl::io::savePCDFileBinary(path, cloud) != 0)
        throw std::runtime_error("cannot write " + path);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "[hps_bench_speed] generating %s: %s\n", args.model.c_str(),
                   e.what());
      code = 1;
    }
    std::fflush(nullptr);
    _exit(code);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("generating " + args.model + " with " + std::to_string(points) +
                             " points failed");
}

/// One run of hps_segment as the parent saw it, and what it reported.
struct Run
{
  std::string status = "ok"; ///< ok, timeout, memory_limit, exit N, signal N
  double wall = 0, cpu = 0;
  std::size_t peak_rss = 0;     ///< bytes
  double read = -1, write = -1; ///< seconds, from its stdout; -1 when not reported
  hps::StageTimings stages;
  std::size_t segments = 0;
  bool
  ok() const
  {
    return status == "ok";
  }
};

std::string
readText(const std::string& path)
{
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Reading and writing times (seconds) from hps_segment's stdout: "Loading IN [done, 12.5 ms"
/// and "Writing OUT [done, 3.1 ms]", colour codes removed.
void
parseStdout(const std::string& text, Run& run)
{
  const std::string plain = std::regex_replace(text, std::regex("\x1b\\[[0-9;]*m"), "");
  std::smatch m;
  if (std::regex_search(plain, m, std::regex(R"(Loading .*?\[done, ([0-9.eE+-]+) ms)")))
    run.read = std::stod(m[1]) / 1000;
  const std::regex writing(R"(Writing .*?\[done, ([0-9.eE+-]+) ms\])");
  for (auto it = std::sregex_iterator(plain.begin(), plain.end(), writing);
       it != std::sregex_iterator(); ++it)
    run.write = std::max(run.write, 0.0) + std::stod((*it)[1]) / 1000;
}

double
seconds(const timeval& t)
{
  return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
}

/// Runs hps_segment once on `input`, with SIGCHLD waited for so that the end time is taken
/// when the child exits, and /proc polled every 50 ms for the time and memory bounds.
Run
runSegment(const Args& args, const std::string& input, const std::string& dir,
           const std::vector<std::string>& extra)
{
  const std::string out = dir + "/out.pcd", json = dir + "/out.json";
  const std::string out_log = dir + "/stdout.txt", err_log = dir + "/stderr.txt";
  std::vector<std::string> argv_s = { args.segment, input,       "-o",
                                      out,          "--json",    json,
                                      "-v",         "--threads", std::to_string(args.threads) };
  for (const std::string& s : args.settings) {
    argv_s.push_back("--set");
    argv_s.push_back(s);
  }
  argv_s.insert(argv_s.end(), extra.begin(), extra.end());
  std::vector<char*> argv;
  for (std::string& s : argv_s)
    argv.push_back(s.data());
  argv.push_back(nullptr);

  sigset_t chld, old;
  sigemptyset(&chld);
  sigaddset(&chld, SIGCHLD);
  sigprocmask(SIG_BLOCK, &chld, &old);
  std::fflush(nullptr);
  const Clock::time_point start = Clock::now();
  const pid_t pid = fork();
  if (pid < 0)
    throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    sigprocmask(SIG_SETMASK, &old, nullptr);
    const int in = open("/dev/null", O_RDONLY);
    const int o = open(out_log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = open(err_log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || o < 0 || e < 0 || dup2(in, 0) < 0 || dup2(o, 1) < 0 || dup2(e, 2) < 0)
      _exit(126);
    execv(argv[0], argv.data());
    _exit(127);
  }
  Run run;
  const std::size_t max_rss = static_cast<std::size_t>(args.max_rss_gib * 1073741824.0);
  const timespec poll = { 0, 50000000 };
  Clock::time_point end;
  for (;;) {
    siginfo_t info;
    const int sig = sigtimedwait(&chld, &info, &poll);
    end = Clock::now();
    if (sig == SIGCHLD)
      break;
    const double elapsed = std::chrono::duration<double>(end - start).count();
    if (run.ok() && elapsed > args.timeout)
      run.status = "timeout";
    else if (run.ok() && residentBytes(pid) > max_rss)
      run.status = "memory_limit";
    if (!run.ok())
      kill(pid, SIGKILL);
  }
  int status = 0;
  rusage usage{};
  while (wait4(pid, &status, 0, &usage) < 0 && errno == EINTR) {
  }
  sigprocmask(SIG_SETMASK, &old, nullptr);
  run.wall = std::chrono::duration<double>(end - start).count();
  run.cpu = seconds(usage.ru_utime) + seconds(usage.ru_stime);
  run.peak_rss = static_cast<std::size_t>(usage.ru_maxrss) * 1024; // KiB on Linux
  if (run.ok() && WIFSIGNALED(status))
    run.status = "signal " + std::to_string(WTERMSIG(status));
  else if (run.ok() && WIFEXITED(status) && WEXITSTATUS(status) != 0)
    run.status = "exit " + std::to_string(WEXITSTATUS(status));
  if (!run.ok()) {
    const std::string err = readText(err_log);
    if (!err.empty())
      std::fprintf(stderr, "[hps_bench_speed] hps_segment %s:\n%s", run.status.c_str(),
                   err.substr(err.size() > 2000 ? err.size() - 2000 : 0).c_str());
  } else {
    parseStdout(readText(out_log), run);
    const hps::SegmentsDocument doc = hps::readSegmentsJson(json);
    run.stages = doc.timings;
    run.segments = doc.segments.size();
  }
  std::error_code ignored;
  for (const std::string& path : { out, json })
    fs::remove(path, ignored);
  return run;
}

/// The run of median wall time (the lower middle one for an even count); failed runs count
/// as slower than any finished one, so one failure in three still reports a median.
const Run&
medianRun(std::vector<Run>& runs)
{
  std::sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) {
    if (a.ok() != b.ok())
      return a.ok();
    return a.wall < b.wall;
  });
  return runs[(runs.size() - 1) / 2];
}

std::string
fixed(double value, int digits = 4)
{
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

/// The 1-minute load average of the machine (how busy it was), -1 when unknown.
double
loadAverage()
{
  std::ifstream in("/proc/loadavg");
  double load = -1;
  in >> load;
  return load;
}

/// One CSV row (stage fields empty when the median run did not finish).
std::string
csvRow(const Args& args, const std::string& mode, std::size_t points, std::vector<Run>& runs,
       double load)
{
  const Run& m = medianRun(runs);
  const double wall_min = runs.front().wall;
  const double wall_max = runs.back().wall;
  std::ostringstream row;
  row << args.model << ',' << args.noise << ',' << mode << ',' << points << ',' << args.threads
      << ',' << runs.size() << ',' << m.status << ',';
  const auto stages = hps::namedStageTimes(m.stages);
  if (m.ok()) {
    row << fixed(m.read) << ',';
    for (const auto& stage : stages)
      row << fixed(stage.second) << ',';
    row << fixed(m.write) << ',' << fixed(m.wall - m.read - m.write - m.stages.total()) << ',';
  } else {
    row << std::string(stages.size() + 3, ','); // read, the stages, write, other
  }
  row << fixed(m.wall) << ',' << fixed(wall_min) << ',' << fixed(wall_max) << ','
      << fixed(m.cpu) << ',' << m.peak_rss << ','
      << fixed(static_cast<double>(m.peak_rss) / static_cast<double>(points), 1) << ',';
  if (m.ok())
    row << m.segments;
  row << ',' << fixed(load, 2);
  return row.str();
}

void
printRun(const std::string& mode, std::size_t points, std::size_t index, const Run& r)
{
  std::printf("  %-9s N=%-8zu run %zu: %-12s wall %8.3f s  cpu %8.3f s  peak %7.1f MiB "
              "(%6.1f B/pt)",
              mode.c_str(), points, index, r.status.c_str(), r.wall, r.cpu,
              static_cast<double>(r.peak_rss) / 1048576.0,
              static_cast<double>(r.peak_rss) / static_cast<double>(points));
  if (r.ok()) {
    std::printf("  read %.3f", r.read);
    for (const auto& [name, seconds] : hps::namedStageTimes(r.stages))
      std::printf(" %s %.3f", name.c_str(), seconds);
    std::printf(" write %.3f  %zu segments", r.write, r.segments);
  }
  std::printf("\n");
  std::fflush(stdout);
}

} // namespace

int
main(int argc, char** argv)
{
  Args args;
  try {
    args = parse(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "[hps_bench_speed] %s\n", e.what());
    return 1;
  }
  try {
    std::ofstream csv = hps_bench::openCsv(args.csv, csvHeader().c_str());
    std::string dir = args.work_dir;
    const bool temporary = dir.empty();
    if (temporary) {
      std::string pattern = (fs::temp_directory_path() / "hps_bench_speed.XXXXXX").string();
      if (!mkdtemp(pattern.data()))
        throw std::runtime_error("cannot create a temporary directory");
      dir = pattern;
    } else {
      fs::create_directories(dir);
    }
    std::printf("hps_bench_speed: model %s, noise %g, seed %llu, threads %d, %s\n",
                args.model.c_str(), args.noise, static_cast<unsigned long long>(args.seed),
                args.threads, args.segment.c_str());
    std::printf("  this process's resident set (the floor of a child's peak): %.1f MiB\n",
                static_cast<double>(residentBytes(getpid())) / 1048576.0);
    std::size_t warmups = args.warmup;
    for (std::size_t s = 0; s < args.sizes.size(); ++s) {
      const std::size_t n = args.sizes[s];
      const std::string input = dir + "/" + args.model + "_" + std::to_string(n) + ".pcd";
      writeModelCloud(args, n, input);
      struct Mode
      {
        std::string name;
        std::size_t runs;
        std::vector<std::string> extra;
      };
      std::vector<Mode> modes = {
        { "default", args.runs.size() == 1 ? args.runs[0] : args.runs[s], {} }
      };
      if (n <= args.reference_max)
        modes.push_back({ "reference",
                          args.reference_runs,
                          { "--set", "lazy_updates=false", "--set", "sample_size=0" } });
      for (const Mode& mode : modes) {
        for (; warmups > 0; --warmups)
          printRun("warm-up", n, 0, runSegment(args, input, dir, mode.extra));
        const double load = loadAverage();
        std::vector<Run> runs;
        for (std::size_t r = 0; r < mode.runs; ++r) {
          runs.push_back(runSegment(args, input, dir, mode.extra));
          printRun(mode.name, n, r + 1, runs.back());
          if (!runs.back().ok())
            break; // a timeout or an out-of-memory run would only repeat itself
        }
        const std::string row = csvRow(args, mode.name, n, runs, load);
        std::printf("%s\n", row.c_str());
        if (csv.is_open() && !(csv << row << '\n' << std::flush))
          throw std::runtime_error("cannot write " + args.csv);
      }
      if (temporary) {
        std::error_code ignored;
        fs::remove(input, ignored);
      }
    }
    if (temporary) {
      std::error_code ignored;
      fs::remove_all(dir, ignored);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "[hps_bench_speed] %s\n", e.what());
    return 1;
  }
  return 0;
}
