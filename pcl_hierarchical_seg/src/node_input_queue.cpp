#include <pcl_hierarchical_seg/io/file_error.h>
#include <pcl_hierarchical_seg/node/input_queue.h>

#include <algorithm>
#include <filesystem>
#include <fnmatch.h>
#include <sys/stat.h>
#include <tuple>

namespace hps::node {

bool
matchesPatterns(const std::string& name, const std::vector<std::string>& patterns)
{
  if (name.empty() || name[0] == '.')
    return false;
  return std::any_of(patterns.begin(), patterns.end(), [&](const std::string& pattern) {
    return fnmatch(pattern.c_str(), name.c_str(), FNM_CASEFOLD | FNM_PERIOD) == 0;
  });
}

std::vector<FileObservation>
scanDirectory(const std::string& directory, const std::vector<std::string>& patterns)
{
  namespace fs = std::filesystem;
  std::vector<FileObservation> files;
  std::error_code ec;
  fs::directory_iterator it(directory, ec);
  if (ec)
    throw FileError(directory, "cannot read the directory: " + ec.message());
  for (const fs::directory_iterator end; it != end; it.increment(ec)) {
    if (ec)
      throw FileError(directory, "cannot read the directory: " + ec.message());
    const std::string name = it->path().filename().string();
    if (!matchesPatterns(name, patterns))
      continue;
    // lstat: a link as itself; its target's state is the loader's business.
    struct stat info
    {
    };
    if (::lstat(it->path().c_str(), &info) != 0 || S_ISDIR(info.st_mode))
      continue;
    FileObservation seen;
    seen.name = name;
    seen.size = static_cast<std::uintmax_t>(info.st_size);
    seen.mtime_ns = static_cast<std::int64_t>(info.st_mtim.tv_sec) * 1000000000 +
                    static_cast<std::int64_t>(info.st_mtim.tv_nsec);
    files.push_back(seen);
  }
  std::sort(files.begin(), files.end(),
            [](const FileObservation& a, const FileObservation& b) { return a.name < b.name; });
  return files;
}

void
InputQueue::observe(const std::vector<FileObservation>& files, double now)
{
  std::map<std::string, Candidate> next;
  for (const FileObservation& seen : files) {
    Candidate candidate;
    const auto old = files_.find(seen.name);
    if (old != files_.end() && old->second.seen.size == seen.size &&
        old->second.seen.mtime_ns == seen.mtime_ns)
      candidate = old->second; // unchanged: the wait goes on
    else {
      candidate.seen = seen;
      candidate.unchanged_since = now;
    }
    if (renamed_pending_.count(seen.name))
      candidate.renamed_in = true;
    next.emplace(seen.name, candidate);
  }
  files_ = std::move(next);
  // A rename seen by inotify precedes the scan that shows its file; a name the scan does not
  // show was renamed away again.
  renamed_pending_.clear();
}

void
InputQueue::markRenamedIn(const std::string& name)
{
  renamed_pending_.insert(name);
}

std::vector<std::string>
InputQueue::ready(double now, std::int64_t wall_ns) const
{
  std::vector<const Candidate*> complete;
  const auto settle_ns = static_cast<std::int64_t>(settle_time_s_ * 1e9);
  for (const auto& entry : files_) {
    const Candidate& c = entry.second;
    if (c.renamed_in || now - c.unchanged_since >= settle_time_s_ ||
        wall_ns - c.seen.mtime_ns >= settle_ns)
      complete.push_back(&c);
  }
  std::sort(complete.begin(), complete.end(), [](const Candidate* a, const Candidate* b) {
    return std::tie(a->seen.mtime_ns, a->seen.name) < std::tie(b->seen.mtime_ns, b->seen.name);
  });
  std::vector<std::string> names;
  for (const Candidate* c : complete)
    names.push_back(c->seen.name);
  return names;
}

void
InputQueue::remove(const std::string& name)
{
  files_.erase(name);
  renamed_pending_.erase(name);
}

} // namespace hps::node
