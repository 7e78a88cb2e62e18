#include <pcl_hierarchical_seg/node/directory_watcher.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <poll.h>
#include <sys/inotify.h>
#include <unistd.h>

namespace hps::node {

DirectoryWatcher::DirectoryWatcher(const std::string& directory, WatchMode mode)
{
  if (mode == WatchMode::Poll)
    return;
  inotify_fd_ = ::inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  if (inotify_fd_ >= 0 &&
      ::inotify_add_watch(inotify_fd_, directory.c_str(),
                          IN_CREATE | IN_CLOSE_WRITE | IN_MOVED_TO | IN_ATTRIB) < 0) {
    const int error = errno;
    ::close(inotify_fd_);
    inotify_fd_ = -1;
    errno = error;
  }
  if (inotify_fd_ < 0 && mode == WatchMode::Inotify)
    throw FileError(directory, std::string("cannot watch the directory with inotify: ") +
                                   std::strerror(errno) + " (use watch: poll)");
}

DirectoryWatcher::~DirectoryWatcher()
{
  if (inotify_fd_ >= 0)
    ::close(inotify_fd_);
}

std::vector<std::string>
DirectoryWatcher::wait(double timeout_s, const StopSignal& stop)
{
  std::vector<std::string> renamed;
  if (stop.requested())
    return renamed;
  pollfd fds[2] = { { stop.fd(), POLLIN, 0 }, { inotify_fd_, POLLIN, 0 } };
  const int timeout_ms = static_cast<int>(std::ceil(timeout_s * 1000));
  if (::poll(fds, inotify_fd_ >= 0 ? 2 : 1, timeout_ms) <= 0 || inotify_fd_ < 0)
    return renamed; // a timeout, a signal (EINTR), or polling only
  // Drain every queued event; keep the names renamed in.
  alignas(inotify_event) char buffer[16 * 1024];
  for (;;) {
    const ssize_t got = ::read(inotify_fd_, buffer, sizeof buffer);
    if (got <= 0)
      break;
    for (ssize_t at = 0; at < got;) {
      const auto* event = reinterpret_cast<const inotify_event*>(buffer + at);
      if ((event->mask & IN_MOVED_TO) && event->len > 0)
        renamed.emplace_back(event->name);
      at += static_cast<ssize_t>(sizeof(inotify_event) + event->len);
    }
  }
  return renamed;
}

} // namespace hps::node
