#include <pcl_hierarchical_seg/node/job_directories.h>

#include <gtest/gtest.h>

#include <filesystem>

#include "temp_dir.h"

using hps::FileError;
using hps::node::JobDirectories;

namespace fs = std::filesystem;

namespace {

std::vector<std::string>
namesIn(const fs::path& dir)
{
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

} // namespace

TEST(NodeJobDirectories, ClaimDoneAndFailed)
{
  hps_test::TempDir dir;
  const JobDirectories dirs(dir.path().string());
  dirs.create();
  dirs.create(); // again: nothing to do
  EXPECT_TRUE(fs::is_directory(dir.path() / "processing"));
  EXPECT_TRUE(fs::is_directory(dir.path() / "done"));
  EXPECT_TRUE(fs::is_directory(dir.path() / "failed"));

  dir.write("good.pcd", "good");
  dir.write("bad.pcd", "bad");
  EXPECT_TRUE(dirs.claim("good.pcd"));
  EXPECT_FALSE(dirs.claim("good.pcd")); // gone: claimed already
  EXPECT_FALSE(dirs.claim("never.pcd"));
  EXPECT_TRUE(dirs.claim("bad.pcd"));
  EXPECT_EQ(dirs.leftovers(), (std::vector<std::string>{ "bad.pcd", "good.pcd" }));

  EXPECT_EQ(dirs.markDone("good.pcd"), dirs.donePath("good.pcd"));
  EXPECT_EQ(hps_test::readBytes(dirs.donePath("good.pcd")), "good");
  EXPECT_EQ(dirs.markFailed("bad.pcd", "{\"error\": \"empty\"}\n"), dirs.failedPath("bad.pcd"));
  EXPECT_EQ(hps_test::readBytes(dirs.failedPath("bad.pcd")), "bad");
  EXPECT_EQ(hps_test::readBytes(dirs.errorPath("bad.pcd")), "{\"error\": \"empty\"}\n");
  EXPECT_TRUE(dirs.leftovers().empty());
  EXPECT_EQ(namesIn(dir.path() / "failed"),
            (std::vector<std::string>{ "bad.pcd", "bad.pcd.error.json" }));
  // A rename that fails for another reason than a vanished input is an error.
  EXPECT_THROW(dirs.markDone("not_claimed.pcd"), FileError);
}

TEST(NodeJobDirectories, ANameSentAgainReplacesItsRecord)
{
  hps_test::TempDir dir;
  const JobDirectories dirs(dir.path().string());
  dirs.create();
  dir.write("a.pcd", "first");
  ASSERT_TRUE(dirs.claim("a.pcd"));
  dirs.markDone("a.pcd");
  dir.write("a.pcd", "second");
  ASSERT_TRUE(dirs.claim("a.pcd"));
  dirs.markDone("a.pcd");
  EXPECT_EQ(hps_test::readBytes(dirs.donePath("a.pcd")), "second");
  EXPECT_EQ(namesIn(dir.path() / "done"), std::vector<std::string>{ "a.pcd" });
}

TEST(NodeJobDirectories, AnErrorFileWithoutItsInputIsRemovedWhenTheRerunSucceeds)
{
  // Killed between writing failed/NAME.error.json and moving the input: the input is still in
  // processing/; when the rerun succeeds, the orphaned error file goes.
  hps_test::TempDir dir;
  const JobDirectories dirs(dir.path().string());
  dirs.create();
  dir.write("processing/x.pcd", "x");
  dir.write("failed/x.pcd.error.json", "{}");
  dir.write("failed/y.pcd", "y"); // a real failure of another name stays
  dir.write("failed/y.pcd.error.json", "{}");
  dirs.markDone("x.pcd");
  EXPECT_EQ(namesIn(dir.path() / "failed"),
            (std::vector<std::string>{ "y.pcd", "y.pcd.error.json" }));
}

TEST(NodeJobDirectories, CreateNeedsTheInputDirectory)
{
  hps_test::TempDir dir;
  EXPECT_THROW(JobDirectories(dir.file("missing")).create(), FileError);
  dir.write("file", "x");
  EXPECT_THROW(JobDirectories(dir.file("file")).create(), FileError);
}

TEST(NodeJobDirectories, StaleTemporaries)
{
  using hps::node::isAtomicWriteTemporary;
  EXPECT_TRUE(isAtomicWriteTemporary("a.labelled.pcd.tmp.123.456789.0"));
  EXPECT_FALSE(isAtomicWriteTemporary("a.labelled.pcd"));
  EXPECT_FALSE(isAtomicWriteTemporary("a.tmp.pcd"));
  EXPECT_FALSE(isAtomicWriteTemporary("a.pcd.tmp.x.1.2"));

  hps_test::TempDir dir;
  dir.write("a.labelled.pcd", "keep");
  dir.write("a.segments.json.tmp.1.2.3", "half");
  dir.write("b.pcd.tmp.99.100.7", "half");
  EXPECT_EQ(hps::node::removeStaleTemporaries(dir.path().string()),
            (std::vector<std::string>{ "a.segments.json.tmp.1.2.3", "b.pcd.tmp.99.100.7" }));
  EXPECT_EQ(namesIn(dir.path()), std::vector<std::string>{ "a.labelled.pcd" });
  EXPECT_TRUE(hps::node::removeStaleTemporaries(dir.file("missing")).empty());
}

TEST(NodeJobDirectories, OneNodePerDirectory)
{
  hps_test::TempDir dir;
  {
    const hps::node::DirectoryLock lock(dir.path().string());
    EXPECT_THROW(hps::node::DirectoryLock{ dir.path().string() }, FileError);
  }
  EXPECT_NO_THROW(hps::node::DirectoryLock{ dir.path().string() }); // released
  EXPECT_THROW(hps::node::DirectoryLock{ dir.file("missing") }, FileError);
}
