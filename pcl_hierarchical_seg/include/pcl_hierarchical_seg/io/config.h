#pragma once
/// \file config.h
/// \brief hps::SegmentationParameters by name: YAML configuration files, and the parameters
/// written back as YAML or JSON (the effective parameters that outputs echo).
///
/// Every field of SegmentationParameters is a key of the same name. Values:
///  - whole numbers (k_graph, k_normals, sample_size, segment_count, min_segment_points,
///    refinement_rounds, threads) and numbers (cost_floor, epsilon, ...);
///  - true / false (splat_weights, sharpen_normals, lazy_updates, merge_neighbours, refine,
///    geometric_polish);
///  - cut: inlier_test | stop_at_first_violation | skip_violating_merges | segment_count;
///  - normal_weighting: uniform | gaussian_per_point | gaussian_global;
///  - primitives: a list of type names, e.g. [plane, cylinder], or the single word all.
/// A key that is not a parameter, a value of the wrong kind, a key given twice and a value
/// that validateParameters() rejects are errors naming the key and the file.
///
/// \code
/// # noisy scans
/// k_normals: 40
/// cut: skip_violating_merges
/// epsilon: 0.02
/// primitives: [plane, sphere, cylinder]
/// \endcode

#include <pcl_hierarchical_seg/core/segmentation_pipeline.h>
#include <pcl_hierarchical_seg/io/file_error.h>

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace hps {

/// A parameter's value as a file gives it: true/false, a whole number, a number, a name, or
/// a list of names.
using ParameterValue =
    std::variant<bool, std::int64_t, double, std::string, std::vector<std::string>>;

/// One parameter and its value.
struct NamedParameter
{
  std::string name;
  ParameterValue value;

  bool
  operator==(const NamedParameter& other) const
  {
    return name == other.name && value == other.value;
  }
  bool
  operator!=(const NamedParameter& other) const
  {
    return !(*this == other);
  }
};

/// The names of all parameters, in the order of SegmentationParameters' fields.
const std::vector<std::string>&
parameterNames();

/// A one-line description of a parameter (with its unit); empty for an unknown name.
std::string
parameterDescription(const std::string& name);

/// Every parameter with its value, in parameterNames() order: bool, std::int64_t (whole
/// numbers), double, std::string (cut, normal_weighting) and std::vector<std::string>
/// (primitives, in PrimitiveType order). Two parameter sets are equal iff their lists are.
std::vector<NamedParameter>
listParameters(const SegmentationParameters& params);

/// Sets one parameter by name. A whole number is accepted where a number is expected, and a
/// single name (or "all") where a list of primitive names is. Ranges are not checked here:
/// validateParameters() does that for the whole set.
/// \throws std::invalid_argument naming the parameter: an unknown name (with the closest
///         known one), a value of the wrong kind, an unknown enum or primitive name.
void
setParameter(SegmentationParameters& params, const std::string& name,
             const ParameterValue& value);

/// A value typed on a command line ("--set epsilon=0.02"), read as a plain YAML scalar:
/// true / false, a whole number, a number, else the text itself; text with commas is a list
/// ("plane,cylinder").
ParameterValue
parameterValueFromText(const std::string& text);

/// The cut methods by the names of toString(CutMethod); nullopt for an unknown name.
std::optional<CutMethod>
cutMethodFromString(const std::string& name);

/// "uniform", "gaussian_per_point", "gaussian_global".
const char*
toString(NormalWeighting weighting);
/// The inverse of toString(NormalWeighting); nullopt for an unknown name.
std::optional<NormalWeighting>
normalWeightingFromString(const std::string& name);

/// The names of the types in a mask, in PrimitiveType order.
std::vector<std::string>
primitiveNames(PrimitiveMask mask);
/// The mask of a list of type names ("all" alone: every type).
/// \throws std::invalid_argument for an unknown name or an empty list.
PrimitiveMask
primitiveMaskFromNames(const std::vector<std::string>& names);

/// Reads a YAML configuration file: a map from parameter names to values (see the file
/// comment). Keys that are not given keep their value from `base`; an empty file gives
/// `base`. The result passes validateParameters().
/// \throws FileError naming the file and the problem, with the line of the key where it
///         has one ("line 3: unknown parameter 'k_grpah' (did you mean 'k_graph'?)").
SegmentationParameters
readConfigFile(const std::string& path, const SegmentationParameters& base = {});

/// readConfigFile() on YAML text; `source` names it in errors.
SegmentationParameters
parseConfig(const std::string& yaml, const std::string& source,
            const SegmentationParameters& base = {});

/// Every parameter as YAML, one "name: value" line each (with its description as a comment
/// when `comments` is set), in parameterNames() order; parseConfig() reads it back to the
/// same parameters (doubles are written with the fewest digits that read back exactly).
std::string
parametersToYaml(const SegmentationParameters& params, bool comments = true);

/// Every parameter as a JSON object, keys in parameterNames() order, values as in
/// listParameters().
std::string
parametersToJson(const SegmentationParameters& params, int indent = 2);

/// Reads a JSON object of parameters (as parametersToJson() writes), with the rules of
/// parseConfig(): keys not given keep their value from `base`.
/// \throws FileError naming `source` and the problem.
SegmentationParameters
parametersFromJson(const std::string& json, const std::string& source,
                   const SegmentationParameters& base = {});

/// Writes parametersToYaml(params) to `path` atomically (temporary file and rename).
/// \throws FileError when the file cannot be written.
void
writeConfigFile(const std::string& path, const SegmentationParameters& params);

} // namespace hps
