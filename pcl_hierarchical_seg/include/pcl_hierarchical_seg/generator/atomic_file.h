#pragma once
/// \file atomic_file.h
/// \brief Writing a file so that it is either untouched or complete, never half-written.
///
/// Header-only on purpose: the generator (no PCL) writes its JSON with it and the PCL side
/// writes its PCD with it, without one library linking the other.

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>

namespace hps::generator {

/// Calls `write(temporary)` to fill a temporary file next to `path` (same directory, so the
/// rename cannot cross file systems), then renames it over `path`, which POSIX makes atomic. If
/// `write` throws or the rename fails, the temporary is removed, `path` is left as it was, and
/// std::runtime_error says why. A reader of `path` sees the old file or the new one.
inline void
writeFileAtomically(const std::string& path,
                    const std::function<void(const std::string&)>& write)
{
  namespace fs = std::filesystem;
  static std::atomic<unsigned> counter{ 0 };
  // Unique per process and call; the random part keeps concurrent processes apart.
  const auto ticks = std::chrono::steady_clock::now().time_since_epoch().count();
  const std::string temporary = path + ".tmp." + std::to_string(std::random_device{}()) + "." +
                                std::to_string(ticks) + "." + std::to_string(counter++);
  const fs::path parent = fs::absolute(fs::path(path)).parent_path();
  std::error_code ec;
  if (!fs::is_directory(parent, ec))
    throw std::runtime_error("cannot write '" + path + "': no such directory '" +
                             parent.string() + "'");
  if (fs::is_directory(path, ec))
    throw std::runtime_error("cannot write '" + path + "': it is a directory");
  try {
    write(temporary);
    fs::rename(temporary, path);
  } catch (const std::exception& e) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw std::runtime_error("cannot write '" + path + "': " + e.what());
  }
}

/// writeFileAtomically for a text.
inline void
writeTextFileAtomically(const std::string& path, const std::string& text)
{
  writeFileAtomically(path, [&](const std::string& temporary) {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out)
      throw std::runtime_error("cannot create the file");
    out << text;
    out.close();
    if (!out)
      throw std::runtime_error("writing failed (disk full?)");
  });
}

} // namespace hps::generator
