// The apps' operator new (apps/common/huge_page_allocation.cpp), linked into this test as it
// is into the apps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <memory>
#include <new>
#include <sstream>
#include <string>
#include <vector>

namespace {

/// The system's transparent-huge-page setting: "always", "madvise", "never" or "" (unknown).
std::string
hugePageSetting()
{
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  std::getline(in, line);
  const std::size_t open = line.find('['), close = line.find(']');
  return open != std::string::npos && close > open ? line.substr(open + 1, close - open - 1)
                                                   : std::string();
}

/// kB of huge pages in the mappings of this process that overlap [begin, begin + size)
/// (/proc/self/smaps; the kernel splits an advised range off the mapping around it).
long
hugePagesKbIn(const void* begin, std::size_t size)
{
  const std::uintptr_t lo = reinterpret_cast<std::uintptr_t>(begin), hi = lo + size;
  std::ifstream in("/proc/self/smaps");
  std::string line;
  bool overlaps = false;
  long total = -1;
  while (std::getline(in, line)) {
    std::uintptr_t first = 0, last = 0;
    char dash = 0;
    std::istringstream head(line);
    if (line.find(' ') > line.find('-') && head >> std::hex >> first >> dash >> last &&
        dash == '-') {
      overlaps = first < hi && last > lo;
      continue;
    }
    long kb = 0;
    if (overlaps && line.rfind("AnonHugePages:", 0) == 0 &&
        std::istringstream(line.substr(14)) >> kb)
      total = std::max(total, 0L) + kb;
  }
  return total;
}

} // namespace

TEST(HugePageAllocation, LargeBlocksAreMappedWithHugePages)
{
  const std::string setting = hugePageSetting();
  if (setting != "always" && setting != "madvise")
    GTEST_SKIP() << "transparent huge pages are '" << setting << "' here: nothing to test";
  std::vector<char> block(64u << 20);
  std::memset(block.data(), 1, block.size()); // first touch: where the pages are chosen
  const long kb = hugePagesKbIn(block.data(), block.size());
  ASSERT_GE(kb, 0) << "the block's mapping is not in /proc/self/smaps";
  EXPECT_GT(kb, 0) << "64 MB written, no huge page among them";
}

TEST(HugePageAllocation, EverySizeIsUsableAndFreed)
{
  for (const std::size_t size :
       { std::size_t(0), std::size_t(1), std::size_t(4095), (std::size_t(2) << 20) - 1,
         (std::size_t(4) << 20) + 1, std::size_t(100) << 20 }) {
    std::unique_ptr<unsigned char[]> block(new unsigned char[size > 0 ? size : 1]);
    ASSERT_NE(block.get(), nullptr);
    block[0] = 7;
    block[size > 0 ? size - 1 : 0] = 9;
    EXPECT_EQ(block[0] + block[size > 0 ? size - 1 : 0], size > 1 ? 16 : 18);
  }
  // operator new(0) gives distinct pointers, as the standard asks.
  void* a = ::operator new(0);
  void* b = ::operator new(0);
  EXPECT_NE(a, b);
  ::operator delete(a);
  ::operator delete(b);
  // The nothrow form goes through the replaced one and gives null instead of throwing.
  void* none = ::operator new(std::size_t(1) << 62, std::nothrow);
  EXPECT_EQ(none, nullptr);
}

TEST(HugePageAllocation, AnImpossibleSizeThrowsBadAlloc)
{
  EXPECT_THROW(
      {
        void* p = ::operator new(std::size_t(1) << 62);
        ::operator delete(p);
      },
      std::bad_alloc);
}
