#include <pcl_hierarchical_seg/io/cloud_io.h>
#include <pcl_hierarchical_seg/node/pcd_stream.h>

#include <pcl/io/pcd_io.h>

#include <gtest/gtest.h>

#include <sstream>

#include "temp_dir.h"

using hps::node::PcdStreamSplitter;
using Status = PcdStreamSplitter::Status;

namespace {

/// A source over a string, handing out at most `chunk` bytes a call.
hps::node::ByteSource
stringSource(const std::string& text, std::size_t chunk = 1 << 20)
{
  auto position = std::make_shared<std::size_t>(0);
  return [text, chunk, position](char* buffer, std::size_t size) {
    const std::size_t n = std::min({ size, chunk, text.size() - *position });
    std::copy_n(text.data() + *position, n, buffer);
    *position += n;
    return n;
  };
}

pcl::PointCloud<pcl::PointXYZ>
line(std::size_t n, float offset)
{
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (std::size_t i = 0; i < n; ++i)
    cloud.push_back(pcl::PointXYZ(offset + 0.5f * static_cast<float>(i), offset, 1.0f));
  return cloud;
}

/// The three PCD encodings of small clouds, as PCL writes them.
std::vector<std::string>
pcdFiles(const hps_test::TempDir& dir)
{
  std::vector<std::string> files;
  pcl::PCDWriter writer;
  writer.writeASCII(dir.file("a.pcd"), line(5, 0));
  writer.writeBinary(dir.file("b.pcd"), line(7, 10));
  writer.writeBinaryCompressed(dir.file("c.pcd"), line(9, 20));
  for (const char* name : { "a.pcd", "b.pcd", "c.pcd" })
    files.push_back(hps_test::readBytes(dir.file(name)));
  return files;
}

/// Splits the whole stream: the clouds' bytes and the errors, in order.
struct Split
{
  std::vector<std::string> clouds;
  std::vector<std::string> errors;
  std::vector<Status> order;
};

Split
splitAll(const std::string& stream, std::size_t chunk = 1 << 20)
{
  PcdStreamSplitter splitter(stringSource(stream, chunk));
  Split split;
  for (int guard = 0; guard < 100; ++guard) {
    std::ostringstream sink;
    const PcdStreamSplitter::Result r = splitter.next(sink);
    EXPECT_FALSE(splitter.inCloud());
    if (r.status == Status::End)
      return split;
    split.order.push_back(r.status);
    if (r.status == Status::Cloud) {
      EXPECT_EQ(r.bytes, sink.str().size());
      split.clouds.push_back(sink.str());
    } else
      split.errors.push_back(r.error);
  }
  ADD_FAILURE() << "no end";
  return split;
}

} // namespace

TEST(NodePcdStream, ConcatenatedCloudsOfEveryEncoding)
{
  hps_test::TempDir dir;
  const std::vector<std::string> files = pcdFiles(dir);
  const std::string stream = files[0] + files[1] + files[2] + files[1];
  for (const std::size_t chunk :
       { std::size_t{ 1 }, std::size_t{ 7 }, std::size_t{ 1 << 20 } }) {
    const Split split = splitAll(stream, chunk);
    ASSERT_EQ(split.clouds.size(), 4u) << "chunk " << chunk;
    EXPECT_TRUE(split.errors.empty());
    EXPECT_EQ(split.clouds[0], files[0]);
    EXPECT_EQ(split.clouds[1], files[1]);
    EXPECT_EQ(split.clouds[2], files[2]);
    EXPECT_EQ(split.clouds[3], files[1]);
  }
  // Each cut cloud loads as the file it came from.
  const Split split = splitAll(stream);
  const std::size_t sizes[] = { 5, 7, 9, 7 };
  for (std::size_t i = 0; i < split.clouds.size(); ++i) {
    const std::string path = dir.write("cut" + std::to_string(i) + ".pcd", split.clouds[i]);
    EXPECT_EQ(hps::loadCloud(path).points->size(), sizes[i]);
  }
}

TEST(NodePcdStream, BlankLinesAndZeroPaddingBetweenClouds)
{
  hps_test::TempDir dir;
  const std::vector<std::string> files = pcdFiles(dir);
  const std::string stream =
      "\n\n" + files[1] + std::string(100, '\0') + files[0] + "\n  \n" + files[2] + "\n";
  const Split split = splitAll(stream);
  ASSERT_EQ(split.clouds.size(), 3u);
  EXPECT_TRUE(split.errors.empty());
  EXPECT_EQ(split.clouds[0], files[1]);
  EXPECT_EQ(split.clouds[1], files[0]);
  EXPECT_EQ(split.clouds[2], files[2]);
  EXPECT_TRUE(splitAll("").clouds.empty());
  EXPECT_TRUE(splitAll("\n\n").order.empty());
}

TEST(NodePcdStream, TruncatedLastCloud)
{
  hps_test::TempDir dir;
  const std::vector<std::string> files = pcdFiles(dir);
  std::vector<std::string> cut = { files[1].substr(0, files[1].size() - 5),
                                   files[2].substr(0, files[2].size() - 5) };
  cut.push_back(files[0].substr(0, files[0].rfind('\n', files[0].size() - 2) + 1)); // a line
  for (const std::string& truncated : cut) {
    const Split split = splitAll(files[0] + truncated);
    ASSERT_EQ(split.order, (std::vector<Status>{ Status::Cloud, Status::Error }));
    EXPECT_NE(split.errors[0].find("the stream ended"), std::string::npos) << split.errors[0];
  }
  const Split header_only = splitAll(files[1].substr(0, 40));
  ASSERT_EQ(header_only.errors.size(), 1u);
  EXPECT_NE(header_only.errors[0].find("inside a PCD header"), std::string::npos);
}

TEST(NodePcdStream, GarbageIsSkippedToTheNextHeader)
{
  hps_test::TempDir dir;
  const std::vector<std::string> files = pcdFiles(dir);
  const Split split = splitAll("hello\nworld\n" + files[0] + "junk\n" + files[1]);
  ASSERT_EQ(split.order, (std::vector<Status>{ Status::Error, Status::Cloud, Status::Error,
                                               Status::Cloud }));
  EXPECT_NE(split.errors[0].find("not the start of a PCD header: 'hello'"), std::string::npos);
  EXPECT_EQ(split.clouds[0], files[0]);
  EXPECT_EQ(split.clouds[1], files[1]);
}

TEST(NodePcdStream, AShortAsciiBodyLeavesTheNextCloudWhole)
{
  hps_test::TempDir dir;
  const std::vector<std::string> files = pcdFiles(dir);
  std::string short_ascii = files[0];
  short_ascii.erase(short_ascii.rfind("\n", short_ascii.size() - 2) + 1); // drop the last point
  const Split split = splitAll(short_ascii + files[1]);
  ASSERT_EQ(split.order, (std::vector<Status>{ Status::Error, Status::Cloud }));
  EXPECT_NE(split.errors[0].find("after 4 of 5 points"), std::string::npos) << split.errors[0];
  EXPECT_EQ(split.clouds[0], files[1]);
}

TEST(NodePcdStream, BadHeaders)
{
  hps_test::TempDir dir;
  const std::string good = pcdFiles(dir)[1];
  const auto firstError = [&](const std::string& header) {
    const Split split = splitAll(header + good);
    EXPECT_EQ(split.clouds.size(), 1u) << header; // the good cloud after it survives
    return split.errors.empty() ? std::string() : split.errors[0];
  };
  EXPECT_NE(firstError("VERSION .7\nFIELDS x\nSIZE four\nDATA binary\n").find("SIZE"),
            std::string::npos);
  EXPECT_NE(firstError("VERSION .7\nFIELDS x\nBOGUS 1\nDATA ascii\n").find("unknown header"),
            std::string::npos);
  EXPECT_NE(firstError("VERSION .7\nSIZE 4\nPOINTS 1\nDATA zipped\n").find("unknown DATA"),
            std::string::npos);
  EXPECT_NE(firstError("VERSION .7\nSIZE 4\nDATA binary\n").find("neither POINTS"),
            std::string::npos);
  EXPECT_NE(firstError("VERSION .7\nSIZE 4 4\nCOUNT 1\nPOINTS 2\nDATA binary\n").find("COUNT"),
            std::string::npos);
  EXPECT_NE(firstError("VERSION .7\nFIELDS x\nPOINTS 3\nDATA binary\n").find("without SIZE"),
            std::string::npos);
  EXPECT_NE(firstError("VERSION .7\nFIELDS x\nSIZE 4\n").find("without a DATA line"),
            std::string::npos);
  // A body larger than the limit is refused before it is read.
  PcdStreamSplitter small(stringSource("VERSION .7\nSIZE 4 4 4\nPOINTS 1000\nDATA binary\n"),
                          1000);
  std::ostringstream sink;
  const auto r = small.next(sink);
  EXPECT_EQ(r.status, Status::Error);
  EXPECT_NE(r.error.find("larger than 1000 bytes"), std::string::npos) << r.error;
}

TEST(NodePcdStream, InCloudWhileACloudIsRead)
{
  hps_test::TempDir dir;
  const std::string file = pcdFiles(dir)[1];
  const PcdStreamSplitter* self = nullptr;
  std::vector<bool> states;
  std::size_t position = 0;
  PcdStreamSplitter splitter([&](char* buffer, std::size_t size) {
    states.push_back(self->inCloud());
    const std::size_t n = std::min({ size, std::size_t{ 16 }, file.size() - position });
    std::copy_n(file.data() + position, n, buffer);
    position += n;
    return n;
  });
  self = &splitter;
  std::ostringstream sink;
  EXPECT_EQ(splitter.next(sink).status, Status::Cloud);
  EXPECT_FALSE(splitter.inCloud());
  EXPECT_EQ(splitter.next(sink).status, Status::End);
  ASSERT_GE(states.size(), 2u);
  EXPECT_FALSE(states.front()); // waiting for a cloud to begin
  EXPECT_NE(std::find(states.begin(), states.end(), true), states.end()); // inside it
  EXPECT_FALSE(states.back()); // waiting for the next
}
