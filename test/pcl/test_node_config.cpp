#include <pcl_hierarchical_seg/io/config.h>
#include <pcl_hierarchical_seg/io/mesh_io.h>
#include <pcl_hierarchical_seg/node/node_config.h>

#include <gtest/gtest.h>

#include "temp_dir.h"

using hps::FileError;
using hps::node::checkNodeConfig;
using hps::node::InputSource;
using hps::node::NodeConfig;
using hps::node::parseNodeConfig;
using hps::node::WatchMode;

namespace {

/// parseNodeConfig must fail with a message holding every one of `parts`.
void
expectConfigError(const std::string& yaml, const std::vector<std::string>& parts)
{
  try {
    parseNodeConfig(yaml, "node.yaml");
    ADD_FAILURE() << "accepted:\n" << yaml;
  } catch (const FileError& e) {
    EXPECT_EQ(e.file(), "node.yaml");
    for (const std::string& part : parts)
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos)
          << "'" << e.what() << "' lacks '" << part << "' for:\n"
          << yaml;
  }
}

bool
sameConfig(const NodeConfig& a, const NodeConfig& b)
{
  return a.source == b.source && a.input_directory == b.input_directory &&
         a.patterns == b.patterns && a.watch == b.watch && a.poll_interval == b.poll_interval &&
         a.settle_time == b.settle_time && a.stdin_name == b.stdin_name &&
         a.estimate_normals == b.estimate_normals && a.mesh_points == b.mesh_points &&
         a.output_directory == b.output_directory &&
         a.labelled_cloud == b.labelled_cloud && a.segments_json == b.segments_json &&
         a.tree_json == b.tree_json && a.binary == b.binary &&
         hps::listParameters(a.segmentation) == hps::listParameters(b.segmentation);
}

} // namespace

TEST(NodeConfig, EmptyTextGivesTheDefaults)
{
  EXPECT_TRUE(sameConfig(parseNodeConfig("", "x"), NodeConfig()));
  EXPECT_TRUE(sameConfig(parseNodeConfig("# only a comment\n", "x"), NodeConfig()));
  EXPECT_TRUE(
      sameConfig(parseNodeConfig("input:\noutput:\nsegmentation:\n", "x"), NodeConfig()));
}

TEST(NodeConfig, EveryKey)
{
  const NodeConfig c = parseNodeConfig(R"(input:
  source: stdin
  directory: /data/in
  patterns: ["*.pcd", "scan_*.ply"]
  watch: poll
  poll_interval: 0.25
  settle_time: 0
  stdin_name: cam
  estimate_normals: true
  mesh_points: 20000
output:
  directory: out dir
  labelled_cloud: false
  segments_json: true
  tree_json: true
  binary: false
segmentation:
  k_normals: 40
  cut: skip_violating_merges
  primitives: [plane, cylinder]
)",
                                       "node.yaml");
  EXPECT_EQ(c.source, InputSource::Stdin);
  EXPECT_EQ(c.input_directory, "/data/in");
  EXPECT_EQ(c.patterns, (std::vector<std::string>{ "*.pcd", "scan_*.ply" }));
  EXPECT_EQ(c.watch, WatchMode::Poll);
  EXPECT_EQ(c.poll_interval, 0.25);
  EXPECT_EQ(c.settle_time, 0);
  EXPECT_EQ(c.stdin_name, "cam");
  EXPECT_TRUE(c.estimate_normals);
  EXPECT_EQ(c.mesh_points, 20000u);
  EXPECT_EQ(c.output_directory, "out dir");
  EXPECT_FALSE(c.labelled_cloud);
  EXPECT_TRUE(c.segments_json);
  EXPECT_TRUE(c.tree_json);
  EXPECT_FALSE(c.binary);
  hps::SegmentationParameters expected;
  expected.k_normals = 40;
  expected.cut = hps::CutMethod::SkipViolatingMerges;
  expected.primitives = hps::primitiveMaskFromNames({ "plane", "cylinder" });
  EXPECT_EQ(hps::listParameters(c.segmentation), hps::listParameters(expected));
}

TEST(NodeConfig, SegmentationAsFlowMapAndSinglePattern)
{
  const NodeConfig c = parseNodeConfig("segmentation: {k_graph: 12, refine: false}\n"
                                       "input: {patterns: \"*.xyz\"}\n",
                                       "x");
  EXPECT_EQ(c.segmentation.k_graph, 12u);
  EXPECT_FALSE(c.segmentation.refine);
  EXPECT_EQ(c.patterns, std::vector<std::string>{ "*.xyz" });
}

TEST(NodeConfig, TheBundledFileParses)
{
  const NodeConfig c = hps::node::readNodeConfigFile(HPS_SOURCE_DIR "/config/node.yaml");
  EXPECT_EQ(c.input_directory, "scans");
  EXPECT_EQ(c.output_directory, "segmented");
  // Apart from the directories, it gives the defaults.
  NodeConfig defaults;
  defaults.input_directory = c.input_directory;
  defaults.output_directory = c.output_directory;
  EXPECT_TRUE(sameConfig(c, defaults));
  EXPECT_NO_THROW(checkNodeConfig(c));
  // The apps' mesh default, and meshes among the default patterns.
  EXPECT_EQ(defaults.mesh_points, hps::kDefaultMeshPoints);
  EXPECT_EQ(defaults.patterns,
            (std::vector<std::string>{ "*.pcd", "*.ply", "*.xyz", "*.txt", "*.stl", "*.off" }));
}

TEST(NodeConfig, YamlRoundTrip)
{
  NodeConfig c;
  c.source = InputSource::Stdin;
  c.input_directory = "in \"quoted\" \\ dir";
  c.patterns = { "*.PCD", "a?b*.txt" };
  c.watch = WatchMode::Inotify;
  c.poll_interval = 0.1;
  c.settle_time = 2.5;
  c.mesh_points = 777;
  c.output_directory = "out";
  c.tree_json = true;
  c.binary = false;
  c.segmentation.epsilon = 0.0123;
  c.segmentation.cut = hps::CutMethod::StopAtFirstViolation;
  const std::string yaml = hps::node::nodeConfigToYaml(c);
  EXPECT_TRUE(sameConfig(parseNodeConfig(yaml, "round trip"), c)) << yaml;
}

TEST(NodeConfig, ErrorsNameTheLineAndTheKey)
{
  expectConfigError("input:\n  directory: in\n  dirctory: x\n",
                    { "line 3", "unknown key 'input.dirctory'", "directory, patterns" });
  expectConfigError("inputs:\n  directory: in\n", { "line 1", "unknown section 'inputs'" });
  expectConfigError("input:\n  watch: inotify\n  watch: poll\n",
                    { "line 3", "'input.watch' is given twice" });
  expectConfigError("output: {binary: yes}\n",
                    { "line 1", "'output.binary'", "true or false" });
  expectConfigError("input:\n  poll_interval: 0\n", { "line 2", "more than 0" });
  expectConfigError("input:\n  poll_interval: fast\n", { "line 2", "number of seconds" });
  expectConfigError("input:\n  settle_time: -1\n", { "line 2", "'input.settle_time'" });
  expectConfigError("input:\n  settle_time: 7200\n",
                    { "line 2", "0 to 3600 seconds, not 7200" });
  expectConfigError("input:\n  source: camera\n", { "directory or stdin" });
  expectConfigError("input:\n  watch: fanotify\n", { "auto, inotify or poll" });
  expectConfigError("input:\n  patterns: []\n", { "list of file name patterns" });
  expectConfigError("input:\n  patterns: [\"sub/*.pcd\"]\n", { "without '/'" });
  expectConfigError("input:\n  stdin_name: \"\"\n", { "'input.stdin_name'" });
  expectConfigError("input:\n  mesh_points: 0\n",
                    { "line 2", "'input.mesh_points'", "from 1 to 100000000, not '0'" });
  expectConfigError("input:\n  mesh_points: -5\n", { "line 2", "whole number" });
  expectConfigError("input:\n  directory:\n", { "line 2", "has no value" });
  expectConfigError("input:\n  directory: [a, b]\n", { "single value" });
  expectConfigError("input: 3\n", { "'input' must be a map" });
  expectConfigError("- a\n- b\n", { "must be a map with the sections" });
  expectConfigError("input: {directory: [}\n", { "not valid YAML" });
}

TEST(NodeConfig, SegmentationErrorsGiveTheNodeFileLines)
{
  // io/config.h's messages, with the lines of the node file.
  expectConfigError("input:\n  directory: in\nsegmentation:\n  k_graph: 10\n  k_grpah: 12\n"
                    "output:\n  directory: out\n",
                    { "line 5", "k_grpah", "k_graph" });
  expectConfigError("segmentation:\n  # a comment\n\n  cut: sideways\n", { "line 4", "cut" });
  expectConfigError("segmentation: {k_graph: 10,\n   epsilon: big}\n", { "line 2", "epsilon" });
  expectConfigError("segmentation:\n  k_graph: 10\n  k_graph: 11\n", { "line 3", "twice" });
  expectConfigError("segmentation:\n  k_normals: 0\n", { "k_normals" }); // validateParameters
  expectConfigError("segmentation: 12\n", { "line 1", "'segmentation' must be a map" });
  // A section after segmentation is not read as part of it.
  const NodeConfig c = parseNodeConfig("segmentation:\n  k_graph: 9\n# note\noutput:\n  "
                                       "directory: o\n",
                                       "x");
  EXPECT_EQ(c.segmentation.k_graph, 9u);
  EXPECT_EQ(c.output_directory, "o");
}

TEST(NodeConfig, FileErrors)
{
  hps_test::TempDir dir;
  EXPECT_THROW(hps::node::readNodeConfigFile(dir.file("missing.yaml")), FileError);
  EXPECT_THROW(hps::node::readNodeConfigFile(dir.path().string()), FileError);
  const std::string path = dir.write("bad.yaml", "output:\n  tree_json: maybe\n");
  try {
    hps::node::readNodeConfigFile(path);
    ADD_FAILURE();
  } catch (const FileError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(e.problem().find("line 2"), std::string::npos) << e.what();
  }
}

TEST(NodeConfig, CheckAfterTheCommandLine)
{
  NodeConfig c;
  EXPECT_THROW(checkNodeConfig(c), std::invalid_argument); // no input directory
  c.input_directory = "in";
  EXPECT_THROW(checkNodeConfig(c), std::invalid_argument); // no output directory
  c.output_directory = "out";
  EXPECT_NO_THROW(checkNodeConfig(c));
  c.output_directory = "in/";
  EXPECT_THROW(checkNodeConfig(c), std::invalid_argument); // the same directory
  c.output_directory = "in/out";
  EXPECT_NO_THROW(checkNodeConfig(c));
  c.labelled_cloud = c.segments_json = c.tree_json = false;
  EXPECT_THROW(checkNodeConfig(c), std::invalid_argument); // no output
  NodeConfig s;
  s.source = InputSource::Stdin;
  s.output_directory = "out";
  EXPECT_NO_THROW(checkNodeConfig(s)); // stdin needs no input directory
}
