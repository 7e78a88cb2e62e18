// Segmentation quality on the generator's labelled models: mIoU (Hungarian) and type
// accuracy per model, for a choice of cut and noise. The figures of docs/SEGMENTATION.md
// come from this tool.
//
//   hps_eval_generator [--models a,b,...] [--points N] [--noise S] [--uneven D] [--seed K]
//                      [--cut first|skip|count] [--epsilon E] [--k-normals K] [--exact-normals]
//                      [--normal-noise DEG] [--csv FILE]
//
// --normal-noise DEG: the exact normals, each tilted by Gaussian noise of DEG degrees per
// component. With HPS_EVAL_DEBUG set, stderr also gets the stage times, the segments, each
// true patch's match and how far the normals the tree was built on are from the true ones.
#include <pcl_hierarchical_seg/core/segmentation_metrics.h>
#include <pcl_hierarchical_seg/core/segmentation_pipeline.h>
#include <pcl_hierarchical_seg/generator/generator.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_args.h"
#include "bench_settings.h"

namespace {

struct Args
{
  std::vector<std::string> models;
  hps::generator::GeneratorOptions gen;
  hps::SegmentationParameters params;
  bool exact_normals = false;
  /// With exact_normals: each normal tilted by Gaussian noise of this many degrees per
  /// component (does the method need exact normals, or only unbiased ones?).
  double normal_noise_deg = 0;
  std::string csv;
};

Args
parse(int argc, char** argv)
{
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc)
        throw std::invalid_argument(k + " needs a value");
      return argv[++i];
    };
    if (k == "--models")
      a.models = hps_bench::splitList(value());
    else if (k == "--points")
      a.gen.points = std::stoul(value());
    else if (k == "--noise")
      a.gen.noise = std::stod(value());
    else if (k == "--uneven")
      a.gen.uneven_density = std::stod(value());
    else if (k == "--seed")
      a.gen.seed = std::stoull(value());
    else if (k == "--epsilon")
      a.params.epsilon = std::stod(value());
    else if (k == "--k-normals")
      a.params.k_normals = std::stoul(value());
    else if (k == "--normal-noise") {
      a.exact_normals = true;
      a.normal_noise_deg = std::stod(value());
    } else if (k == "--exact-normals")
      a.exact_normals = true;
    else if (k == "--reference") {
      a.params.lazy_updates = false;
      a.params.sample_size = 0;
    } else if (k == "--sample")
      a.params.sample_size = std::stoul(value());
    else if (k == "--eager")
      a.params.lazy_updates = false;
    else if (k == "--no-refine")
      a.params.refine = false;
    else if (k == "--distance-factor")
      a.params.distance_factor = std::stod(value());
    else if (k == "--distance-floor")
      a.params.distance_floor = std::stod(value());
    else if (k == "--inlier-fraction")
      a.params.inlier_fraction = std::stod(value());
    else if (k == "--normal-angle")
      a.params.max_normal_angle = std::stod(value());
    else if (k == "--normal-fraction")
      a.params.normal_fraction = std::stod(value());
    else if (k == "--min-segment")
      a.params.min_segment_points = std::stoul(value());
    else if (k == "--normal-length")
      a.params.normal_length = std::stod(value());
    else if (k == "--segment-cost")
      a.params.segment_cost = std::stod(value());
    else if (k == "--superpoints")
      a.params.superpoint_radius = std::stod(value());
    else if (k == "--superpoint-step")
      a.params.superpoint_normal_step = std::stod(value());
    else if (k == "--set")
      hps_bench::applySetting(a.params, value());
    else if (k == "--splat")
      a.params.splat_weights = true;
    else if (k == "--no-sharpen")
      a.params.sharpen_normals = false;
    else if (k == "--no-merge")
      a.params.merge_neighbours = false;
    else if (k == "--csv")
      a.csv = value();
    else if (k == "--cut") {
      const std::string c = value();
      if (c == "inlier")
        a.params.cut = hps::CutMethod::InlierTest;
      else if (c == "first")
        a.params.cut = hps::CutMethod::StopAtFirstViolation;
      else if (c == "skip")
        a.params.cut = hps::CutMethod::SkipViolatingMerges;
      else
        throw std::invalid_argument("unknown cut " + c);
    } else
      throw std::invalid_argument("unknown option " + k);
  }
  if (a.models.empty())
    for (const auto& m : hps::generator::listModels())
      a.models.push_back(m.name);
  return a;
}
} // namespace

int
main(int argc, char** argv)
{
  try {
    const Args args = parse(argc, argv);
    std::ofstream csv = hps_bench::openCsv(
        args.csv, "model,points,noise,segments_true,segments_found,miou,type_accuracy,seconds");
    std::printf("%-22s %7s %5s %5s %7s %7s %7s\n", "model", "points", "true", "found", "mIoU",
                "type", "sec");
    double sum_iou = 0, sum_type = 0;
    for (const std::string& name : args.models) {
      const hps::generator::GeneratedModel model =
          hps::generator::generateModel(name, args.gen);
      std::vector<Eigen::Vector3d> given = model.points.normals;
      if (args.normal_noise_deg > 0) {
        std::mt19937 rng(7);
        std::normal_distribution<double> tilt(0, args.normal_noise_deg * M_PI / 180.0);
        for (Eigen::Vector3d& normal : given)
          normal = (normal + Eigen::Vector3d(tilt(rng), tilt(rng), tilt(rng))).normalized();
      }
      const auto t0 = std::chrono::steady_clock::now();
      const hps::PipelineResult r = hps::runSegmentationPipeline(
          model.points.positions, args.params, args.exact_normals ? &given : nullptr);
      const double sec =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::vector<hps::PrimitiveType> true_types;
      for (const auto& p : model.patches)
        true_types.push_back(p.type);
      std::vector<hps::PrimitiveType> found_types;
      for (const auto& s : r.segmentation.segments)
        found_types.push_back(s.fit.ok() ? s.fit.type() : hps::PrimitiveType::Plane);
      if (std::getenv("HPS_EVAL_DEBUG")) {
        const hps::StageTimings& t = r.timings;
        std::fprintf(stderr,
                     "  knn %.2f normals %.2f orient %.2f curv %.2f cluster %.2f cut %.2f "
                     "refine %.2f fit %.2f  noise %.2e\n",
                     t.knn, t.normals, t.orientation, t.curvatures, t.clustering, t.cut,
                     t.refinement, t.fitting, r.geometry.noise_level);
        // How far the normals the tree was built on are from the true ones (sign ignored).
        std::vector<double> angles;
        for (std::size_t i = 0; i < model.points.normals.size(); ++i)
          angles.push_back(
              std::acos(
                  std::min(1.0, std::abs(r.geometry.data.normals[i].normalized().dot(
                                    model.points.normals[r.input_index[i]].normalized())))) *
              180.0 / M_PI);
        std::sort(angles.begin(), angles.end());
        if (!angles.empty())
          std::fprintf(stderr, "  normal error: median %.2f, 90th %.2f, 99th %.2f degrees\n",
                       angles[angles.size() / 2], angles[angles.size() * 9 / 10],
                       angles[angles.size() * 99 / 100]);
      }
      if (std::getenv("HPS_EVAL_DEBUG"))
        for (std::size_t s = 0; s < found_types.size(); ++s)
          std::fprintf(stderr, "  segment %zu: %zu points, %s\n", s,
                       r.segmentation.segments[s].points.size(), hps::toString(found_types[s]));
      const auto truth = hps::segmentsFromLabels(model.labels, true_types);
      const auto found = hps::segmentsFromLabels(r.segmentation.labels, found_types);
      const hps::SegmentationScore score =
          hps::scoreSegmentation(truth, found, model.labels.size());
      if (std::getenv("HPS_EVAL_DEBUG"))
        for (std::size_t g = 0; g < truth.size(); ++g)
          std::fprintf(stderr, "  truth %2zu %-9s %6zu pts  IoU %.3f  matched %s  (%s)\n", g,
                       hps::toString(truth[g].type), truth[g].points.size(), score.iou[g],
                       score.matched[g] >= 0 ? hps::toString(found[score.matched[g]].type)
                                             : "-",
                       model.patches[g].role.c_str());
      std::printf("%-22s %7zu %5zu %5zu %7.3f %7.3f %7.2f\n", name.c_str(), model.labels.size(),
                  truth.size(), found.size(), score.mean_iou, score.type_accuracy, sec);
      if (csv)
        csv << name << ',' << model.labels.size() << ',' << args.gen.noise << ','
            << truth.size() << ',' << found.size() << ',' << score.mean_iou << ','
            << score.type_accuracy << ',' << sec << '\n';
      sum_iou += score.mean_iou;
      sum_type += score.type_accuracy;
    }
    const double n = static_cast<double>(args.models.size());
    std::printf("%-22s %7s %5s %5s %7.3f %7.3f\n", "MEAN", "", "", "", sum_iou / n,
                sum_type / n);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hps_eval_generator: %s\n", e.what());
    return 1;
  }
}
