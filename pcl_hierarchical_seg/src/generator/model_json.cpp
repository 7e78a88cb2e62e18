#include <pcl_hierarchical_seg/generator/model_json.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <stdexcept>

namespace hps::generator {

namespace {
using Json = nlohmann::ordered_json;

constexpr const char* kFormat = "hps_ground_truth";
constexpr int kVersion = 1;

Json
vec(const Eigen::Vector3d& v)
{
  return Json::array({ v.x(), v.y(), v.z() });
}

Json
parametersOf(const Primitive& primitive)
{
  struct Writer
  {
    Json
    operator()(const Plane& s) const
    {
      return Json{ { "normal", vec(s.normal) },
                   { "d", s.d },
                   { "point", vec(-s.d * s.normal) } };
    }
    Json
    operator()(const Sphere& s) const
    {
      return Json{ { "center", vec(s.center) }, { "radius", s.radius } };
    }
    Json
    operator()(const Cylinder& s) const
    {
      return Json{ { "axis_point", vec(s.axis_point) },
                   { "axis_dir", vec(s.axis_dir) },
                   { "radius", s.radius } };
    }
    Json
    operator()(const Cone& s) const
    {
      return Json{ { "apex", vec(s.apex) },
                   { "axis_dir", vec(s.axis_dir) },
                   { "half_angle", s.half_angle } };
    }
    Json
    operator()(const Torus& s) const
    {
      return Json{ { "center", vec(s.center) },
                   { "axis_dir", vec(s.axis_dir) },
                   { "major_radius", s.major_radius },
                   { "minor_radius", s.minor_radius } };
    }
  };
  return std::visit(Writer{}, primitive);
}

/// Reading: every accessor says which field of which object failed.
struct Reader
{
  const Json& object;
  std::string where;

  const Json&
  at(const char* key) const
  {
    if (!object.is_object() || !object.contains(key))
      throw std::invalid_argument(where + ": missing '" + key + "'");
    return object.at(key);
  }
  /// The value at `key` when `ok(value)` holds, else an error saying it must be `what`.
  template <typename T, typename Check>
  T
  typed(const char* key, Check ok, const char* what) const
  {
    const Json& j = at(key);
    if (!ok(j))
      throw std::invalid_argument(where + ": '" + key + "' must be " + what);
    return j.get<T>();
  }
  double
  number(const char* key) const
  {
    return typed<double>(
        key, [](const Json& j) { return j.is_number() && std::isfinite(j.get<double>()); },
        "a finite number");
  }
  std::uint64_t
  count(const char* key) const
  {
    return typed<std::uint64_t>(
        key, [](const Json& j) { return j.is_number_unsigned(); }, "a non-negative integer");
  }
  std::string
  text(const char* key) const
  {
    return typed<std::string>(
        key, [](const Json& j) { return j.is_string(); }, "a string");
  }
  bool
  flag(const char* key) const
  {
    return typed<bool>(
        key, [](const Json& j) { return j.is_boolean(); }, "true or false");
  }
  Eigen::Vector3d
  vector3(const char* key) const
  {
    const Json& j = at(key);
    if (!j.is_array() || j.size() != 3)
      throw std::invalid_argument(where + ": '" + key + "' must be an array of 3 numbers");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) {
      if (!j[i].is_number())
        throw std::invalid_argument(where + ": '" + key + "' must be an array of 3 numbers");
      v(i) = j[i].get<double>();
    }
    return v;
  }
  Reader
  child(const char* key) const
  {
    return Reader{ at(key), where + "." + key };
  }
};

Primitive
primitiveFrom(PrimitiveType type, const Reader& r)
{
  // Braced lists evaluate left to right, so a missing field is reported in reading order.
  switch (type) {
  case PrimitiveType::Plane:
    return Plane{ r.vector3("normal"), r.number("d") };
  case PrimitiveType::Sphere:
    return Sphere{ r.vector3("center"), r.number("radius") };
  case PrimitiveType::Cylinder:
    return Cylinder{ r.vector3("axis_point"), r.vector3("axis_dir"), r.number("radius") };
  case PrimitiveType::Cone:
    return Cone{ r.vector3("apex"), r.vector3("axis_dir"), r.number("half_angle") };
  case PrimitiveType::Torus:
    return Torus{ r.vector3("center"), r.vector3("axis_dir"), r.number("major_radius"),
                  r.number("minor_radius") };
  }
  throw std::invalid_argument(r.where + ": unknown primitive type");
}
} // namespace

std::vector<double>
pclCoefficients(const Primitive& primitive)
{
  struct Layout
  {
    std::vector<double>
    operator()(const Plane& s) const
    {
      return { s.normal.x(), s.normal.y(), s.normal.z(), s.d };
    }
    std::vector<double>
    operator()(const Sphere& s) const
    {
      return { s.center.x(), s.center.y(), s.center.z(), s.radius };
    }
    std::vector<double>
    operator()(const Cylinder& s) const
    {
      return { s.axis_point.x(), s.axis_point.y(), s.axis_point.z(), s.axis_dir.x(),
               s.axis_dir.y(),   s.axis_dir.z(),   s.radius };
    }
    std::vector<double>
    operator()(const Cone& s) const
    {
      return { s.apex.x(),     s.apex.y(),     s.apex.z(),  s.axis_dir.x(),
               s.axis_dir.y(), s.axis_dir.z(), s.half_angle };
    }
    std::vector<double>
    operator()(const Torus& s) const
    {
      return { s.major_radius, s.minor_radius, s.center.x(),   s.center.y(),
               s.center.z(),   s.axis_dir.x(), s.axis_dir.y(), s.axis_dir.z() };
    }
  };
  return std::visit(Layout{}, primitive);
}

std::string
patchesToJson(const GeneratedModel& model, int indent)
{
  Json patches = Json::array();
  for (const Patch& p : model.patches) {
    patches.push_back(Json{ { "label", p.label },
                            { "role", p.role },
                            { "type", toString(p.type) },
                            { "type_code", static_cast<int>(p.type) },
                            { "n_points", p.n_points },
                            { "area", p.area },
                            { "orientation", p.orientation },
                            { "parameters", parametersOf(p.primitive) },
                            { "coefficients", pclCoefficients(p.primitive) } });
  }
  const GeneratorOptions& o = model.options;
  const Json doc{ { "format", kFormat },
                  { "version", kVersion },
                  { "model", model.name },
                  { "description", model.description },
                  { "units", "mm" },
                  { "closed", model.closed },
                  { "options", Json{ { "points", o.points },
                                     { "noise", o.noise },
                                     { "outliers", o.outliers },
                                     { "uneven_density", o.uneven_density },
                                     { "seed", o.seed } } },
                  { "bbox_diagonal", model.bbox_diagonal },
                  { "n_points", model.labels.size() },
                  { "n_surface_points", model.labels.size() - model.n_outliers },
                  { "n_outliers", model.n_outliers },
                  { "outlier_label", kOutlierLabel },
                  { "outlier_type", kOutlierType },
                  { "patches", patches } };
  return doc.dump(indent) + "\n";
}

GeneratedModel
patchesFromJson(const std::string& text)
{
  Json doc;
  try {
    doc = Json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::invalid_argument(std::string("ground-truth JSON does not parse: ") + e.what());
  }
  const Reader top{ doc, "ground-truth JSON" };
  if (top.text("format") != kFormat)
    throw std::invalid_argument("ground-truth JSON: 'format' is not '" + std::string(kFormat) +
                                "'");
  if (top.count("version") != kVersion)
    throw std::invalid_argument("ground-truth JSON: unsupported version");
  GeneratedModel model;
  model.name = top.text("model");
  model.description = top.text("description");
  model.closed = top.flag("closed");
  const Reader options = top.child("options");
  model.options.points = options.count("points");
  model.options.noise = options.number("noise");
  model.options.outliers = options.number("outliers");
  model.options.uneven_density = options.number("uneven_density");
  model.options.seed = options.count("seed");
  model.bbox_diagonal = top.number("bbox_diagonal");
  model.n_outliers = top.count("n_outliers");
  const Json& patches = top.at("patches");
  if (!patches.is_array())
    throw std::invalid_argument("ground-truth JSON: 'patches' must be an array");
  for (std::size_t i = 0; i < patches.size(); ++i) {
    const Reader r{ patches[i], "ground-truth JSON: patches[" + std::to_string(i) + "]" };
    Patch p;
    p.label = static_cast<std::uint32_t>(r.count("label"));
    if (p.label != i)
      throw std::invalid_argument(r.where + ": labels must be 0, 1, 2, ... in order");
    p.role = r.text("role");
    const auto type = primitiveTypeFromString(r.text("type"));
    if (!type)
      throw std::invalid_argument(r.where + ": unknown type '" + r.text("type") + "'");
    p.type = *type;
    p.n_points = r.count("n_points");
    p.area = r.number("area");
    p.orientation = static_cast<int>(r.number("orientation"));
    if (p.orientation != 1 && p.orientation != -1)
      throw std::invalid_argument(r.where + ": 'orientation' must be 1 or -1");
    p.primitive = primitiveFrom(p.type, r.child("parameters"));
    model.patches.push_back(std::move(p));
  }
  return model;
}

} // namespace hps::generator
