#pragma once
/// \file test_support.h
/// \brief Helpers shared by the test suites: where the shared real data lives.

#include <cstdlib>
#include <filesystem>
#include <string>

namespace hps_test {

/// The shared data directory: $HPS_DATA_DIR, else ../shared/data beside the repository.
inline std::filesystem::path
dataDir()
{
  if (const char* env = std::getenv("HPS_DATA_DIR"))
    return env;
  return HPS_DEFAULT_DATA_DIR;
}

/// The shared data directory's sub-folder, or an empty path when it is absent.
inline std::filesystem::path
dataSubdir(const std::string& name)
{
  const std::filesystem::path p = dataDir() / name;
  return std::filesystem::is_directory(p) ? p : std::filesystem::path();
}

} // namespace hps_test

/// Skips the current test when the shared data sub-folder is absent.
#define HPS_REQUIRE_DATA(var, name)                                                       \
  const std::filesystem::path var = hps_test::dataSubdir(name);                            \
  if (var.empty())                                                                         \
  GTEST_SKIP() << "shared data '" << name << "' not found under " << hps_test::dataDir()  \
               << " (set HPS_DATA_DIR)"
