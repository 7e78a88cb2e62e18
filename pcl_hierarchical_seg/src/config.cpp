#include <pcl_hierarchical_seg/io/config.h>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace hps {

namespace {

// ---- the table of fields -----------------------------------------------------------------

using P = SegmentationParameters;
/// A pointer to one field of SegmentationParameters, by the field's type.
using FieldPointer = std::variant<std::size_t P::*, int P::*, double P::*, bool P::*,
                                  CutMethod P::*, NormalWeighting P::*, PrimitiveMask P::*>;

struct Field
{
  const char* name;
  FieldPointer member;
  const char* description;
};

// In the order of SegmentationParameters (segmentation_pipeline.h), which documents each.
const Field kFields[] = {
  { "k_graph", &P::k_graph, "neighbours of the connectivity graph U" },
  { "k_normals", &P::k_normals, "neighbours for normals and curvatures (20 clean, 40 noisy)" },
  { "k_normals_wide", &P::k_normals_wide,
    "noisy clouds: neighbours of a wider normal where as planar (0: off)" },
  { "normal_spread_ratio", &P::normal_spread_ratio,
    "dense noisy clouds: one round of spread normals per this noise-to-spacing ratio (0: "
    "off)" },
  { "normal_weighting", &P::normal_weighting,
    "PCA weights: uniform | gaussian_per_point | gaussian_global" },
  { "splat_weights", &P::splat_weights, "weight points by splat area (uneven sampling)" },
  { "sharpen_normals", &P::sharpen_normals, "keep normals from blurring across sharp edges" },
  { "primitive_normal_passes", &P::primitive_normal_passes,
    "provisional segmentations whose primitives give the normals (0: off)" },
  { "provisional_points", &P::provisional_points,
    "larger clouds: the provisional segmentations on a subsample of this many (0: all)" },
  { "provisional_points_clean", &P::provisional_points_clean,
    "the same for a clean cloud, when smaller (0: provisional_points)" },
  { "primitives", &P::primitives,
    "types the clustering may use: plane sphere cylinder cone "
    "torus" },
  { "cost_floor", &P::cost_floor,
    "unions with a relative RMS below this cost 0 (fraction of the diagonal)" },
  { "lazy_updates", &P::lazy_updates,
    "lazy re-keying and sampled fits (false: Algorithm 1 as printed)" },
  { "sample_size", &P::sample_size, "points of a sampled fit (0: every point)" },
  { "normal_length", &P::normal_length,
    "normal term of Cost(e), in point spacings (0: the paper's cost)" },
  { "superpoint_radius", &P::superpoint_radius,
    "superpoints as the tree's bottom level: radius in point spacings (0: off)" },
  { "superpoint_normal_step", &P::superpoint_normal_step,
    "superpoints: normal step (degrees)" },
  { "superpoint_size", &P::superpoint_size, "superpoints: largest size (points)" },
  { "superpoint_planes", &P::superpoint_planes,
    "superpoints: merges inside one cost the plane's residual alone" },
  { "cut", &P::cut,
    "inlier_test | stop_at_first_violation | skip_violating_merges | segment_count" },
  { "epsilon", &P::epsilon, "relative RMS threshold of the two epsilon cuts" },
  { "segment_count", &P::segment_count, "segments of the segment_count cut" },
  { "distance_factor", &P::distance_factor, "inlier test: distance limit in noise levels" },
  { "distance_floor", &P::distance_floor,
    "inlier test: smallest distance limit (fraction of the diagonal)" },
  { "inlier_fraction", &P::inlier_fraction,
    "inlier test: fraction of points within the distance limit" },
  { "max_normal_angle", &P::max_normal_angle, "inlier test: normal angle limit (degrees)" },
  { "normal_fraction", &P::normal_fraction,
    "inlier test: fraction of normals within the angle limit" },
  { "spine_search", &P::spine_search,
    "inlier test: bisect chains of small merges (false: every node top-down)" },
  { "noise_level", &P::noise_level,
    "noise level, fraction of the diagonal (0: measured on the cloud)" },
  { "merge_neighbours", &P::merge_neighbours, "join adjacent segments one primitive explains" },
  { "refine_first_max_noise", &P::refine_first_max_noise,
    "run Algorithm 2 before the joins too below this noise level (0: never, 1: always)" },
  { "segment_cost", &P::segment_cost,
    "description-length price of a segment in nats (0: off)" },
  { "min_segment_points", &P::min_segment_points,
    "smaller segments dissolve into their neighbours (0: keep all)" },
  { "profile_splits", &P::profile_splits,
    "noisy clouds: split curved segments into the faces of their profile's straight pieces" },
  { "refine", &P::refine, "run Algorithm 2 on the cut segments" },
  { "refinement_rounds", &P::refinement_rounds, "rounds of Algorithm 2 at most" },
  { "refinement_margin", &P::refinement_margin,
    "Algorithm 2: a point moves only if closer by this many segment RMS residuals" },
  { "boundary_smoothing", &P::boundary_smoothing,
    "after Algorithm 2: price of an arc between two segments (0: off)" },
  { "tangent_boundaries", &P::tangent_boundaries,
    "noisy clouds: a tangent join's boundary goes to the middle of the band the noise hides it "
    "in" },
  { "geometric_polish", &P::geometric_polish,
    "Levenberg-Marquardt polish of each segment's primitive" },
  { "threads", &P::threads, "OpenMP threads (0: all cores)" },
};

// A field added to SegmentationParameters must be added to kFields (and to the files in
// config/). Counting the fields of the aggregate keeps the two from drifting apart.
struct AnyValue
{
  template <typename T>
  operator T() const; // declared only: used in unevaluated contexts
};
template <typename T, typename Indices, typename = void>
struct BraceConstructible : std::false_type
{
};
template <typename T, std::size_t... I>
struct BraceConstructible<T, std::index_sequence<I...>,
                          std::void_t<decltype(T{ (void(I), AnyValue{})... })>> : std::true_type
{
};
template <typename T, std::size_t N = 0>
constexpr std::size_t
aggregateFieldCount()
{
  if constexpr (BraceConstructible<T, std::make_index_sequence<N + 1>>::value)
    return aggregateFieldCount<T, N + 1>();
  else
    return N;
}
static_assert(aggregateFieldCount<SegmentationParameters>() == std::size(kFields),
              "SegmentationParameters has a field that config.cpp's kFields lacks (or kFields "
              "one it no longer has): add it there and to config/*.yaml");

template <typename... F>
struct Overloaded : F...
{
  using F::operator()...;
};
template <typename... F>
Overloaded(F...) -> Overloaded<F...>;

const Field*
findField(const std::string& name)
{
  for (const Field& f : kFields)
    if (name == f.name)
      return &f;
  return nullptr;
}

std::size_t
editDistance(const std::string& a, const std::string& b)
{
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j)
    row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({ row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1]) });
      diagonal = up;
    }
  }
  return row[b.size()];
}

[[noreturn]] void
unknownParameter(const std::string& name)
{
  std::string message = "unknown parameter '" + name + "'";
  const Field* best = nullptr;
  std::size_t best_distance = 4; // suggest only near misses
  for (const Field& f : kFields) {
    const std::size_t d = editDistance(name, f.name);
    if (d < best_distance) {
      best_distance = d;
      best = &f;
    }
  }
  if (best)
    message += std::string(" (did you mean '") + best->name + "'?)";
  throw std::invalid_argument(message);
}

std::string
describe(const ParameterValue& value);

[[noreturn]] void
badValue(const std::string& name, const std::string& expected, const ParameterValue& value)
{
  throw std::invalid_argument("parameter '" + name + "' must be " + expected + ", got " +
                              describe(value));
}

/// The shortest decimal text that reads back to exactly `value`.
std::string
formatDouble(double value)
{
  char text[64];
  const auto result = std::to_chars(text, text + sizeof text, value);
  return std::string(text, result.ptr);
}

std::string
describe(const ParameterValue& value)
{
  return std::visit(Overloaded{
                        [](bool b) { return std::string(b ? "true" : "false"); },
                        [](std::int64_t i) { return std::to_string(i); },
                        [](double d) { return formatDouble(d); },
                        [](const std::string& s) { return "'" + s + "'"; },
                        [](const std::vector<std::string>& list) {
                          std::string text = "[";
                          for (std::size_t i = 0; i < list.size(); ++i)
                            text += (i ? ", " : "") + list[i];
                          return text + "]";
                        },
                    },
                    value);
}

const char* const kCutNames =
    "inlier_test, stop_at_first_violation, skip_violating_merges or segment_count";
const char* const kWeightingNames = "uniform, gaussian_per_point or gaussian_global";

void
setField(P& params, const Field& field, const ParameterValue& value)
{
  const std::string name = field.name;
  std::visit(
      Overloaded{
          [&](std::size_t P::*m) {
            const auto* i = std::get_if<std::int64_t>(&value);
            if (!i || *i < 0)
              badValue(name, "a whole number >= 0", value);
            params.*m = static_cast<std::size_t>(*i);
          },
          [&](int P::*m) {
            const auto* i = std::get_if<std::int64_t>(&value);
            if (!i || *i < std::numeric_limits<int>::min() ||
                *i > std::numeric_limits<int>::max())
              badValue(name, "a whole number", value);
            params.*m = static_cast<int>(*i);
          },
          [&](double P::*m) {
            double d = 0;
            if (const auto* i = std::get_if<std::int64_t>(&value))
              d = static_cast<double>(*i);
            else if (const auto* x = std::get_if<double>(&value))
              d = *x;
            else
              badValue(name, "a number", value);
            if (!std::isfinite(d))
              badValue(name, "a finite number", value);
            params.*m = d;
          },
          [&](bool P::*m) {
            const auto* b = std::get_if<bool>(&value);
            if (!b)
              badValue(name, "true or false", value);
            params.*m = *b;
          },
          [&](CutMethod P::*m) {
            const auto* s = std::get_if<std::string>(&value);
            const std::optional<CutMethod> cut = s ? cutMethodFromString(*s) : std::nullopt;
            if (!cut)
              badValue(name, kCutNames, value);
            params.*m = *cut;
          },
          [&](NormalWeighting P::*m) {
            const auto* s = std::get_if<std::string>(&value);
            const std::optional<NormalWeighting> w =
                s ? normalWeightingFromString(*s) : std::nullopt;
            if (!w)
              badValue(name, kWeightingNames, value);
            params.*m = *w;
          },
          [&](PrimitiveMask P::*m) {
            std::vector<std::string> names;
            if (const auto* s = std::get_if<std::string>(&value))
              names = { *s };
            else if (const auto* list = std::get_if<std::vector<std::string>>(&value))
              names = *list;
            else
              badValue(name, "a list of primitive types (plane sphere cylinder cone torus)",
                       value);
            try {
              params.*m = primitiveMaskFromNames(names);
            } catch (const std::invalid_argument& e) {
              throw std::invalid_argument("parameter '" + name + "': " + e.what());
            }
          },
      },
      field.member);
}

ParameterValue
getField(const P& params, const Field& field)
{
  return std::visit(
      Overloaded{
          [&](std::size_t P::*m) -> ParameterValue {
            return static_cast<std::int64_t>(params.*m);
          },
          [&](int P::*m) -> ParameterValue { return static_cast<std::int64_t>(params.*m); },
          [&](double P::*m) -> ParameterValue { return params.*m; },
          [&](bool P::*m) -> ParameterValue { return params.*m; },
          [&](CutMethod P::*m) -> ParameterValue { return std::string(toString(params.*m)); },
          [&](NormalWeighting P::*m) -> ParameterValue {
            return std::string(toString(params.*m));
          },
          [&](PrimitiveMask P::*m) -> ParameterValue { return primitiveNames(params.*m); },
      },
      field.member);
}

// ---- YAML --------------------------------------------------------------------------------

bool
parseWhole(const std::string& text, std::int64_t& value)
{
  const char* first = text.data();
  if (!text.empty() && text[0] == '+')
    ++first;
  const auto [end, ec] = std::from_chars(first, text.data() + text.size(), value);
  return first != text.data() + text.size() && ec == std::errc() &&
         end == text.data() + text.size();
}

bool
parseReal(const std::string& text, double& value)
{
  const char* first = text.data();
  if (!text.empty() && text[0] == '+')
    ++first;
  const auto [end, ec] =
      std::from_chars(first, text.data() + text.size(), value, std::chars_format::general);
  return first != text.data() + text.size() && ec == std::errc() &&
         end == text.data() + text.size() && std::isfinite(value);
}

/// A plain YAML scalar by its look (the YAML 1.2 core schema: true/false, integers, floats;
/// anything else is a name). A quoted scalar is always a name.
ParameterValue
plainScalarValue(const std::string& text)
{
  if (text == "true" || text == "True" || text == "TRUE")
    return true;
  if (text == "false" || text == "False" || text == "FALSE")
    return false;
  std::int64_t whole = 0;
  if (parseWhole(text, whole))
    return whole;
  double real = 0;
  if (parseReal(text, real))
    return real;
  return text;
}

ParameterValue
scalarValue(const YAML::Node& node)
{
  if (node.Tag() == "!") // a quoted (non-plain) scalar
    return node.Scalar();
  return plainScalarValue(node.Scalar());
}

std::string
lineOf(const YAML::Node& node)
{
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? "line " + std::to_string(mark.line + 1) + ": " : std::string();
}

ParameterValue
yamlValue(const YAML::Node& node, const std::string& key)
{
  switch (node.Type()) {
  case YAML::NodeType::Scalar:
    return scalarValue(node);
  case YAML::NodeType::Sequence: {
    std::vector<std::string> list;
    for (const YAML::Node& item : node) {
      if (!item.IsScalar())
        throw std::invalid_argument("parameter '" + key + "' must be a list of names");
      list.push_back(item.Scalar());
    }
    return list;
  }
  case YAML::NodeType::Null:
    throw std::invalid_argument("parameter '" + key + "' has no value");
  default:
    throw std::invalid_argument("parameter '" + key + "' must be a value, not a map");
  }
}

SegmentationParameters
applyYaml(const YAML::Node& root, const std::string& source, const SegmentationParameters& base)
{
  SegmentationParameters params = base;
  if (root.IsNull())
    return params;
  if (!root.IsMap())
    throw FileError(source, lineOf(root) + "a configuration must be a map of parameter names "
                                           "to values (key: value lines)");
  std::set<std::string> seen;
  for (const auto& entry : root) {
    const YAML::Node& key = entry.first;
    const std::string at = lineOf(key);
    if (!key.IsScalar())
      throw FileError(source, at + "a key must be a parameter name");
    const std::string name = key.Scalar();
    if (!seen.insert(name).second)
      throw FileError(source, at + "parameter '" + name + "' is given twice");
    try {
      setParameter(params, name, yamlValue(entry.second, name));
    } catch (const std::invalid_argument& e) {
      throw FileError(source, at + e.what());
    }
  }
  try {
    validateParameters(params);
  } catch (const std::invalid_argument& e) {
    throw FileError(source, e.what());
  }
  return params;
}

// ---- JSON --------------------------------------------------------------------------------

nlohmann::json
toJson(const ParameterValue& value)
{
  return std::visit([](const auto& v) { return nlohmann::json(v); }, value);
}

ParameterValue
fromJson(const nlohmann::json& j, const std::string& key)
{
  switch (j.type()) {
  case nlohmann::json::value_t::boolean:
    return j.get<bool>();
  case nlohmann::json::value_t::number_integer:
    return j.get<std::int64_t>();
  case nlohmann::json::value_t::number_unsigned:
    if (j.get<std::uint64_t>() > std::uint64_t(std::numeric_limits<std::int64_t>::max()))
      throw std::invalid_argument("parameter '" + key + "' is too large");
    return j.get<std::int64_t>();
  case nlohmann::json::value_t::number_float:
    return j.get<double>();
  case nlohmann::json::value_t::string:
    return j.get<std::string>();
  case nlohmann::json::value_t::array: {
    std::vector<std::string> list;
    for (const nlohmann::json& item : j) {
      if (!item.is_string())
        throw std::invalid_argument("parameter '" + key + "' must be a list of names");
      list.push_back(item.get<std::string>());
    }
    return list;
  }
  default:
    throw std::invalid_argument("parameter '" + key + "' has no usable value (" +
                                std::string(j.type_name()) + ")");
  }
}

} // namespace

const std::vector<std::string>&
parameterNames()
{
  static const std::vector<std::string> kNames = [] {
    std::vector<std::string> names;
    for (const Field& f : kFields)
      names.push_back(f.name);
    return names;
  }();
  return kNames;
}

std::string
parameterDescription(const std::string& name)
{
  const Field* f = findField(name);
  return f ? f->description : "";
}

std::vector<NamedParameter>
listParameters(const SegmentationParameters& params)
{
  std::vector<NamedParameter> list;
  for (const Field& f : kFields)
    list.push_back({ f.name, getField(params, f) });
  return list;
}

void
setParameter(SegmentationParameters& params, const std::string& name,
             const ParameterValue& value)
{
  const Field* f = findField(name);
  if (!f)
    unknownParameter(name);
  setField(params, *f, value);
}

ParameterValue
parameterValueFromText(const std::string& text)
{
  if (text.find(',') == std::string::npos)
    return plainScalarValue(text);
  std::vector<std::string> list;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    const auto first = item.find_first_not_of(" \t");
    const auto last = item.find_last_not_of(" \t");
    list.push_back(first == std::string::npos ? "" : item.substr(first, last - first + 1));
  }
  return list;
}

std::optional<CutMethod>
cutMethodFromString(const std::string& name)
{
  for (CutMethod m : { CutMethod::InlierTest, CutMethod::StopAtFirstViolation,
                       CutMethod::SkipViolatingMerges, CutMethod::SegmentCount })
    if (name == toString(m))
      return m;
  return std::nullopt;
}

const char*
toString(NormalWeighting weighting)
{
  switch (weighting) {
  case NormalWeighting::Uniform:
    return "uniform";
  case NormalWeighting::GaussianPerPoint:
    return "gaussian_per_point";
  case NormalWeighting::GaussianGlobal:
    return "gaussian_global";
  }
  return "unknown";
}

std::optional<NormalWeighting>
normalWeightingFromString(const std::string& name)
{
  for (NormalWeighting w : { NormalWeighting::Uniform, NormalWeighting::GaussianPerPoint,
                             NormalWeighting::GaussianGlobal })
    if (name == toString(w))
      return w;
  return std::nullopt;
}

std::vector<std::string>
primitiveNames(PrimitiveMask mask)
{
  std::vector<std::string> names;
  for (int t = 0; t < kPrimitiveTypeCount; ++t)
    if (mask & maskOf(static_cast<PrimitiveType>(t)))
      names.push_back(toString(static_cast<PrimitiveType>(t)));
  return names;
}

PrimitiveMask
primitiveMaskFromNames(const std::vector<std::string>& names)
{
  if (names.size() == 1 && names[0] == "all")
    return kAllPrimitives;
  if (names.empty())
    throw std::invalid_argument("the list of primitive types is empty");
  PrimitiveMask mask = 0;
  for (const std::string& name : names) {
    const std::optional<PrimitiveType> type = primitiveTypeFromString(name);
    if (!type)
      throw std::invalid_argument("unknown primitive type '" + name +
                                  "' (plane, sphere, cylinder, cone, torus or all)");
    mask |= maskOf(*type);
  }
  return mask;
}

SegmentationParameters
parseConfig(const std::string& yaml, const std::string& source,
            const SegmentationParameters& base)
{
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    const std::string at =
        e.mark.line >= 0 ? "line " + std::to_string(e.mark.line + 1) + ": " : std::string();
    throw FileError(source, at + "not valid YAML (" + e.msg + ")");
  }
  return applyYaml(root, source, base);
}

SegmentationParameters
readConfigFile(const std::string& path, const SegmentationParameters& base)
{
  return parseConfig(readTextFileOrThrow(path), path, base);
}

std::string
parametersToYaml(const SegmentationParameters& params, bool comments)
{
  std::ostringstream out;
  for (const Field& f : kFields) {
    const ParameterValue value = getField(params, f);
    std::string text = std::visit(Overloaded{
                                      [](bool b) { return std::string(b ? "true" : "false"); },
                                      [](std::int64_t i) { return std::to_string(i); },
                                      [](double d) { return formatDouble(d); },
                                      [](const std::string& s) { return s; },
                                      [](const std::vector<std::string>& list) {
                                        std::string t = "[";
                                        for (std::size_t i = 0; i < list.size(); ++i)
                                          t += (i ? ", " : "") + list[i];
                                        return t + "]";
                                      },
                                  },
                                  value);
    std::string line = std::string(f.name) + ": " + text;
    if (comments) {
      line.resize(std::max<std::size_t>(line.size() + 1, 28), ' ');
      line += std::string("# ") + f.description;
    }
    out << line << "\n";
  }
  return out.str();
}

std::string
parametersToJson(const SegmentationParameters& params, int indent)
{
  nlohmann::ordered_json object = nlohmann::ordered_json::object();
  for (const NamedParameter& p : listParameters(params))
    object[p.name] = toJson(p.value);
  return object.dump(indent);
}

SegmentationParameters
parametersFromJson(const std::string& json, const std::string& source,
                   const SegmentationParameters& base)
{
  nlohmann::json object;
  try {
    object = nlohmann::json::parse(json);
  } catch (const nlohmann::json::exception& e) {
    throw FileError(source, std::string("not valid JSON (") + e.what() + ")");
  }
  if (!object.is_object())
    throw FileError(source, "the parameters must be a JSON object");
  SegmentationParameters params = base;
  try {
    for (const auto& [name, value] : object.items())
      setParameter(params, name, fromJson(value, name));
    validateParameters(params);
  } catch (const std::invalid_argument& e) {
    throw FileError(source, e.what());
  }
  return params;
}

void
writeConfigFile(const std::string& path, const SegmentationParameters& params)
{
  writeTextFileAtomicallyOrThrow(path, parametersToYaml(params));
}

} // namespace hps
