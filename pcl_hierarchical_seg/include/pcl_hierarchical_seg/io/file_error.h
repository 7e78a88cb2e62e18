#pragma once
/// \file file_error.h
/// \brief The one exception the I/O functions throw for a bad file: which file, what is wrong;
/// and atomic writes that report failure with it.

#include <pcl_hierarchical_seg/generator/atomic_file.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>

namespace hps {

/// A file that cannot be read or written as asked. what() is the one line
/// "FILE: problem" (for example "scan.xyz: line 7: 'abc' is not a number"), ready to print
/// after a program's prefix; file() and problem() give the two parts.
class FileError : public std::runtime_error
{
public:
  FileError(std::string file, std::string problem) :
    std::runtime_error(file + ": " + problem), file_(std::move(file)),
    problem_(std::move(problem))
  {}

  const std::string&
  file() const
  {
    return file_;
  }
  const std::string&
  problem() const
  {
    return problem_;
  }

private:
  std::string file_;
  std::string problem_;
};

/// A regular file's whole content; FileError when it is missing, not a regular file or
/// unreadable.
inline std::string
readTextFileOrThrow(const std::string& path)
{
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw FileError(path, "no such file");
  if (!std::filesystem::is_regular_file(path, ec))
    throw FileError(path, "not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw FileError(path, "cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

namespace detail {
/// Runs one of generator's atomic writers, its failure ("cannot write 'PATH': why") as a
/// FileError naming the file.
template <typename Write>
void
writeAtomicallyOrThrow(const std::string& path, const Write& write)
{
  try {
    write();
  } catch (const std::runtime_error& e) {
    std::string why = e.what();
    const std::string prefix = "cannot write '" + path + "': ";
    if (why.compare(0, prefix.size(), prefix) == 0)
      why = why.substr(prefix.size());
    throw FileError(path, "cannot write the file: " + why);
  }
}
} // namespace detail

/// generator::writeFileAtomically (a temporary next to `path`, renamed over it: `path` is
/// complete or untouched), with failures as FileError.
inline void
writeFileAtomicallyOrThrow(const std::string& path,
                           const std::function<void(const std::string&)>& write)
{
  detail::writeAtomicallyOrThrow(path, [&] { generator::writeFileAtomically(path, write); });
}

/// generator::writeTextFileAtomically, with failures as FileError.
inline void
writeTextFileAtomicallyOrThrow(const std::string& path, const std::string& text)
{
  detail::writeAtomicallyOrThrow(path, [&] { generator::writeTextFileAtomically(path, text); });
}

} // namespace hps
