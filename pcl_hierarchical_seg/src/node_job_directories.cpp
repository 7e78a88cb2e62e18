#include <pcl_hierarchical_seg/node/job_directories.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <regex>
#include <sys/file.h>
#include <unistd.h>

namespace hps::node {

namespace fs = std::filesystem;

namespace {

std::string
join(const std::string& directory, const std::string& name)
{
  return (fs::path(directory) / name).string();
}

/// rename(2), with errno in the FileError.
void
renameOrThrow(const std::string& from, const std::string& to)
{
  if (std::rename(from.c_str(), to.c_str()) != 0)
    throw FileError(from, "cannot move it to " + to + ": " + std::strerror(errno));
}

} // namespace

JobDirectories::JobDirectories(std::string input_directory) :
  input_(std::move(input_directory)), processing_(join(input_, "processing")),
  done_(join(input_, "done")), failed_(join(input_, "failed"))
{}

void
JobDirectories::create() const
{
  std::error_code ec;
  if (!fs::is_directory(input_, ec))
    throw FileError(input_, "no such directory");
  for (const std::string& dir : { processing_, done_, failed_ }) {
    fs::create_directory(dir, ec);
    if (ec || !fs::is_directory(dir, ec))
      throw FileError(dir, "cannot create the directory" + (ec ? ": " + ec.message() : ""));
  }
}

std::string
JobDirectories::inputPath(const std::string& name) const
{
  return join(input_, name);
}
std::string
JobDirectories::processingPath(const std::string& name) const
{
  return join(processing_, name);
}
std::string
JobDirectories::donePath(const std::string& name) const
{
  return join(done_, name);
}
std::string
JobDirectories::failedPath(const std::string& name) const
{
  return join(failed_, name);
}
std::string
JobDirectories::errorPath(const std::string& name) const
{
  return join(failed_, name + ".error.json");
}

bool
JobDirectories::claim(const std::string& name) const
{
  if (std::rename(inputPath(name).c_str(), processingPath(name).c_str()) == 0)
    return true;
  if (errno == ENOENT)
    return false;
  throw FileError(inputPath(name), "cannot claim it (move it to " + processingPath(name) +
                                       "): " + std::strerror(errno));
}

std::vector<std::string>
JobDirectories::leftovers() const
{
  std::vector<std::string> names;
  std::error_code ec;
  fs::directory_iterator it(processing_, ec);
  if (ec)
    throw FileError(processing_, "cannot read the directory: " + ec.message());
  for (const fs::directory_iterator end; it != end; it.increment(ec)) {
    if (ec)
      throw FileError(processing_, "cannot read the directory: " + ec.message());
    const std::string name = it->path().filename().string();
    if (!isAtomicWriteTemporary(name) && !it->is_directory(ec))
      names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string
JobDirectories::markDone(const std::string& name) const
{
  renameOrThrow(processingPath(name), donePath(name));
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(failedPath(name), ec)))
    fs::remove(errorPath(name), ec);
  return donePath(name);
}

std::string
JobDirectories::markFailed(const std::string& name, const std::string& error_json) const
{
  writeTextFileAtomicallyOrThrow(errorPath(name), error_json);
  renameOrThrow(processingPath(name), failedPath(name));
  return failedPath(name);
}

bool
isAtomicWriteTemporary(const std::string& name)
{
  // writeFileAtomically: PATH + ".tmp." + random + "." + ticks + "." + counter.
  static const std::regex temporary(R"(.+\.tmp\.[0-9]+\.-?[0-9]+\.[0-9]+)");
  return std::regex_match(name, temporary);
}

std::vector<std::string>
removeStaleTemporaries(const std::string& directory)
{
  std::vector<std::string> removed;
  std::error_code ec;
  fs::directory_iterator it(directory, ec);
  if (ec)
    return removed;
  for (const fs::directory_iterator end; it != end; it.increment(ec)) {
    if (ec)
      break;
    const std::string name = it->path().filename().string();
    if (isAtomicWriteTemporary(name) && !it->is_directory(ec) && fs::remove(it->path(), ec))
      removed.push_back(name);
  }
  std::sort(removed.begin(), removed.end());
  return removed;
}

DirectoryLock::DirectoryLock(const std::string& directory)
{
  const std::string path = join(directory, ".hps_node.lock");
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw FileError(path, std::string("cannot create the lock file: ") + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    ::close(fd_);
    fd_ = -1;
    throw FileError(directory,
                    error == EWOULDBLOCK
                        ? "another hps_node is using this directory (it holds " + path + ")"
                        : std::string("cannot lock ") + path + ": " + std::strerror(error));
  }
}

DirectoryLock::~DirectoryLock()
{
  if (fd_ >= 0)
    ::close(fd_);
}

} // namespace hps::node
