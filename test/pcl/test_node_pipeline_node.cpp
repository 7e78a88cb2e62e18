#include <pcl_hierarchical_seg/io/cloud_io.h>
#include <pcl_hierarchical_seg/io/segment_json.h>
#include <pcl_hierarchical_seg/node/job_directories.h>
#include <pcl_hierarchical_seg/node/pipeline_node.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fcntl.h>
#include <filesystem>
#include <sstream>
#include <unistd.h>

#include "temp_dir.h"
#include "test_node_support.h"

namespace fs = std::filesystem;
using hps::node::NodeConfig;
using hps::node::NodeOptions;
using nlohmann::json;

namespace {

/// A node over DIR/in -> DIR/out with small, quick settings.
NodeConfig
testConfig(const hps_test::TempDir& dir)
{
  NodeConfig config;
  config.input_directory = dir.file("in");
  config.output_directory = dir.file("out");
  config.settle_time = 0;
  config.poll_interval = 0.05;
  config.segmentation.threads = 2;
  fs::create_directories(config.input_directory);
  return config;
}

} // namespace

TEST(NodePipeline, OutputNames)
{
  NodeConfig config;
  config.output_directory = "out";
  config.tree_json = true;
  const hps::SegmentationOutputs o = hps::node::outputsFor(config, "scan.v2.ply");
  EXPECT_EQ(o.labelled_cloud, "out/scan.v2.labelled.pcd");
  EXPECT_EQ(o.segments_json, "out/scan.v2.segments.json");
  EXPECT_EQ(o.tree_json, "out/scan.v2.tree.json");
  config.labelled_cloud = false;
  EXPECT_TRUE(hps::node::outputsFor(config, "a.pcd").labelled_cloud.empty());
}

TEST(NodePipeline, OnceOverGoodAndBadFiles)
{
  hps_test::TempDir dir;
  const NodeConfig config = testConfig(dir);
  hps_test::writeBoxCloud(dir.file("in/box.pcd"), 1500);
  dir.write("in/empty.pcd", "");
  dir.write("in/three.xyz", "0 0 0\n1 0 0\n0 1 0\n");
  dir.write("in/notes.md", "not an input");
  const hps_test::NodeRun run = hps_test::runNodeOnce(config);
  EXPECT_EQ(run.status, hps::node::kNodeExitOk);
  ASSERT_EQ(run.records.size(), 3u);

  const json* box = hps_test::recordOf(run, "box");
  ASSERT_TRUE(box);
  EXPECT_EQ(box->at("status"), "done");
  EXPECT_EQ(box->at("input"), dir.file("in/box.pcd"));
  EXPECT_EQ(box->at("points"), 1500);
  EXPECT_GE(box->at("segments").get<int>(), 6);
  EXPECT_EQ(box->at("moved_to"), dir.file("in/done/box.pcd"));
  for (const char* stage : { "load", "knn", "clustering", "cut", "write", "total" })
    EXPECT_TRUE(box->at("timings").contains(stage)) << stage;
  EXPECT_EQ(box->at("outputs").at("labelled_cloud"), dir.file("out/box.labelled.pcd"));
  EXPECT_EQ(hps::readSegmentsJson(dir.file("out/box.segments.json")).segments.size(),
            box->at("segments").get<std::size_t>());
  EXPECT_FALSE(fs::exists(dir.file("out/box.tree.json"))); // not asked for

  const json* empty = hps_test::recordOf(run, "empty");
  ASSERT_TRUE(empty);
  EXPECT_EQ(empty->at("status"), "failed");
  EXPECT_EQ(empty->at("stage"), "input");
  EXPECT_EQ(empty->at("moved_to"), dir.file("in/failed/empty.pcd"));
  const json error_file =
      json::parse(hps_test::readBytes(dir.file("in/failed/empty.pcd.error.json")));
  EXPECT_EQ(error_file.at("error"), empty->at("error"));
  const json* three = hps_test::recordOf(run, "three");
  ASSERT_TRUE(three);
  EXPECT_NE(three->at("error").get<std::string>().find("only 3 points"), std::string::npos);

  EXPECT_TRUE(fs::exists(dir.file("in/notes.md"))); // not an input: left alone
  EXPECT_TRUE(fs::is_empty(dir.file("in/processing")));
  EXPECT_FALSE(fs::exists(dir.file("out/empty.labelled.pcd")));
}

TEST(NodePipeline, ALeftoverInProcessingIsRedoneAndStaleTemporariesGo)
{
  hps_test::TempDir dir;
  const NodeConfig config = testConfig(dir);
  fs::create_directories(dir.file("in/processing"));
  fs::create_directories(dir.file("out"));
  hps_test::writeBoxCloud(dir.file("in/processing/held.pcd"), 1500);
  dir.write("out/held.labelled.pcd", "half of an older run"); // replaced by the rerun
  dir.write("out/held.segments.json.tmp.1.2.3", "killed while writing");
  const hps_test::NodeRun run = hps_test::runNodeOnce(config);
  EXPECT_EQ(run.status, hps::node::kNodeExitOk);
  ASSERT_EQ(run.records.size(), 1u);
  EXPECT_EQ(run.records[0].at("status"), "done");
  EXPECT_EQ(run.records[0].at("recovered"), true);
  EXPECT_TRUE(fs::exists(dir.file("in/done/held.pcd")));
  EXPECT_FALSE(fs::exists(dir.file("out/held.segments.json.tmp.1.2.3")));
  EXPECT_EQ(hps::loadCloud(dir.file("out/held.labelled.pcd")).points->size(), 1500u);
}

TEST(NodePipeline, AStopBeforeTheStartProcessesNothing)
{
  hps_test::TempDir dir;
  const NodeConfig config = testConfig(dir);
  dir.write("in/a.xyz", "0 0 0\n");
  std::FILE* records = std::tmpfile();
  hps::node::StopSignal stop;
  stop.request();
  NodeOptions options;
  options.verbosity = hps::node::Verbosity::Quiet;
  EXPECT_EQ(hps::node::runNode(config, options, records, stop), hps::node::kNodeExitOk);
  EXPECT_EQ(std::ftell(records), 0);
  std::fclose(records);
  EXPECT_TRUE(fs::exists(dir.file("in/a.xyz")));
}

TEST(NodePipeline, OneNodePerDirectoryAndAMissingInput)
{
  hps_test::TempDir dir;
  NodeConfig config = testConfig(dir);
  {
    const hps::node::DirectoryLock held(config.input_directory);
    EXPECT_EQ(hps_test::runNodeOnce(config).status, hps::node::kNodeExitStartup);
  }
  config.input_directory = dir.file("missing");
  EXPECT_EQ(hps_test::runNodeOnce(config).status, hps::node::kNodeExitStartup);
}

TEST(NodePipeline, StdinClouds)
{
  hps_test::TempDir dir;
  NodeConfig config = testConfig(dir);
  config.source = hps::node::InputSource::Stdin;
  config.stdin_name = "cam";
  hps_test::writeBoxCloud(dir.file("box.pcd"), 1500);
  const std::string box = hps_test::readBytes(dir.file("box.pcd"));
  const std::string nan_only = "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                               "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\nnan nan nan\nnan nan "
                               "nan\n";
  const std::string stream_path = dir.write("stream", box + nan_only + "garbage\n" + box);
  NodeOptions options;
  options.stdin_fd = ::open(stream_path.c_str(), O_RDONLY);
  ASSERT_GE(options.stdin_fd, 0);
  const hps_test::NodeRun run = hps_test::runNodeOnce(config, options);
  ::close(options.stdin_fd);
  EXPECT_EQ(run.status, hps::node::kNodeExitOk);
  ASSERT_EQ(run.records.size(), 4u);
  EXPECT_EQ(run.records[0].at("name"), "cam_000001");
  EXPECT_EQ(run.records[0].at("status"), "done");
  EXPECT_EQ(run.records[0].at("input"), "stdin");
  EXPECT_EQ(run.records[0].at("index"), 1);
  EXPECT_EQ(run.records[1].at("status"), "failed");
  EXPECT_EQ(run.records[2].at("status"), "failed");
  EXPECT_NE(run.records[2].at("error").get<std::string>().find("stdin cloud 3"),
            std::string::npos);
  EXPECT_EQ(run.records[3].at("name"), "cam_000004");
  EXPECT_EQ(run.records[3].at("status"), "done");
  EXPECT_TRUE(fs::exists(dir.file("out/cam_000001.labelled.pcd")));
  EXPECT_TRUE(fs::exists(dir.file("out/cam_000004.segments.json")));
  // The failed clouds are kept with their reasons; nothing else is left behind.
  EXPECT_EQ(hps_test::readBytes(dir.file("out/failed/cam_000002.pcd")), nan_only);
  EXPECT_TRUE(fs::exists(dir.file("out/failed/cam_000002.pcd.error.json")));
  EXPECT_TRUE(fs::exists(dir.file("out/failed/cam_000003.pcd.error.json")));
  EXPECT_FALSE(fs::exists(dir.file("out/.hps_node_stdin.pcd")));
}
