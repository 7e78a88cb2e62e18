#pragma once
/// \file bench_args.h
/// \brief What the bench tools (evaluate_shrec.cpp, evaluate_fit4cad.cpp, the speed suite)
/// share: walking the command line, comma-separated lists, where the shared data lives, CSV
/// output.

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace hps_bench {

/// `sub` of the shared data directory: $HPS_DATA_DIR, else the build's default
/// (../shared/data beside the repository, HPS_DEFAULT_DATA_DIR).
inline std::string
dataDir(const std::string& sub)
{
  const char* env = std::getenv("HPS_DATA_DIR");
  return std::string(env ? env : HPS_DEFAULT_DATA_DIR) + "/" + sub;
}

/// The non-empty fields of a comma-separated list ("10000,100000" -> {"10000", "100000"}).
inline std::vector<std::string>
splitList(const std::string& s)
{
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty())
      out.push_back(item);
  return out;
}

/// A CSV file with its header line written, or a closed stream when `path` is empty.
/// Throws when the file cannot be written.
inline std::ofstream
openCsv(const std::string& path, const char* header)
{
  std::ofstream csv;
  if (path.empty())
    return csv;
  csv.open(path);
  if (!(csv << header << '\n'))
    throw std::runtime_error("cannot write " + path);
  return csv;
}

/// The options of argv one by one: `while (args.next()) if (args.is("--x")) x = args.value();`.
class ArgReader
{
public:
  ArgReader(int argc, char** argv) : argc_(argc), argv_(argv)
  {}

  bool
  next()
  {
    if (++i_ >= argc_)
      return false;
    option_ = argv_[i_];
    return true;
  }
  bool
  is(const char* name) const
  {
    return option_ == name;
  }
  const std::string&
  option() const
  {
    return option_;
  }
  /// The argument that follows the current option; throws when there is none.
  std::string
  value()
  {
    if (i_ + 1 >= argc_)
      throw std::invalid_argument(option_ + " needs a value");
    return argv_[++i_];
  }
  [[noreturn]] void
  unknown() const
  {
    throw std::invalid_argument("unknown option " + option_ + " (see --help)");
  }

private:
  int argc_;
  char** argv_;
  int i_ = 0;
  std::string option_;
};

} // namespace hps_bench
