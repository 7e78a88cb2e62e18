#pragma once
/// \file stop_signal.h
/// \brief A request to stop that a signal handler can make and a waiting loop can see: a flag
/// and a pipe whose read end poll() watches.

#include <atomic>

namespace hps::node {

/// request() is async-signal-safe (lock-free atomics and a write(2)), so SIGINT and SIGTERM
/// handlers call it (through a pointer the program keeps); waits poll fd() to wake at once.
class StopSignal
{
public:
  /// \throws std::runtime_error when the pipe cannot be made.
  StopSignal();
  ~StopSignal();
  StopSignal(const StopSignal&) = delete;
  StopSignal&
  operator=(const StopSignal&) = delete;

  /// Asks the node to stop; async-signal-safe. `signal_number` (0: none) is kept for the log.
  void
  request(int signal_number = 0) noexcept;
  bool
  requested() const noexcept;
  /// The signal of the first request (0 when none or not from a signal).
  int
  signalNumber() const noexcept;
  /// Readable once request() was called.
  int
  fd() const noexcept
  {
    return pipe_[0];
  }

private:
  int pipe_[2] = { -1, -1 };
  std::atomic<bool> requested_{ false };
  std::atomic<int> signal_{ 0 };
};

} // namespace hps::node
