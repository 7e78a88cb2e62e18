#pragma once
/// \file job_directories.h
/// \brief Where an input of hps_node is in its life, kept in the file system so that a node
/// killed at any moment (kill -9 included) loses nothing and does nothing twice.
///
/// An input NAME moves, by rename (atomic, and on one file system because the directories
/// are inside the input directory), through
///   INPUT/NAME  ->  INPUT/processing/NAME  ->  INPUT/done/NAME
///                                          ->  INPUT/failed/NAME + failed/NAME.error.json
/// The rename into processing/ claims the input; its outputs are written (each to a temporary
/// name, then renamed) before it leaves processing/. A node that starts finds in processing/
/// what a dead node held and processes it again: the outputs have the same names, so the rerun
/// replaces any that the dead node had already written, and nothing is done twice in done/.
/// The error file is written before the input moves to failed/, so a failed input never lacks
/// its reason. An input whose name is already in done/ (or failed/) replaces the earlier one
/// there: a name is a job, and sending it again runs it again.

#include <pcl_hierarchical_seg/io/file_error.h>

#include <string>
#include <vector>

namespace hps::node {

/// The input directory of a directory node and its processing/, done/ and failed/.
class JobDirectories
{
public:
  explicit JobDirectories(std::string input_directory);

  /// Creates processing/, done/ and failed/ where they are missing.
  /// \throws FileError when the input directory does not exist or they cannot be made.
  void
  create() const;

  std::string
  inputPath(const std::string& name) const;
  std::string
  processingPath(const std::string& name) const;
  std::string
  donePath(const std::string& name) const;
  std::string
  failedPath(const std::string& name) const;
  /// failed/NAME.error.json
  std::string
  errorPath(const std::string& name) const;

  /// Claims an input: renames INPUT/NAME to processing/NAME. False when it is no longer
  /// there (its writer took it back).
  /// \throws FileError for any other failure of the rename.
  bool
  claim(const std::string& name) const;
  /// The inputs in processing/ (a node died holding them), sorted by name.
  std::vector<std::string>
  leftovers() const;
  /// Moves processing/NAME to done/NAME and removes an error file failed/NAME.error.json that
  /// has no failed/NAME (the trace of a failure that a rerun has since mended). Returns the
  /// new path. \throws FileError
  std::string
  markDone(const std::string& name) const;
  /// Writes `error_json` to failed/NAME.error.json (atomically), then moves processing/NAME to
  /// failed/NAME. Returns the new path of the input. \throws FileError
  std::string
  markFailed(const std::string& name, const std::string& error_json) const;

private:
  std::string input_, processing_, done_, failed_;
};

/// Removes the temporaries that generator::writeFileAtomically leaves when its process is
/// killed while writing (FILE.tmp.R.T.C beside FILE) from a directory (not its
/// subdirectories). Only the node that owns the directory may do this (see DirectoryLock).
/// Returns the names it removed.
std::vector<std::string>
removeStaleTemporaries(const std::string& directory);

/// Whether a file name is such a temporary.
bool
isAtomicWriteTemporary(const std::string& name);

/// An exclusive lock on DIRECTORY/.hps_node.lock (flock) for the object's life: one node per
/// input directory and per output directory. The kernel drops it when the process dies, so
/// a killed node never leaves a stale lock.
class DirectoryLock
{
public:
  /// \throws FileError when the lock file cannot be made or another process holds the lock.
  explicit DirectoryLock(const std::string& directory);
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock&
  operator=(const DirectoryLock&) = delete;

private:
  int fd_ = -1;
};

} // namespace hps::node
