#pragma once
/// \file directory_watcher.h
/// \brief Waiting for files to arrive in a directory: inotify on Linux, a timer elsewhere or
/// where inotify is not available (some network file systems, exhausted watches).

#include <pcl_hierarchical_seg/node/node_config.h>
#include <pcl_hierarchical_seg/node/stop_signal.h>

#include <string>
#include <vector>

namespace hps::node {

/// Wakes its owner when a file is created in, written and closed in, renamed into or touched
/// in a directory, or when a timeout passes. The caller scans the directory after each wait:
/// the events only shorten the wait, the scan is the truth (events may be lost; a queue
/// overflow or a file system without inotify changes nothing but the latency).
class DirectoryWatcher
{
public:
  /// WatchMode::Auto falls back to polling when inotify fails; WatchMode::Inotify throws.
  /// \throws FileError naming the directory (WatchMode::Inotify only).
  DirectoryWatcher(const std::string& directory, WatchMode mode);
  ~DirectoryWatcher();
  DirectoryWatcher(const DirectoryWatcher&) = delete;
  DirectoryWatcher&
  operator=(const DirectoryWatcher&) = delete;

  bool
  usesInotify() const
  {
    return inotify_fd_ >= 0;
  }
  /// Waits up to `timeout_s` seconds, or until an event or a stop request. Returns the names
  /// renamed into the directory since the last call (inotify only): those are complete.
  std::vector<std::string>
  wait(double timeout_s, const StopSignal& stop);

private:
  int inotify_fd_ = -1;
};

} // namespace hps::node
