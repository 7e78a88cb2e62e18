#pragma once
/// \file test_node_support.h
/// \brief For the tests of hps_node's pieces: a generated box as a PCD file, and a --once run
/// of the node with its records parsed.

#include <pcl_hierarchical_seg/generator/generator.h>
#include <pcl_hierarchical_seg/node/pipeline_node.h>

#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <string>
#include <vector>

namespace hps_test {

/// The generator's box with `points` points (and its true normals) as a PCD cloud.
inline pcl::PointCloud<pcl::PointNormal>
boxCloud(std::size_t points, std::uint64_t seed = 1)
{
  hps::generator::GeneratorOptions options;
  options.points = points;
  options.seed = seed;
  const hps::generator::GeneratedModel model = hps::generator::generateModel("box", options);
  pcl::PointCloud<pcl::PointNormal> cloud;
  for (std::size_t i = 0; i < model.points.size(); ++i) {
    pcl::PointNormal p;
    p.getVector3fMap() = model.points.positions[i].cast<float>();
    p.getNormalVector3fMap() = model.points.normals[i].cast<float>();
    cloud.push_back(p);
  }
  return cloud;
}

/// boxCloud() written to `path` (binary PCD).
inline void
writeBoxCloud(const std::string& path, std::size_t points, std::uint64_t seed = 1)
{
  ASSERT_EQ(pcl::io::savePCDFileBinary(path, boxCloud(points, seed)), 0);
}

/// What a run of the node returned and printed. (Not "Run": inside a TEST body that name is
/// testing::Test::Run.)
struct NodeRun
{
  int status = -1;
  std::vector<nlohmann::json> records; ///< one per stdout line, parsed
};

/// runNode() with options.once, quiet, records to a temporary file, no stop request.
inline NodeRun
runNodeOnce(const hps::node::NodeConfig& config, hps::node::NodeOptions options = {})
{
  options.once = true;
  options.verbosity = hps::node::Verbosity::Quiet;
  std::FILE* records = std::tmpfile();
  NodeRun run;
  if (!records) {
    ADD_FAILURE() << "tmpfile failed";
    return run;
  }
  const hps::node::StopSignal stop;
  run.status = hps::node::runNode(config, options, records, stop);
  std::rewind(records);
  std::string line;
  for (int c; (c = std::fgetc(records)) != EOF;) {
    if (c != '\n') {
      line += static_cast<char>(c);
      continue;
    }
    run.records.push_back(nlohmann::json::parse(line));
    line.clear();
  }
  if (!line.empty())
    ADD_FAILURE() << "a record without its newline: " << line;
  std::fclose(records);
  return run;
}

/// The record named `name`, or nullptr.
inline const nlohmann::json*
recordOf(const NodeRun& run, const std::string& name)
{
  for (const nlohmann::json& r : run.records)
    if (r.at("name") == name)
      return &r;
  return nullptr;
}

} // namespace hps_test
