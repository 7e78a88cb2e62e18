#pragma once
/// \file pcd_stream.h
/// \brief Cuts a stream of PCD files written one after another (`cat a.pcd b.pcd |
/// hps_node --stdin`) into single clouds.
///
/// Only as much of each header is read as the cut needs: where the header ends (the DATA
/// line) and how long the body is: POINTS (or WIDTH x HEIGHT) lines for DATA ascii, POINTS x
/// the sum of SIZE x COUNT bytes for binary, and the 8-byte size prefix plus the compressed
/// bytes for binary_compressed. Everything else (fields, types, values) is the loader's to
/// check (hps::loadCloud on the cut file). Blank lines and zero bytes between clouds (PCL's
/// binary writer may pad a file with zeros) are skipped.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <ostream>
#include <string>

namespace hps::node {

/// Reads up to `size` bytes into `buffer` and returns how many; 0 at the end of the stream.
using ByteSource = std::function<std::size_t(char* buffer, std::size_t size)>;

class PcdStreamSplitter
{
public:
  /// \param max_cloud_bytes a header announcing a larger body is an error (a guard against
  ///        damaged headers, not a limit of the format).
  explicit PcdStreamSplitter(ByteSource source,
                             std::uint64_t max_cloud_bytes = std::uint64_t{ 1 } << 34) :
    source_(std::move(source)),
    max_cloud_bytes_(max_cloud_bytes)
  {}

  enum class Status
  {
    Cloud, ///< one whole cloud went to the sink
    End,   ///< the stream ended between clouds
    Error  ///< no cloud here: `error` says why
  };
  struct Result
  {
    Status status = Status::End;
    std::string error;       ///< for Error
    std::uint64_t bytes = 0; ///< bytes given to the sink
  };

  /// Copies the next cloud, header and body exactly as they are in the stream, to `sink`.
  /// On Error the sink holds what was read of the bad cloud. After a bad header the splitter
  /// skips to the next line that starts a PCD header ("# .PCD" or "VERSION"), so next() can
  /// go on; when the stream ended inside a cloud, the next call returns End.
  Result
  next(std::ostream& sink);

  /// Whether a cloud has begun and not yet ended (its first header byte has been read): a
  /// reader stopping at a cloud boundary can ask this before it waits for more bytes.
  bool
  inCloud() const
  {
    return in_cloud_;
  }

private:
  /// Reads more bytes into buffer_; false at the end of the stream.
  bool
  fill();
  /// The next line of the stream (without its '\n'; a last line may lack it); false at the
  /// end.
  bool
  readLine(std::string& line);
  /// The line put back by the last cloud (the next one's first), else readLine().
  bool
  nextLine(std::string& line);
  /// Copies `count` bytes to the sink; returns how many there were.
  std::uint64_t
  copyBytes(std::uint64_t count, std::ostream& sink);
  /// Skips lines up to (not including) the next one that starts a header.
  void
  skipToHeader();

  ByteSource source_;
  std::uint64_t max_cloud_bytes_;
  std::string buffer_;
  std::size_t position_ = 0; ///< next unread byte of buffer_
  bool ended_ = false;
  bool in_cloud_ = false;
  std::string pending_line_;
  bool has_pending_line_ = false;
};

} // namespace hps::node
