#include <pcl_hierarchical_seg/io/config.h>
#include <pcl_hierarchical_seg/io/segment_json.h>
#include <pcl_hierarchical_seg/primitive_coefficients.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace hps {

namespace {

using Json = nlohmann::ordered_json;

constexpr const char* kSegmentsFormat = "hps_segments";
constexpr const char* kTreeFormat = "hps_cluster_tree";

// ---- writing -----------------------------------------------------------------------------

Json
vec3(const Eigen::Vector3d& v)
{
  return Json::array({ v.x(), v.y(), v.z() });
}

/// The double whose shortest decimal form is the float's shortest decimal form: 0.1f is
/// written as 0.1, not as 0.10000000149011612, and reads back to the same float.
double
shortFloat(float value)
{
  if (!std::isfinite(value))
    return static_cast<double>(value);
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, value).ptr;
  double d = 0;
  std::from_chars(text, end, d);
  return d;
}

Json
coefficientsOf(const Primitive& primitive)
{
  Json list = Json::array();
  for (const float v : toModelCoefficients(primitive).values)
    list.push_back(shortFloat(v));
  return list;
}

Json
paramsOf(const Primitive& primitive, const Eigen::Vector3d& centroid)
{
  Json p = Json::object();
  if (const auto* plane = std::get_if<Plane>(&primitive)) {
    p["normal"] = vec3(plane->normal);
    p["d"] = plane->d;
    p["point"] = vec3(plane->project(centroid));
  } else if (const auto* sphere = std::get_if<Sphere>(&primitive)) {
    p["center"] = vec3(sphere->center);
    p["radius"] = sphere->radius;
  } else if (const auto* cylinder = std::get_if<Cylinder>(&primitive)) {
    p["axis_point"] = vec3(cylinder->axis_point);
    p["axis_dir"] = vec3(cylinder->axis_dir);
    p["radius"] = cylinder->radius;
  } else if (const auto* cone = std::get_if<Cone>(&primitive)) {
    p["apex"] = vec3(cone->apex);
    p["axis_dir"] = vec3(cone->axis_dir);
    p["half_angle"] = cone->half_angle;
  } else if (const auto* torus = std::get_if<Torus>(&primitive)) {
    p["center"] = vec3(torus->center);
    p["axis_dir"] = vec3(torus->axis_dir);
    p["major_radius"] = torus->major_radius;
    p["minor_radius"] = torus->minor_radius;
  }
  return p;
}

/// The stages of StageTimings by name, in pipeline order.
struct Stage
{
  const char* name;
  double StageTimings::*member;
};
const Stage kStages[] = {
  { "knn", &StageTimings::knn },
  { "normals", &StageTimings::normals },
  { "orientation", &StageTimings::orientation },
  { "curvatures", &StageTimings::curvatures },
  { "weights", &StageTimings::weights },
  { "primitive_normals", &StageTimings::primitive_normals },
  { "clustering", &StageTimings::clustering },
  { "cut", &StageTimings::cut },
  { "refinement", &StageTimings::refinement },
  { "fitting", &StageTimings::fitting },
};

// ---- reading -----------------------------------------------------------------------------

/// Typed access to a parsed document, with errors that say where ("segment 3: 'params'
/// lacks 'radius'").
class Reader
{
public:
  explicit Reader(std::string source) : source_(std::move(source))
  {}

  [[noreturn]] void
  fail(const std::string& where, const std::string& problem) const
  {
    throw FileError(source_, (where.empty() ? "" : where + ": ") + problem);
  }

  Json
  parse(const std::string& text) const
  {
    try {
      return Json::parse(text);
    } catch (const nlohmann::json::exception& e) {
      fail("", std::string("not valid JSON (") + e.what() + ")");
    }
  }

  const Json&
  member(const Json& object, const char* key, const std::string& where) const
  {
    if (!object.is_object())
      fail(where, "not a JSON object");
    const auto it = object.find(key);
    if (it == object.end())
      fail(where, std::string("missing '") + key + "'");
    return *it;
  }

  const Json&
  object(const Json& parent, const char* key, const std::string& where) const
  {
    const Json& j = member(parent, key, where);
    if (!j.is_object())
      fail(where, std::string("'") + key + "' is not an object");
    return j;
  }

  const Json&
  array(const Json& parent, const char* key, const std::string& where) const
  {
    const Json& j = member(parent, key, where);
    if (!j.is_array())
      fail(where, std::string("'") + key + "' is not an array");
    return j;
  }

  double
  number(const Json& parent, const char* key, const std::string& where) const
  {
    const Json& j = member(parent, key, where);
    if (!j.is_number())
      fail(where, std::string("'") + key + "' is not a number");
    return j.get<double>();
  }

  std::uint64_t
  count(const Json& parent, const char* key, const std::string& where) const
  {
    const Json& j = member(parent, key, where);
    if (!j.is_number_unsigned() && !(j.is_number_integer() && j.get<std::int64_t>() >= 0))
      fail(where, std::string("'") + key + "' is not a whole number >= 0");
    return j.get<std::uint64_t>();
  }

  std::string
  string(const Json& parent, const char* key, const std::string& where) const
  {
    const Json& j = member(parent, key, where);
    if (!j.is_string())
      fail(where, std::string("'") + key + "' is not a string");
    return j.get<std::string>();
  }

  Eigen::Vector3d
  point(const Json& parent, const char* key, const std::string& where) const
  {
    const Json& j = member(parent, key, where);
    if (!j.is_array() || j.size() != 3 ||
        !std::all_of(j.begin(), j.end(), [](const Json& v) { return v.is_number(); }))
      fail(where, std::string("'") + key + "' is not an array of 3 numbers");
    return Eigen::Vector3d(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
  }

  /// Parses a document and checks its format and version members; `version` is set to the
  /// document's.
  Json
  document(const std::string& text, const char* format, int max_version, int& version) const
  {
    Json doc = parse(text);
    if (!doc.is_object())
      fail("", "not a JSON object");
    const std::string found = string(doc, "format", "");
    if (found != format)
      fail("", "format is '" + found + "', not '" + format + "'");
    const std::uint64_t v = count(doc, "version", "");
    if (v < 1 || v > static_cast<std::uint64_t>(max_version))
      fail("", "version " + std::to_string(v) + " is not supported (this reader knows up to " +
                   std::to_string(max_version) + ")");
    version = static_cast<int>(v);
    return doc;
  }

  const std::string&
  source() const
  {
    return source_;
  }

private:
  std::string source_;
};

PrimitiveType
typeNamed(const Reader& r, const std::string& name, const std::string& where)
{
  const std::optional<PrimitiveType> type = primitiveTypeFromString(name);
  if (!type)
    r.fail(where, "unknown type '" + name + "'");
  return *type;
}

Eigen::Vector3d
direction(const Reader& r, const Json& params, const char* key, const std::string& where)
{
  const Eigen::Vector3d d = r.point(params, key, where);
  if (!(d.norm() > 0) || !d.allFinite())
    r.fail(where, std::string("'") + key + "' is not a direction");
  return d.normalized();
}

double
positive(const Reader& r, const Json& params, const char* key, const std::string& where)
{
  const double v = r.number(params, key, where);
  if (!(v > 0) || !std::isfinite(v))
    r.fail(where, std::string("'") + key + "' must be > 0");
  return v;
}

Primitive
primitiveFromParams(const Reader& r, PrimitiveType type, const Json& params,
                    const std::string& where)
{
  switch (type) {
  case PrimitiveType::Plane:
    return Plane{ direction(r, params, "normal", where), r.number(params, "d", where) };
  case PrimitiveType::Sphere:
    return Sphere{ r.point(params, "center", where), positive(r, params, "radius", where) };
  case PrimitiveType::Cylinder:
    return Cylinder{ r.point(params, "axis_point", where),
                     direction(r, params, "axis_dir", where),
                     positive(r, params, "radius", where) };
  case PrimitiveType::Cone: {
    const double angle = positive(r, params, "half_angle", where);
    if (!(angle < 1.5707963267948966))
      r.fail(where, "'half_angle' must be below pi/2");
    return Cone{ r.point(params, "apex", where), direction(r, params, "axis_dir", where),
                 angle };
  }
  case PrimitiveType::Torus:
    return Torus{ r.point(params, "center", where), direction(r, params, "axis_dir", where),
                  positive(r, params, "major_radius", where),
                  positive(r, params, "minor_radius", where) };
  }
  r.fail(where, "unknown type");
}

/// A type name and a coefficient array as written for a primitive: checked with
/// fromModelCoefficients.
Primitive
primitiveFromCoefficients(const Reader& r, PrimitiveType type, const Json& list,
                          const std::string& where)
{
  pcl::ModelCoefficients coefficients;
  for (const Json& v : list) {
    if (!v.is_number())
      r.fail(where, "'coefficients' holds a value that is not a number");
    coefficients.values.push_back(v.get<float>());
  }
  std::string error;
  const std::optional<Primitive> p = fromModelCoefficients(type, coefficients, &error);
  if (!p)
    r.fail(where, "bad coefficients: " + error);
  return *p;
}

// ---- the tree ----------------------------------------------------------------------------

/// Shortest round-trip text of a number; null for a value JSON cannot hold.
void
writeNumber(std::ostream& out, double value)
{
  if (!std::isfinite(value)) {
    out << "null";
    return;
  }
  char text[32];
  out.write(text, std::to_chars(text, text + sizeof text, value).ptr - text);
}

void
requireIndexCount(const ClusterTree& tree, const std::vector<int>& point_indices)
{
  if (!point_indices.empty() && point_indices.size() != tree.pointCount())
    throw std::invalid_argument("tree JSON: " + std::to_string(point_indices.size()) +
                                " point indices for a tree of " +
                                std::to_string(tree.pointCount()) + " points");
}

void
writeTree(std::ostream& out, const ClusterTree& tree, const NormalisedFrame& frame,
          const std::vector<int>& point_indices)
{
  const std::size_t n = tree.pointCount();
  out << "{\n  \"format\": \"" << kTreeFormat << "\",\n  \"version\": " << kTreeFormatVersion
      << ",\n  \"points\": " << n << ",\n  \"root\": ";
  if (tree.empty())
    out << "null";
  else
    out << tree.root();
  out << ",\n  \"bbox_diagonal\": ";
  writeNumber(out, frame.scale);
  out << ",\n  \"point_indices\": [";
  for (std::size_t p = 0; p < n; ++p) {
    out << (p ? (p % 20 ? "," : ",\n    ") : "\n    ");
    out << (point_indices.empty() ? static_cast<long long>(p) : point_indices[p]);
  }
  out << (n ? "\n  ],\n  \"nodes\": [" : "],\n  \"nodes\": [");
  for (std::size_t m = 0; m + 1 < n; ++m) {
    const NodeId id = tree.nodeOfMerge(m);
    const auto children = tree.children(id);
    out << (m ? ",\n    " : "\n    ") << "{\"id\": " << id << ", \"children\": [" << children[0]
        << ", " << children[1] << "], \"parent\": ";
    if (tree.parent(id) == kNoNode)
      out << "null";
    else
      out << tree.parent(id);
    out << ", \"size\": " << tree.size(id) << ", \"cost\": ";
    writeNumber(out, tree.mergeCost(id));
    out << ", \"rms\": ";
    writeNumber(out, tree.relativeRms(id));
    if (tree.isBridge(id))
      out << ", \"bridge\": true";
    if (tree.hasPrimitive(id)) {
      const Primitive p = frame.toInput(tree.primitive(id));
      out << ", \"type\": \"" << toString(typeOf(p)) << "\", \"coefficients\": [";
      const std::vector<float> values = toModelCoefficients(p).values;
      for (std::size_t i = 0; i < values.size(); ++i) {
        if (i)
          out << ", ";
        writeNumber(out, shortFloat(values[i]));
      }
      out << "]";
    }
    out << "}";
  }
  out << (n > 1 ? "\n  ]\n}\n" : "]\n}\n");
}

NodeId
nodeId(const Reader& r, const Json& j, const std::string& where, const char* what)
{
  if (!j.is_number_unsigned() && !(j.is_number_integer() && j.get<std::int64_t>() >= 0))
    r.fail(where, std::string(what) + " is not a node id");
  const std::uint64_t v = j.get<std::uint64_t>();
  if (v >= kNoNode)
    r.fail(where, std::string(what) + " is not a node id");
  return static_cast<NodeId>(v);
}

} // namespace

std::vector<std::pair<std::string, double>>
namedStageTimes(const StageTimings& timings)
{
  std::vector<std::pair<std::string, double>> times;
  for (const Stage& stage : kStages)
    times.emplace_back(stage.name, timings.*stage.member);
  return times;
}

SegmentRecord
makeSegmentRecord(std::uint32_t id, std::size_t n_points, double rms,
                  const Eigen::Vector3d& centroid, std::optional<Primitive> primitive)
{
  if (primitive)
    if (auto* cylinder = std::get_if<Cylinder>(&*primitive)) {
      const Eigen::Vector3d a = cylinder->axis_dir;
      cylinder->axis_point += a * a.dot(centroid - cylinder->axis_point);
    }
  return SegmentRecord{ id, n_points, rms, centroid, std::move(primitive) };
}

std::string
segmentsToJson(const SegmentsDocument& document, int indent)
{
  Json doc = Json::object();
  doc["format"] = kSegmentsFormat;
  doc["version"] = document.version;
  doc["input"] = { { "path", document.input.path },
                   { "points", document.input.points },
                   { "valid_points", document.input.valid_points },
                   { "normals", document.input.normals },
                   { "bbox_diagonal", document.input.bbox_diagonal },
                   { "noise_level", document.input.noise_level },
                   { "point_spacing", document.input.point_spacing } };
  Json segments = Json::array();
  for (const SegmentRecord& s : document.segments) {
    Json j = Json::object();
    j["id"] = s.id;
    j["type"] = s.primitive ? Json(toString(typeOf(*s.primitive))) : Json(nullptr);
    j["n_points"] = s.n_points;
    j["rms"] = s.rms;
    j["centroid"] = vec3(s.centroid);
    j["params"] = s.primitive ? paramsOf(*s.primitive, s.centroid) : Json::object();
    j["coefficients"] = s.primitive ? coefficientsOf(*s.primitive) : Json::array();
    segments.push_back(std::move(j));
  }
  doc["segments"] = std::move(segments);
  doc["parameters"] = Json::parse(parametersToJson(document.parameters));
  Json timings = Json::object();
  for (const auto& [name, seconds] : namedStageTimes(document.timings))
    timings[name] = seconds;
  timings["total"] = document.timings.total();
  doc["timings"] = std::move(timings);
  return doc.dump(indent) + "\n";
}

SegmentsDocument
segmentsFromJson(const std::string& json, const std::string& source)
{
  const Reader r(source);
  SegmentsDocument out;
  const Json doc = r.document(json, kSegmentsFormat, kSegmentsFormatVersion, out.version);

  const Json& input = r.object(doc, "input", "");
  out.input.path = r.string(input, "path", "input");
  out.input.points = r.count(input, "points", "input");
  out.input.valid_points = r.count(input, "valid_points", "input");
  out.input.normals = r.string(input, "normals", "input");
  out.input.bbox_diagonal = r.number(input, "bbox_diagonal", "input");
  // Recorded since 2026-12-22: files written before lack them.
  if (input.contains("noise_level"))
    out.input.noise_level = r.number(input, "noise_level", "input");
  if (input.contains("point_spacing"))
    out.input.point_spacing = r.number(input, "point_spacing", "input");

  const Json& segments = r.array(doc, "segments", "");
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const Json& s = segments[i];
    const std::string where = "segment " + std::to_string(i);
    SegmentRecord record;
    const std::uint64_t id = r.count(s, "id", where);
    if (id >= 0xFFFFFFFFu)
      r.fail(where, "'id' is too large");
    record.id = static_cast<std::uint32_t>(id);
    record.n_points = r.count(s, "n_points", where);
    record.rms = r.number(s, "rms", where);
    record.centroid = r.point(s, "centroid", where);
    const Json& type = r.member(s, "type", where);
    const Json& params = r.object(s, "params", where);
    const Json& coefficients = r.array(s, "coefficients", where);
    if (!type.is_null()) {
      if (!type.is_string())
        r.fail(where, "'type' is neither a name nor null");
      const PrimitiveType t = typeNamed(r, type.get<std::string>(), where);
      record.primitive = primitiveFromParams(r, t, params, where);
      primitiveFromCoefficients(r, t, coefficients, where);
    } else if (!params.empty() || !coefficients.empty()) {
      r.fail(where, "'type' is null but 'params' or 'coefficients' are not empty");
    }
    out.segments.push_back(std::move(record));
  }

  const Json& parameters = r.object(doc, "parameters", "");
  try {
    out.parameters = parametersFromJson(parameters.dump(), source);
  } catch (const FileError& e) {
    r.fail("parameters", e.problem());
  }
  const Json& timings = r.object(doc, "timings", "");
  for (const Stage& stage : kStages)
    out.timings.*stage.member = r.number(timings, stage.name, "timings");
  return out;
}

void
writeSegmentsJson(const std::string& path, const SegmentsDocument& document)
{
  writeTextFileAtomicallyOrThrow(path, segmentsToJson(document));
}

SegmentsDocument
readSegmentsJson(const std::string& path)
{
  return segmentsFromJson(readTextFileOrThrow(path), path);
}

const TreeNodeRecord&
TreeDocument::node(NodeId id) const
{
  if (id < point_count || id - point_count >= nodes.size())
    throw std::out_of_range("TreeDocument::node: " + std::to_string(id) +
                            " is not an inner node");
  return nodes[id - point_count];
}

std::vector<int>
TreeDocument::pointsOf(NodeId node) const
{
  std::vector<int> points;
  if (node >= point_count + nodes.size())
    return points;
  std::vector<NodeId> stack = { node };
  while (!stack.empty()) {
    const NodeId id = stack.back();
    stack.pop_back();
    if (isLeaf(id)) {
      points.push_back(point_indices.empty() ? static_cast<int>(id) : point_indices[id]);
      continue;
    }
    const TreeNodeRecord& record = nodes[id - point_count];
    stack.push_back(record.children[0]);
    stack.push_back(record.children[1]);
  }
  std::sort(points.begin(), points.end());
  return points;
}

std::string
treeToJson(const ClusterTree& tree, const NormalisedFrame& frame,
           const std::vector<int>& point_indices)
{
  requireIndexCount(tree, point_indices);
  std::ostringstream out;
  writeTree(out, tree, frame, point_indices);
  return out.str();
}

void
writeTreeJson(const std::string& path, const ClusterTree& tree, const NormalisedFrame& frame,
              const std::vector<int>& point_indices)
{
  requireIndexCount(tree, point_indices);
  writeFileAtomicallyOrThrow(path, [&](const std::string& temporary) {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out)
      throw std::runtime_error("cannot create the file");
    writeTree(out, tree, frame, point_indices);
    out.close();
    if (!out)
      throw std::runtime_error("writing failed (disk full?)");
  });
}

TreeDocument
treeFromJson(const std::string& json, const std::string& source)
{
  const Reader r(source);
  TreeDocument out;
  const Json doc = r.document(json, kTreeFormat, kTreeFormatVersion, out.version);
  const std::uint64_t n = r.count(doc, "points", "");
  if (n >= kNoNode / 2)
    r.fail("", "'points' is too large");
  out.point_count = n;
  out.bbox_diagonal = r.number(doc, "bbox_diagonal", "");
  const Json& root = r.member(doc, "root", "");
  if (n == 0 ? !root.is_null() : nodeId(r, root, "", "'root'") != 2 * n - 2)
    r.fail("", "'root' is not the last node (" + root.dump() + ")");

  const Json& indices = r.array(doc, "point_indices", "");
  if (indices.size() != n)
    r.fail("", "'point_indices' has " + std::to_string(indices.size()) + " entries for " +
                   std::to_string(n) + " points");
  out.point_indices.reserve(n);
  for (const Json& v : indices) {
    if (!v.is_number_integer() || v.get<std::int64_t>() < 0 ||
        v.get<std::int64_t>() > std::numeric_limits<int>::max())
      r.fail("point_indices", "an entry is not an index");
    out.point_indices.push_back(v.get<int>());
  }

  const Json& nodes = r.array(doc, "nodes", "");
  const std::size_t inner = n == 0 ? 0 : n - 1;
  if (nodes.size() != inner)
    r.fail("", "'nodes' has " + std::to_string(nodes.size()) + " entries; a tree of " +
                   std::to_string(n) + " points has " + std::to_string(inner) + " inner nodes");
  // Parent of every node as the children lists give it, to check each node has exactly one.
  std::vector<NodeId> parent_of(n + inner, kNoNode);
  out.nodes.reserve(inner);
  for (std::size_t m = 0; m < inner; ++m) {
    const Json& j = nodes[m];
    const NodeId expected = static_cast<NodeId>(n + m);
    const std::string where = "node " + std::to_string(expected);
    TreeNodeRecord record;
    record.id = nodeId(r, r.member(j, "id", where), where, "'id'");
    if (record.id != expected)
      r.fail(where, "'id' is " + std::to_string(record.id) + " (nodes must be in merge order)");
    const Json& children = r.array(j, "children", where);
    if (children.size() != 2)
      r.fail(where, "'children' must hold 2 ids");
    std::size_t size = 0;
    for (int c = 0; c < 2; ++c) {
      const NodeId child = nodeId(r, children[c], where, "a child");
      if (child >= record.id)
        r.fail(where, "child " + std::to_string(child) + " is not an earlier node");
      if (parent_of[child] != kNoNode)
        r.fail(where, "child " + std::to_string(child) + " already belongs to node " +
                          std::to_string(parent_of[child]));
      parent_of[child] = record.id;
      record.children[c] = child;
      size += child < n ? 1 : out.nodes[child - n].size;
    }
    const Json& parent = r.member(j, "parent", where);
    record.parent = parent.is_null() ? kNoNode : nodeId(r, parent, where, "'parent'");
    record.size = r.count(j, "size", where);
    if (record.size != size)
      r.fail(where, "'size' is " + std::to_string(record.size) + ", its children hold " +
                        std::to_string(size) + " points");
    record.cost = r.number(j, "cost", where);
    record.rms = r.number(j, "rms", where);
    if (const auto it = j.find("bridge"); it != j.end()) {
      if (!it->is_boolean())
        r.fail(where, "'bridge' is not true or false");
      record.bridge = it->get<bool>();
    }
    if (const auto it = j.find("type"); it != j.end()) {
      if (!it->is_string())
        r.fail(where, "'type' is not a name");
      record.primitive =
          primitiveFromCoefficients(r, typeNamed(r, it->get<std::string>(), where),
                                    r.array(j, "coefficients", where), where);
    }
    out.nodes.push_back(std::move(record));
  }
  for (const TreeNodeRecord& record : out.nodes)
    if (record.parent != parent_of[record.id])
      r.fail("node " + std::to_string(record.id), "'parent' disagrees with the children lists");
  return out;
}

TreeDocument
readTreeJson(const std::string& path)
{
  return treeFromJson(readTextFileOrThrow(path), path);
}

} // namespace hps
