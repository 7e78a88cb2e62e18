#include <pcl_hierarchical_seg/node/stop_signal.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <string>
#include <unistd.h>

namespace hps::node {

static_assert(std::atomic<int>::is_always_lock_free && std::atomic<bool>::is_always_lock_free,
              "a signal handler needs lock-free flags");

StopSignal::StopSignal()
{
  if (::pipe(pipe_) != 0)
    throw std::runtime_error(std::string("cannot create a pipe: ") + std::strerror(errno));
  for (const int fd : pipe_) {
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
    ::fcntl(fd, F_SETFD, FD_CLOEXEC);
  }
}

StopSignal::~StopSignal()
{
  for (const int fd : pipe_)
    if (fd >= 0)
      ::close(fd);
}

void
StopSignal::request(int signal_number) noexcept
{
  int none = 0;
  signal_.compare_exchange_strong(none, signal_number);
  requested_ = true;
  const int saved = errno; // a handler must leave errno as it found it
  const char byte = 1;
  [[maybe_unused]] const auto written = ::write(pipe_[1], &byte, 1); // full pipe: already awake
  errno = saved;
}

bool
StopSignal::requested() const noexcept
{
  return requested_.load();
}

int
StopSignal::signalNumber() const noexcept
{
  return signal_.load();
}

} // namespace hps::node
