// Tests of the JSON documents (io/segment_json.h): SEGMENTS.json round trips with every
// primitive type and a segment without one, the named params against the coefficients, the
// documented conventions (plane point, cylinder axis point), damaged documents; the tree
// document on a hand-made tree and on a real one from the pipeline, and its checks.
#include <pcl_hierarchical_seg/core/segmentation_pipeline.h>
#include <pcl_hierarchical_seg/generator/generator.h>
#include <pcl_hierarchical_seg/io/config.h>
#include <pcl_hierarchical_seg/io/segment_json.h>
#include <pcl_hierarchical_seg/primitive_coefficients.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <numeric>

#include "temp_dir.h"

namespace {

using hps::FileError;
using hps::Primitive;
using hps::SegmentsDocument;
using hps_test::TempDir;

const Eigen::Vector3d kAxis = Eigen::Vector3d(1, 2, 2) / 3.0;

std::vector<Primitive>
examplePrimitives()
{
  return { hps::Plane{ kAxis, -1.5 }, hps::Sphere{ Eigen::Vector3d(1, -2, 3), 0.75 },
           hps::Cylinder{ Eigen::Vector3d(0.5, 0, 1), kAxis, 0.3 },
           hps::Cone{ Eigen::Vector3d(-1, 1, 0), kAxis, 0.4 },
           hps::Torus{ Eigen::Vector3d(2, 2, -1), kAxis, 1.5, 0.25 } };
}

SegmentsDocument
exampleDocument()
{
  SegmentsDocument doc;
  doc.input = { "scans/part one.pcd", 1234,      1200,  "estimated",
                141.42135623730951,   1.0 / 3e3, 2.5e-3 };
  const auto primitives = examplePrimitives();
  for (std::size_t i = 0; i < primitives.size(); ++i)
    doc.segments.push_back(hps::makeSegmentRecord(
        static_cast<std::uint32_t>(i), 300 - 10 * i,
        1e-4 * (1.0 + static_cast<double>(i)) / 3.0,
        Eigen::Vector3d(0.1 * static_cast<double>(i), -1.0 / 3.0, 7), primitives[i]));
  doc.segments.push_back(
      hps::makeSegmentRecord(5, 2, 0, Eigen::Vector3d(1, 2, 3), std::nullopt));
  doc.parameters.k_normals = 40;
  doc.parameters.cut = hps::CutMethod::SkipViolatingMerges;
  doc.parameters.epsilon = 0.1 + 0.2;
  doc.timings.knn = 0.125;
  doc.timings.clustering = 1.0 / 3.0;
  doc.timings.fitting = 2e-5;
  return doc;
}

void
expectSamePrimitive(const Primitive& a, const Primitive& b, double tolerance = 0)
{
  ASSERT_EQ(hps::typeOf(a), hps::typeOf(b));
  const auto ca = hps::toModelCoefficients(a).values;
  const auto cb = hps::toModelCoefficients(b).values;
  ASSERT_EQ(ca.size(), cb.size());
  for (std::size_t i = 0; i < ca.size(); ++i)
    EXPECT_NEAR(ca[i], cb[i], tolerance) << i;
}

void
expectSameDocument(const SegmentsDocument& a, const SegmentsDocument& b)
{
  EXPECT_EQ(a.version, b.version);
  EXPECT_EQ(a.input.path, b.input.path);
  EXPECT_EQ(a.input.points, b.input.points);
  EXPECT_EQ(a.input.valid_points, b.input.valid_points);
  EXPECT_EQ(a.input.normals, b.input.normals);
  EXPECT_EQ(a.input.bbox_diagonal, b.input.bbox_diagonal);
  EXPECT_EQ(a.input.noise_level, b.input.noise_level);
  EXPECT_EQ(a.input.point_spacing, b.input.point_spacing);
  ASSERT_EQ(a.segments.size(), b.segments.size());
  for (std::size_t i = 0; i < a.segments.size(); ++i) {
    const hps::SegmentRecord& s = a.segments[i];
    const hps::SegmentRecord& t = b.segments[i];
    EXPECT_EQ(s.id, t.id);
    EXPECT_EQ(s.n_points, t.n_points);
    EXPECT_EQ(s.rms, t.rms);
    EXPECT_EQ(s.centroid, t.centroid);
    ASSERT_EQ(s.primitive.has_value(), t.primitive.has_value()) << i;
    if (!s.primitive)
      continue;
    // The params carry exact doubles: the primitives are equal, not just close.
    std::visit(
        [&](const auto& p) {
          using T = std::decay_t<decltype(p)>;
          const T& q = std::get<T>(*t.primitive);
          if constexpr (std::is_same_v<T, hps::Plane>) {
            EXPECT_EQ(p.normal, q.normal);
            EXPECT_EQ(p.d, q.d);
          } else if constexpr (std::is_same_v<T, hps::Sphere>) {
            EXPECT_EQ(p.center, q.center);
            EXPECT_EQ(p.radius, q.radius);
          } else if constexpr (std::is_same_v<T, hps::Cylinder>) {
            EXPECT_EQ(p.axis_point, q.axis_point);
            EXPECT_EQ(p.axis_dir, q.axis_dir);
            EXPECT_EQ(p.radius, q.radius);
          } else if constexpr (std::is_same_v<T, hps::Cone>) {
            EXPECT_EQ(p.apex, q.apex);
            EXPECT_EQ(p.axis_dir, q.axis_dir);
            EXPECT_EQ(p.half_angle, q.half_angle);
          } else {
            EXPECT_EQ(p.center, q.center);
            EXPECT_EQ(p.axis_dir, q.axis_dir);
            EXPECT_EQ(p.major_radius, q.major_radius);
            EXPECT_EQ(p.minor_radius, q.minor_radius);
          }
        },
        *s.primitive);
  }
  EXPECT_EQ(hps::listParameters(a.parameters), hps::listParameters(b.parameters));
  EXPECT_EQ(a.timings.knn, b.timings.knn);
  EXPECT_EQ(a.timings.clustering, b.timings.clustering);
  EXPECT_EQ(a.timings.fitting, b.timings.fitting);
  EXPECT_EQ(a.timings.total(), b.timings.total());
}

/// `mutate` applied to the example document's JSON must make the reader fail with
/// `problem` in a message naming the source.
template <typename Mutate>
void
expectReadError(const Mutate& mutate, const std::string& problem)
{
  nlohmann::ordered_json j =
      nlohmann::ordered_json::parse(hps::segmentsToJson(exampleDocument()));
  mutate(j);
  try {
    hps::segmentsFromJson(j.dump(), "doc.json");
    ADD_FAILURE() << "accepted a damaged document (expected '" << problem << "')";
  } catch (const FileError& e) {
    EXPECT_EQ(e.file(), "doc.json");
    EXPECT_NE(e.problem().find(problem), std::string::npos)
        << "message '" << e.what() << "', expected '" << problem << "'";
  }
}

TEST(SegmentJson, RoundTrip)
{
  const SegmentsDocument doc = exampleDocument();
  expectSameDocument(hps::segmentsFromJson(hps::segmentsToJson(doc), "mem"), doc);
  expectSameDocument(hps::segmentsFromJson(hps::segmentsToJson(doc, -1), "mem"), doc);
  TempDir dir;
  hps::writeSegmentsJson(dir.file("s.json"), doc);
  expectSameDocument(hps::readSegmentsJson(dir.file("s.json")), doc);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{ "s.json" });
  // A file written before the measured noise and spacing were recorded still reads.
  nlohmann::ordered_json older = nlohmann::ordered_json::parse(hps::segmentsToJson(doc));
  older["input"].erase("noise_level");
  older["input"].erase("point_spacing");
  const SegmentsDocument read = hps::segmentsFromJson(older.dump(), "older.json");
  EXPECT_EQ(read.input.noise_level, 0);
  EXPECT_EQ(read.input.point_spacing, 0);
  EXPECT_EQ(read.input.bbox_diagonal, doc.input.bbox_diagonal);
}

TEST(SegmentJson, DocumentLayout)
{
  const SegmentsDocument doc = exampleDocument();
  const nlohmann::json j = nlohmann::json::parse(hps::segmentsToJson(doc));
  EXPECT_EQ(j["format"], "hps_segments");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["input"]["path"], "scans/part one.pcd");
  EXPECT_EQ(j["input"]["valid_points"], 1200);
  ASSERT_EQ(j["segments"].size(), 6u);
  const std::vector<std::vector<std::string>> keys = {
    { "d", "normal", "point" },
    { "center", "radius" },
    { "axis_dir", "axis_point", "radius" },
    { "apex", "axis_dir", "half_angle" },
    { "axis_dir", "center", "major_radius", "minor_radius" },
    {},
  };
  const char* const types[] = { "plane", "sphere", "cylinder", "cone", "torus" };
  for (std::size_t i = 0; i < 6; ++i) {
    const nlohmann::json& s = j["segments"][i];
    std::vector<std::string> names;
    for (const auto& [name, value] : s["params"].items())
      names.push_back(name);
    EXPECT_EQ(names, keys[i]) << i;
    EXPECT_EQ(s["id"], i);
    if (i == 5) {
      EXPECT_TRUE(s["type"].is_null());
      EXPECT_TRUE(s["coefficients"].empty());
      continue;
    }
    EXPECT_EQ(s["type"], types[i]);
    // The coefficients are the float layout of primitive_coefficients.h, written short.
    const auto expected = hps::toModelCoefficients(*doc.segments[i].primitive).values;
    ASSERT_EQ(s["coefficients"].size(), expected.size());
    for (std::size_t c = 0; c < expected.size(); ++c)
      EXPECT_EQ(s["coefficients"][c].get<float>(), expected[c]);
  }
  const std::string text = hps::segmentsToJson(doc);
  EXPECT_EQ(text.find("0.10000000149011612"), std::string::npos) << "floats written long";
  // The plane's point is the centroid's projection; the cylinder's axis point the foot of
  // the centroid on the axis.
  const nlohmann::json& plane = j["segments"][0]["params"];
  const Eigen::Vector3d point(plane["point"][0], plane["point"][1], plane["point"][2]);
  EXPECT_NEAR(std::get<hps::Plane>(*doc.segments[0].primitive).signedDistance(point), 0, 1e-12);
  EXPECT_NEAR((point - doc.segments[0].centroid).cross(kAxis).norm(), 0, 1e-12);
  const auto& cylinder = std::get<hps::Cylinder>(*doc.segments[2].primitive);
  EXPECT_NEAR((doc.segments[2].centroid - cylinder.axis_point).dot(kAxis), 0, 1e-12);
  EXPECT_NEAR(
      hps::distance(cylinder, doc.segments[2].centroid),
      hps::distance(std::get<hps::Cylinder>(examplePrimitives()[2]), doc.segments[2].centroid),
      1e-12)
      << "moving the axis point must not move the cylinder";
  // Parameters and timings.
  EXPECT_EQ(j["parameters"].size(), hps::parameterNames().size());
  EXPECT_EQ(j["parameters"]["k_normals"], 40);
  EXPECT_EQ(j["parameters"]["cut"], "skip_violating_merges");
  EXPECT_EQ(j["parameters"]["primitives"].size(), 5u);
  EXPECT_DOUBLE_EQ(j["timings"]["total"].get<double>(), doc.timings.total());
  EXPECT_EQ(j["timings"].size(), hps::namedStageTimes(doc.timings).size() + 1); // + total
  EXPECT_TRUE(j["timings"].contains("primitive_normals"));
}

TEST(SegmentJson, DamagedDocuments)
{
  using J = nlohmann::ordered_json;
  expectReadError([](J& j) { j["format"] = "hps_ground_truth"; },
                  "format is 'hps_ground_truth'");
  expectReadError([](J& j) { j["version"] = 2; }, "version 2 is not supported");
  expectReadError([](J& j) { j.erase("segments"); }, "missing 'segments'");
  expectReadError([](J& j) { j["segments"] = 3; }, "'segments' is not an array");
  expectReadError([](J& j) { j["segments"][1]["params"].erase("radius"); },
                  "segment 1: missing 'radius'");
  expectReadError([](J& j) { j["segments"][2]["params"]["radius"] = -1; },
                  "segment 2: 'radius' must be > 0");
  expectReadError([](J& j) { j["segments"][3]["params"]["half_angle"] = 2; }, "below pi/2");
  expectReadError(
      [](J& j) {
        j["segments"][0]["params"]["normal"] = { 0, 0, 0 };
      },
      "'normal' is not a direction");
  expectReadError(
      [](J& j) {
        j["segments"][0]["centroid"] = { 1, 2 };
      },
      "'centroid' is not an array of 3 numbers");
  expectReadError([](J& j) { j["segments"][0]["type"] = "cube"; }, "unknown type 'cube'");
  expectReadError([](J& j) { j["segments"][4]["coefficients"].erase(0); }, "bad coefficients");
  expectReadError(
      [](J& j) {
        j["segments"][5]["params"] = { { "radius", 1 } };
      },
      "'type' is null but");
  expectReadError([](J& j) { j["segments"][0]["n_points"] = -4; },
                  "'n_points' is not a whole number");
  expectReadError([](J& j) { j["parameters"]["k_graf"] = 3; },
                  "parameters: unknown parameter 'k_graf'");
  expectReadError([](J& j) { j["timings"].erase("cut"); }, "timings: missing 'cut'");
  expectReadError([](J& j) { j["input"].erase("path"); }, "input: missing 'path'");
  try {
    hps::segmentsFromJson("{\"format\": ", "cut.json");
    ADD_FAILURE() << "accepted truncated JSON";
  } catch (const FileError& e) {
    EXPECT_NE(e.problem().find("not valid JSON"), std::string::npos);
  }
  TempDir dir;
  EXPECT_THROW(hps::readSegmentsJson(dir.file("none.json")), FileError);
  EXPECT_THROW(hps::writeSegmentsJson(dir.file("no/dir/s.json"), exampleDocument()), FileError);
}

// ---- the tree ---------------------------------------------------------------------------

/// A tree over 4 points: ((0 1) (2 3)), with primitives on the inner nodes.
hps::ClusterTree
smallTree()
{
  std::vector<hps::MergeRecord> merges(3);
  merges[0] = { 0, 1, 0.0, 2.0, false, {} };
  merges[1] = { 3, 2, 0.5, 2.0, false, {} };
  merges[2] = { 4, 5, 2.0, 4.0, true, {} };
  merges[1].fit.status = hps::FitStatus::Ok;
  merges[1].fit.primitive = hps::Sphere{ Eigen::Vector3d(0.1, 0.2, 0.3), 0.25 };
  merges[2].fit.status = hps::FitStatus::Ok;
  merges[2].fit.primitive = hps::Plane{ kAxis, 0.125 };
  return hps::ClusterTree(4, merges, {}, 1.0);
}

TEST(SegmentJsonTree, HandMadeTree)
{
  const hps::ClusterTree tree = smallTree();
  hps::NormalisedFrame frame;
  frame.center = Eigen::Vector3d(10, 20, 30);
  frame.scale = 4;
  const std::vector<int> indices = { 5, 7, 8, 12 };
  const std::string text = hps::treeToJson(tree, frame, indices);
  const hps::TreeDocument doc = hps::treeFromJson(text, "t.json");
  EXPECT_EQ(doc.point_count, 4u);
  EXPECT_EQ(doc.root(), 6u);
  EXPECT_EQ(doc.bbox_diagonal, 4);
  EXPECT_EQ(doc.point_indices, indices);
  ASSERT_EQ(doc.nodes.size(), 3u);
  for (hps::NodeId id = 4; id < 7; ++id) {
    const hps::TreeNodeRecord& node = doc.node(id);
    EXPECT_EQ(node.id, id);
    EXPECT_EQ(node.children, tree.children(id));
    EXPECT_EQ(node.parent, tree.parent(id));
    EXPECT_EQ(node.size, tree.size(id));
    EXPECT_EQ(node.cost, tree.mergeCost(id));
    EXPECT_EQ(node.rms, tree.relativeRms(id));
    EXPECT_EQ(node.bridge, tree.isBridge(id));
    ASSERT_EQ(node.primitive.has_value(), tree.hasPrimitive(id));
    if (node.primitive)
      expectSamePrimitive(*node.primitive, frame.toInput(tree.primitive(id)), 1e-6);
  }
  EXPECT_EQ(doc.pointsOf(5), (std::vector<int>{ 8, 12 }));
  EXPECT_EQ(doc.pointsOf(6), indices);
  EXPECT_EQ(doc.pointsOf(1), std::vector<int>{ 7 });
  EXPECT_TRUE(doc.pointsOf(99).empty());
  EXPECT_THROW(doc.node(2), std::out_of_range);
  EXPECT_THROW(doc.node(7), std::out_of_range);
  // The layout: leaves omitted, the root's parent null, bridges marked only where true.
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j["format"], "hps_cluster_tree");
  EXPECT_EQ(j["nodes"].size(), 3u);
  EXPECT_TRUE(j["nodes"][2]["parent"].is_null());
  EXPECT_EQ(j["nodes"][2]["bridge"], true);
  EXPECT_FALSE(j["nodes"][0].contains("bridge"));
  EXPECT_FALSE(j["nodes"][0].contains("type"));
  EXPECT_EQ(j["nodes"][1]["type"], "sphere");
  // The identity mapping when no indices are given; a wrong count is misuse.
  EXPECT_EQ(hps::treeFromJson(hps::treeToJson(tree, frame), "t").point_indices,
            (std::vector<int>{ 0, 1, 2, 3 }));
  EXPECT_THROW(hps::treeToJson(tree, frame, { 1, 2 }), std::invalid_argument);
}

TEST(SegmentJsonTree, EmptyAndSinglePointTrees)
{
  const hps::NormalisedFrame frame;
  const hps::TreeDocument empty =
      hps::treeFromJson(hps::treeToJson(hps::ClusterTree(), frame), "e");
  EXPECT_EQ(empty.point_count, 0u);
  EXPECT_TRUE(empty.nodes.empty());
  const hps::ClusterTree one(1, {}, {}, 1.0);
  const hps::TreeDocument single = hps::treeFromJson(hps::treeToJson(one, frame), "s");
  EXPECT_EQ(single.point_count, 1u);
  EXPECT_EQ(single.root(), 0u);
  EXPECT_EQ(single.pointsOf(0), std::vector<int>{ 0 });
}

TEST(SegmentJsonTree, DamagedTrees)
{
  const std::string text = hps::treeToJson(smallTree(), hps::NormalisedFrame());
  auto expectError = [&](const std::function<void(nlohmann::json&)>& mutate,
                         const std::string& problem) {
    nlohmann::json j = nlohmann::json::parse(text);
    mutate(j);
    try {
      hps::treeFromJson(j.dump(), "tree.json");
      ADD_FAILURE() << "accepted a damaged tree (expected '" << problem << "')";
    } catch (const FileError& e) {
      EXPECT_EQ(e.file(), "tree.json");
      EXPECT_NE(e.problem().find(problem), std::string::npos) << e.what();
    }
  };
  using J = nlohmann::json;
  expectError([](J& j) { j["format"] = "hps_segments"; }, "format is 'hps_segments'");
  expectError([](J& j) { j["nodes"].erase(0); }, "'nodes' has 2 entries");
  expectError([](J& j) { j["point_indices"].erase(0); }, "'point_indices' has 3 entries");
  expectError([](J& j) { j["root"] = 5; }, "'root' is not the last node");
  expectError([](J& j) { j["nodes"][1]["id"] = 9; }, "nodes must be in merge order");
  expectError([](J& j) { j["nodes"][1]["children"] = { 2, 5 }; }, "is not an earlier node");
  expectError([](J& j) { j["nodes"][1]["children"] = { 1, 2 }; }, "already belongs to node 4");
  expectError([](J& j) { j["nodes"][1]["children"] = { 2 }; }, "must hold 2 ids");
  expectError([](J& j) { j["nodes"][0]["parent"] = 5; }, "'parent' disagrees");
  expectError([](J& j) { j["nodes"][2]["size"] = 3; }, "its children hold 4 points");
  expectError([](J& j) { j["nodes"][1]["coefficients"] = { 1, 2 }; }, "bad coefficients");
  expectError([](J& j) { j["nodes"][1].erase("coefficients"); }, "missing 'coefficients'");
  expectError([](J& j) { j["nodes"][0]["bridge"] = 1; }, "'bridge' is not true or false");
  expectError([](J& j) { j["nodes"][0].erase("cost"); }, "node 4: missing 'cost'");
  TempDir dir;
  EXPECT_THROW(hps::readTreeJson(dir.file("missing.json")), FileError);
}

TEST(SegmentJsonTree, PipelineTreeRoundTrip)
{
  hps::generator::GeneratorOptions options;
  options.points = 600;
  options.seed = 3;
  const hps::generator::GeneratedModel model = hps::generator::generateModel("box", options);
  const hps::PipelineResult result =
      hps::runSegmentationPipeline(model.points.positions, hps::SegmentationParameters());
  const hps::ClusterTree& tree = result.tree;
  std::vector<int> indices(tree.pointCount());
  std::iota(indices.begin(), indices.end(), 100); // an offset map, as for skipped points
  TempDir dir;
  hps::writeTreeJson(dir.file("tree.json"), tree, result.geometry.frame, indices);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{ "tree.json" });
  const hps::TreeDocument doc = hps::readTreeJson(dir.file("tree.json"));
  ASSERT_EQ(doc.point_count, tree.pointCount());
  EXPECT_EQ(doc.root(), tree.root());
  EXPECT_EQ(doc.bbox_diagonal, result.geometry.frame.scale);
  std::size_t with_primitive = 0;
  for (std::size_t m = 0; m + 1 < tree.pointCount(); ++m) {
    const hps::NodeId id = tree.nodeOfMerge(m);
    const hps::TreeNodeRecord& node = doc.node(id);
    EXPECT_EQ(node.children, tree.children(id));
    EXPECT_EQ(node.parent, tree.parent(id));
    EXPECT_EQ(node.size, tree.size(id));
    EXPECT_EQ(node.cost, tree.mergeCost(id));
    EXPECT_EQ(node.rms, tree.relativeRms(id));
    ASSERT_EQ(node.primitive.has_value(), tree.hasPrimitive(id)) << id;
    if (node.primitive) {
      ++with_primitive;
      // Float coefficients in input units (PCL's ModelCoefficients): the same floats come
      // back, up to the renormalisation of axes.
      const Primitive input = result.geometry.frame.toInput(tree.primitive(id));
      ASSERT_EQ(hps::typeOf(*node.primitive), hps::typeOf(input));
      const auto written = hps::toModelCoefficients(input).values;
      const auto read = hps::toModelCoefficients(*node.primitive).values;
      ASSERT_EQ(written.size(), read.size());
      for (std::size_t c = 0; c < written.size(); ++c)
        EXPECT_NEAR(read[c], written[c], 1e-6 * (1 + std::abs(written[c])))
            << "node " << id << " coefficient " << c;
    }
  }
  EXPECT_GT(with_primitive, tree.pointCount() / 2);
  // A node's points: the tree's, through the index map.
  for (const hps::NodeId id : { tree.root(), tree.nodeOfMerge(tree.pointCount() / 2) }) {
    std::vector<int> expected;
    for (const hps::PointIndex p : tree.points(id))
      expected.push_back(indices[p]);
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(doc.pointsOf(id), expected);
  }
}

} // namespace
