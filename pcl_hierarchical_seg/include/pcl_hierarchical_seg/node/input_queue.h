#pragma once
/// \file input_queue.h
/// \brief Which files of a watched directory are complete and may be taken, in which order.
///
/// A writer may still be filling a file the node sees, so a file counts as complete
///  - at once when it was renamed into the directory (inotify's IN_MOVED_TO: writing it
///    elsewhere and renaming it into place is the way to hand a file over without delay), or
///  - once its size and modification time have stayed the same for settle_time seconds: seen
///    unchanged over that long, or already last modified that long ago when first seen (files
///    that were there before the node started are taken at once).
/// A change of size or time restarts the wait and cancels a rename's "complete". Files are
/// taken oldest modification first, then by name: the order they were delivered in.

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace hps::node {

/// One entry of a directory scan.
struct FileObservation
{
  std::string name;          ///< file name in the directory
  std::uintmax_t size = 0;   ///< bytes (of the link itself for a symbolic link)
  std::int64_t mtime_ns = 0; ///< last modification, nanoseconds since the epoch
};

/// Whether a directory entry is an input: not hidden (no leading '.') and matching one of the
/// shell patterns (fnmatch, case-insensitive: "*.pcd" takes "SCAN.PCD").
bool
matchesPatterns(const std::string& name, const std::vector<std::string>& patterns);

/// The entries of `directory` that matchesPatterns(), sorted by name: everything but
/// directories (a symbolic link counts as itself, dangling or not, so that an input that
/// cannot be read is taken and failed rather than ignored). Entries that vanish during the
/// scan are left out.
/// \throws FileError when the directory cannot be read.
std::vector<FileObservation>
scanDirectory(const std::string& directory, const std::vector<std::string>& patterns);

/// The candidates of a watched directory and when each becomes complete (see the file
/// comment). Times are seconds of a steady clock (`now`) and the wall clock in nanoseconds
/// (`wall_ns`, to compare with modification times); the caller passes them, so tests can.
class InputQueue
{
public:
  explicit InputQueue(double settle_time_s) : settle_time_s_(settle_time_s)
  {}

  /// Takes a scan of the whole directory: new names enter, names not in it leave, a changed
  /// size or modification time restarts the wait.
  void
  observe(const std::vector<FileObservation>& files, double now);
  /// The file was renamed into the directory: complete as the next observe() sees it.
  void
  markRenamedIn(const std::string& name);
  /// The names that are complete, in the order to take them.
  std::vector<std::string>
  ready(double now, std::int64_t wall_ns) const;
  /// Forgets a name (it was claimed, or vanished).
  void
  remove(const std::string& name);
  bool
  contains(const std::string& name) const
  {
    return files_.count(name) > 0;
  }
  std::size_t
  size() const
  {
    return files_.size();
  }

private:
  struct Candidate
  {
    FileObservation seen;
    double unchanged_since = 0; ///< steady seconds when `seen` was first seen
    bool renamed_in = false;
  };
  double settle_time_s_;
  std::map<std::string, Candidate> files_;
  std::set<std::string> renamed_pending_; ///< renames since the last scan
};

} // namespace hps::node
