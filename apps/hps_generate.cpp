// hps_generate: writes a ground-truth cloud of a CAD-like part (PCD with labels and primitive
// types) and the JSON of its patches. All the geometry lives in hps_generator; this file only
// parses arguments and reports.

#include <pcl_hierarchical_seg/generator/atomic_file.h>
#include <pcl_hierarchical_seg/generator/generator.h>
#include <pcl_hierarchical_seg/generator/model_json.h>
#include <pcl_hierarchical_seg/ground_truth_io.h>

#include <pcl/console/parse.h>
#include <pcl/console/print.h>
#include <pcl/console/time.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <stdexcept>
#include <string>

using namespace pcl::console;

namespace {
namespace gen = hps::generator;

const gen::GeneratorOptions kDefaults;

/// One option of the help text; `default_value` is printed highlighted, as PCL's tools do.
void
printOption(const char* option, const char* what, const std::string& default_value = "")
{
  print_info("    %-16s  %s", option, what);
  if (!default_value.empty()) {
    print_info(" (default: ");
    print_value("%s", default_value.c_str());
    print_info(")");
  }
  print_info("\n");
}

std::string
formatNumber(double value)
{
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

void
printHelp(const char* program)
{
  print_info(
      "Generates a ground-truth point cloud of a CAD-like part: points with true normals, a\n"
      "patch label and a primitive type each, and a JSON file with every patch's "
      "primitive.\n\n");
  print_info("Syntax is: %s --model NAME -o OUT.pcd [options]\n", program);
  print_info("           %s --list\n", program);
  print_info("           %s --inspect FILE.pcd\n", program);
  print_info("  where options are:\n");
  printOption("--model NAME", "the part to generate (--list shows them)");
  printOption("--points N", "number of surface points", std::to_string(kDefaults.points));
  printOption("--noise SIGMA", "Gaussian noise sigma, a fraction of the bounding-box diagonal",
              formatNumber(kDefaults.noise));
  printOption("--outliers F", "extra uniform outliers, a fraction of N",
              formatNumber(kDefaults.outliers));
  printOption("--uneven D", "density variation in [0, 1]: 0 uniform, 1 about 10-fold",
              formatNumber(kDefaults.uneven_density));
  printOption("--seed K", "random seed; the same seed gives the same cloud",
              std::to_string(kDefaults.seed));
  printOption("--ascii", "write an ASCII PCD", "binary");
  printOption("-o OUT.pcd",
              "the cloud: x y z normal_x normal_y normal_z (F 4), label (U 4), type (U 1);");
  printOption("", "outliers have label 4294967295, type 255 and NaN normals");
  printOption("--json OUT.json", "the patches", "OUT.pcd with the extension .json");
  printOption("--list", "print the models: one a line, the name first, then what it tests");
  printOption("--inspect FILE", "read a ground-truth PCD back and print its points per label");
  printOption("-h, --help", "this text");
}

/// A one-line error, as PCL's tools print them; returns the exit status.
int
failure(const std::string& message)
{
  print_error("[hps_generate] %s\n", message.c_str());
  return 1;
}

// Strict number parsing: the whole argument must be the number ("1.5" is not an integer).
bool
parseUnsigned(const std::string& text, std::uint64_t& value)
{
  if (text.empty() || text[0] == '-' || text[0] == '+')
    return false;
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (errno != 0 || *end != '\0')
    return false;
  value = v;
  return true;
}

bool
parseDouble(const std::string& text, double& value)
{
  char* end = nullptr;
  errno = 0;
  value = std::strtod(text.c_str(), &end);
  return !text.empty() && errno == 0 && *end == '\0';
}

const std::set<std::string> kValueOptions = { "--model",    "--points", "--noise",
                                              "--outliers", "--uneven", "--seed",
                                              "-o",         "--json",   "--inspect" };
const std::set<std::string> kSwitches = { "--ascii", "--list", "-h", "--help" };

/// Every argument must be a known option, and every option that takes a value must have one.
std::string
checkArgumentShape(int argc, char** argv)
{
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (kSwitches.count(a))
      continue;
    if (!kValueOptions.count(a))
      return "unknown argument '" + a + "' (see --help)";
    if (i + 1 >= argc)
      return "option " + a + " needs a value";
    ++i;
  }
  return "";
}

int
listModels()
{
  for (const gen::ModelInfo& m : gen::listModels())
    std::cout << m.name << " " << m.description << "\n";
  return 0;
}

int
inspect(const std::string& path)
{
  pcl::console::TicToc tt;
  tt.tic();
  const hps::GroundTruthCloud gt = hps::readGroundTruthPcd(path);
  print_highlight("Read ");
  print_value("%s ", path.c_str());
  print_info("[done, ");
  print_value("%g", tt.toc());
  print_info(" ms : ");
  print_value("%zu", gt.labels.size());
  print_info(" points]\n");
  std::map<std::uint32_t, std::pair<std::size_t, int>> per_label; // label -> (count, type)
  for (std::size_t i = 0; i < gt.labels.size(); ++i) {
    auto& entry = per_label[gt.labels[i]];
    ++entry.first;
    entry.second = gt.types[i];
  }
  for (const auto& [label, entry] : per_label) {
    if (label == gen::kOutlierLabel)
      print_info("  outliers: ");
    else
      print_info("  label %u (%s): ", label,
                 hps::toString(static_cast<hps::PrimitiveType>(entry.second)));
    print_value("%zu", entry.first);
    print_info(" points\n");
  }
  return 0;
}
} // namespace

int
main(int argc, char** argv)
{
  if (argc < 2 || find_switch(argc, argv, "-h") || find_switch(argc, argv, "--help")) {
    printHelp(argv[0]);
    return argc < 2 ? 1 : 0;
  }
  const std::string shape_error = checkArgumentShape(argc, argv);
  if (!shape_error.empty())
    return failure(shape_error);
  if (find_switch(argc, argv, "--list"))
    return listModels();
  try {
    std::string inspect_path;
    if (parse_argument(argc, argv, "--inspect", inspect_path) >= 0)
      return inspect(inspect_path);

    std::string model, output, json_output;
    parse_argument(argc, argv, "--model", model);
    parse_argument(argc, argv, "-o", output);
    parse_argument(argc, argv, "--json", json_output);
    if (model.empty())
      return failure("missing --model NAME (--list shows the models)");
    if (output.empty())
      return failure("missing -o OUT.pcd");
    if (json_output.empty())
      json_output = std::filesystem::path(output).replace_extension(".json").string();
    if (json_output == output)
      return failure("the JSON would overwrite the cloud; give --json another path");

    gen::GeneratorOptions options;
    std::string text;
    std::uint64_t count = 0;
    if (parse_argument(argc, argv, "--points", text) >= 0) {
      if (!parseUnsigned(text, count) || count < 1)
        return failure("--points must be a whole number >= 1, got '" + text + "'");
      options.points = count;
    }
    if (parse_argument(argc, argv, "--seed", text) >= 0) {
      if (!parseUnsigned(text, options.seed))
        return failure("--seed must be a whole number >= 0, got '" + text + "'");
    }
    for (const auto& [flag, target] : { std::make_pair("--noise", &options.noise),
                                        std::make_pair("--outliers", &options.outliers),
                                        std::make_pair("--uneven", &options.uneven_density) }) {
      if (parse_argument(argc, argv, flag, text) >= 0 && !parseDouble(text, *target))
        return failure(std::string(flag) + " must be a number, got '" + text + "'");
    }
    gen::validateOptions(options);
    bool known = false;
    for (const gen::ModelInfo& info : gen::listModels())
      known = known || info.name == model;
    if (!known)
      return failure("unknown model '" + model + "' (--list shows the models)");

    pcl::console::TicToc tt;
    tt.tic();
    print_highlight("Generating ");
    print_value("%s ", model.c_str());
    const gen::GeneratedModel m = gen::generateModel(model, options);
    print_info("[done, ");
    print_value("%g", tt.toc());
    print_info(" ms : ");
    print_value("%zu", m.labels.size());
    print_info(" points (");
    print_value("%zu", m.n_outliers);
    print_info(" outliers), ");
    print_value("%zu", m.patches.size());
    print_info(" patches, bbox diagonal ");
    print_value("%g", m.bbox_diagonal);
    print_info(" mm]\n");

    const bool binary = !find_switch(argc, argv, "--ascii");
    tt.tic();
    print_highlight("Writing ");
    print_value("%s ", output.c_str());
    print_info("and ");
    print_value("%s ", json_output.c_str());
    try {
      hps::writeGroundTruthPcd(output, m, binary);
      try {
        gen::writeTextFileAtomically(json_output, gen::patchesToJson(m));
      } catch (...) {
        std::error_code ignored; // no cloud without its ground truth
        std::filesystem::remove(output, ignored);
        throw;
      }
    } catch (...) {
      print_info("[failed]\n"); // end the progress line before the error
      throw;
    }
    print_info("[done, ");
    print_value("%g", tt.toc());
    print_info(" ms]\n");
  } catch (const std::exception& e) {
    return failure(e.what());
  }
  return 0;
}
