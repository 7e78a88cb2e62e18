#include <pcl_hierarchical_seg/io/file_error.h>
#include <pcl_hierarchical_seg/node/input_queue.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include "temp_dir.h"

using hps::node::FileObservation;
using hps::node::InputQueue;
using hps::node::matchesPatterns;

namespace {

constexpr std::int64_t kSecond = 1000000000;
const std::vector<std::string> kPatterns = { "*.pcd", "*.ply", "*.xyz" };

FileObservation
seen(const std::string& name, std::uintmax_t size, std::int64_t mtime_ns)
{
  FileObservation f;
  f.name = name;
  f.size = size;
  f.mtime_ns = mtime_ns;
  return f;
}

} // namespace

TEST(NodeInputQueue, Patterns)
{
  EXPECT_TRUE(matchesPatterns("a.pcd", kPatterns));
  EXPECT_TRUE(matchesPatterns("SCAN.PCD", kPatterns)); // case-insensitive
  EXPECT_TRUE(matchesPatterns("b.Ply", kPatterns));
  EXPECT_FALSE(matchesPatterns("a.pcd.part", kPatterns)); // a writer's temporary
  EXPECT_FALSE(matchesPatterns("a.pcd.tmp.1.2.3", kPatterns));
  EXPECT_FALSE(matchesPatterns(".a.pcd", kPatterns)); // hidden
  EXPECT_FALSE(matchesPatterns(".hps_node.lock", { "*" }));
  EXPECT_FALSE(matchesPatterns("", kPatterns));
  EXPECT_TRUE(matchesPatterns("scan_7.txt", { "scan_*.txt" }));
  EXPECT_FALSE(matchesPatterns("other.txt", { "scan_*.txt" }));
}

TEST(NodeInputQueue, AFreshFileWaitsUntilItSettles)
{
  InputQueue queue(1.0);
  const std::int64_t wall = 1000 * kSecond;
  queue.observe({ seen("a.pcd", 10, wall) }, 0.0);
  EXPECT_TRUE(queue.ready(0.0, wall).empty());
  EXPECT_TRUE(queue.ready(0.9, wall + kSecond / 2).empty());
  // Still growing: the wait starts again.
  queue.observe({ seen("a.pcd", 20, wall + kSecond / 2) }, 0.9);
  EXPECT_TRUE(queue.ready(1.5, wall + kSecond).empty());
  queue.observe({ seen("a.pcd", 20, wall + kSecond / 2) }, 1.5);
  EXPECT_TRUE(queue.ready(1.8, wall + kSecond).empty()); // unchanged for 0.9 s only
  // Unchanged for more than a second of steady time (since 0.9).
  EXPECT_EQ(queue.ready(2.0, wall + kSecond), std::vector<std::string>{ "a.pcd" });
}

TEST(NodeInputQueue, AnOldFileIsReadyAtOnce)
{
  InputQueue queue(1.0);
  const std::int64_t wall = 1000 * kSecond;
  queue.observe({ seen("old.pcd", 10, wall - 5 * kSecond) }, 0.0);
  EXPECT_EQ(queue.ready(0.0, wall), std::vector<std::string>{ "old.pcd" });
}

TEST(NodeInputQueue, AFileFromTheFutureSettlesBySteadyTime)
{
  InputQueue queue(1.0); // a skewed clock (network file system): the mtime is ahead
  const std::int64_t wall = 1000 * kSecond;
  queue.observe({ seen("f.pcd", 10, wall + 3600 * kSecond) }, 0.0);
  EXPECT_TRUE(queue.ready(0.5, wall).empty());
  EXPECT_EQ(queue.ready(1.0, wall), std::vector<std::string>{ "f.pcd" });
}

TEST(NodeInputQueue, RenamedInIsCompleteUntilItChanges)
{
  InputQueue queue(10.0);
  const std::int64_t wall = 1000 * kSecond;
  queue.markRenamedIn("r.pcd"); // the event comes before the scan that shows the file
  queue.observe({ seen("r.pcd", 10, wall), seen("w.pcd", 5, wall) }, 0.0);
  EXPECT_EQ(queue.ready(0.0, wall), std::vector<std::string>{ "r.pcd" });
  queue.observe({ seen("r.pcd", 10, wall), seen("w.pcd", 5, wall) }, 0.1);
  EXPECT_EQ(queue.ready(0.1, wall), std::vector<std::string>{ "r.pcd" }); // still complete
  queue.observe({ seen("r.pcd", 11, wall + 1), seen("w.pcd", 5, wall) }, 0.2);
  EXPECT_TRUE(queue.ready(0.2, wall).empty()); // written after the rename: wait again
  // A rename event for a name the scan does not show is dropped.
  queue.markRenamedIn("gone.pcd");
  queue.observe({ seen("r.pcd", 11, wall + 1) }, 0.3);
  queue.observe({ seen("r.pcd", 11, wall + 1), seen("gone.pcd", 1, wall) }, 0.4);
  EXPECT_TRUE(queue.ready(0.4, wall).empty());
}

TEST(NodeInputQueue, OrderIsOldestFirstThenByName)
{
  InputQueue queue(0.0);
  const std::int64_t wall = 1000 * kSecond;
  queue.observe(
      { seen("a.pcd", 1, wall + 2), seen("b.pcd", 1, wall + 1), seen("c.pcd", 1, wall + 1) },
      0.0);
  EXPECT_EQ(queue.ready(0.0, wall), (std::vector<std::string>{ "b.pcd", "c.pcd", "a.pcd" }));
}

TEST(NodeInputQueue, VanishedAndRemovedNamesLeave)
{
  InputQueue queue(0.0);
  queue.observe({ seen("a.pcd", 1, 0), seen("b.pcd", 1, 0) }, 0.0);
  EXPECT_EQ(queue.size(), 2u);
  queue.remove("a.pcd");
  EXPECT_FALSE(queue.contains("a.pcd"));
  queue.observe({ seen("a.pcd", 1, 0) }, 1.0); // b vanished, a is back (a new file)
  EXPECT_TRUE(queue.contains("a.pcd"));
  EXPECT_FALSE(queue.contains("b.pcd"));
  EXPECT_EQ(queue.ready(1.0, 0), std::vector<std::string>{ "a.pcd" });
}

TEST(NodeInputQueue, ScanTakesFilesAndLinksButNotDirectories)
{
  hps_test::TempDir dir;
  dir.write("b.pcd", "12345");
  dir.write("a.PLY", "1");
  dir.write("notes.txt", "x");
  dir.write(".hidden.pcd", "x");
  std::filesystem::create_directory(dir.path() / "sub.pcd");
  std::filesystem::create_symlink(dir.path() / "nowhere", dir.path() / "dangling.xyz");
  const auto files = hps::node::scanDirectory(dir.path().string(), kPatterns);
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[0].name, "a.PLY");
  EXPECT_EQ(files[1].name, "b.pcd");
  EXPECT_EQ(files[1].size, 5u);
  EXPECT_GT(files[1].mtime_ns, 0);
  EXPECT_EQ(files[2].name, "dangling.xyz"); // taken, so that it fails visibly
  EXPECT_THROW(hps::node::scanDirectory(dir.file("missing"), kPatterns), hps::FileError);
}
