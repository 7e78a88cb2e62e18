// Segmentation quality on the Fit4CAD training clouds (labelled CAD point clouds, no
// normals): the whole pipeline (runSegmentationPipeline) per cloud, scored with Hungarian-
// matched mIoU and type accuracy against the labels (segments overlap on shared edges). The
// Fit4CAD table of docs/REAL_DATA.md comes from this tool (bench/fit4cad.sh). The last column,
// "joined", scores against the ground truth with the split faces of one surface joined
// (joinSplitFaces).
//
//   hps_eval_fit4cad [--data DIR] [--clouds PC29,PC106,...] [--cut inlier|first|skip]
//                    [--epsilon E] [--k-normals K] [--k-graph K] [--threads N] [--verbose]
//                    [--csv FILE]
#include <pcl_hierarchical_seg/core/dataset_readers.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_args.h"
#include "bench_settings.h"

namespace {

struct Args
{
  std::string data;
  std::vector<std::string> clouds;
  hps::SegmentationParameters params;
  bool verbose = false;
  std::string csv;
};

void
printHelp()
{
  const hps::SegmentationParameters d;
  std::printf(
      "Usage: hps_eval_fit4cad [options]\n"
      "  --data DIR         the Fit4CAD clouds (default %s)\n"
      "  --clouds A,B,...   only these clouds (default: every PCn in DIR)\n"
      "  --cut C            inlier (default), first or skip (the epsilon cuts)\n"
      "  --epsilon E        relative RMS of the epsilon cuts (default %g)\n"
      "  --k-normals K      neighbours for normals and curvatures (default %zu)\n"
      "  --k-graph K        neighbours of the graph U (default %zu)\n"
      "  --threads N        OpenMP threads (default: all cores)\n"
      "  --verbose          stage timings; per true primitive its IoU and matched type\n"
      "  --csv FILE         one row per cloud\n"
      "  --set NAME=VALUE   any parameter of config/default.yaml (repeatable)\n",
      hps_bench::dataDir("fit4cad_train").c_str(), d.epsilon, d.k_normals, d.k_graph);
}

Args
parse(int argc, char** argv)
{
  Args a;
  a.data = hps_bench::dataDir("fit4cad_train");
  hps_bench::ArgReader r(argc, argv);
  while (r.next()) {
    if (r.is("--data"))
      a.data = r.value();
    else if (r.is("--clouds")) {
      std::stringstream ss(r.value());
      for (std::string item; std::getline(ss, item, ',');)
        if (!item.empty())
          a.clouds.push_back(item);
    } else if (r.is("--cut")) {
      const std::string c = r.value();
      if (c == "inlier")
        a.params.cut = hps::CutMethod::InlierTest;
      else if (c == "first")
        a.params.cut = hps::CutMethod::StopAtFirstViolation;
      else if (c == "skip")
        a.params.cut = hps::CutMethod::SkipViolatingMerges;
      else
        throw std::invalid_argument("unknown cut '" + c + "' (inlier, first or skip)");
    } else if (r.is("--epsilon"))
      a.params.epsilon = std::stod(r.value());
    else if (r.is("--k-normals"))
      a.params.k_normals = std::stoul(r.value());
    else if (r.is("--k-graph"))
      a.params.k_graph = std::stoul(r.value());
    else if (r.is("--threads"))
      a.params.threads = std::stoi(r.value());
    else if (r.is("--verbose"))
      a.verbose = true;
    else if (r.is("--csv"))
      a.csv = r.value();
    else if (r.is("--set"))
      hps_bench::applySetting(a.params, r.value());
    else if (r.is("--help") || r.is("-h")) {
      printHelp();
      std::exit(0);
    } else
      r.unknown();
  }
  hps::validateParameters(a.params);
  if (a.clouds.empty())
    a.clouds = hps::listFit4CadClouds(a.data);
  if (a.clouds.empty())
    throw std::runtime_error("no Fit4CAD clouds in " + a.data);
  return a;
}

} // namespace

int
main(int argc, char** argv)
{
  try {
    const Args args = parse(argc, argv);
    std::ofstream csv = hps_bench::openCsv(
        args.csv, "cloud,points,primitives_true,segments_found,miou,type_accuracy,"
                  "segment_type_accuracy,seconds,primitives_joined,miou_joined");
    std::printf("%-8s %7s %5s %5s %7s %7s %7s %7s\n", "cloud", "points", "true", "found",
                "mIoU", "type", "sec", "joined");
    double sum_iou = 0, sum_type = 0, sum_seconds = 0, sum_joined = 0;
    for (const std::string& name : args.clouds) {
      const hps::Fit4CadCloud cloud = hps::readFit4Cad(args.data, name);
      const auto t0 = std::chrono::steady_clock::now();
      const hps::PipelineResult r = hps::runSegmentationPipeline(cloud.points, args.params);
      const double sec =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      // A segment without a fitted primitive (e.g. too few points) counts as a plane.
      std::vector<hps::PrimitiveType> found_types;
      for (const hps::Segment& s : r.segmentation.segments)
        found_types.push_back(s.fit.ok() ? s.fit.type() : hps::PrimitiveType::Plane);
      const std::vector<hps::LabelledSegment> truth = cloud.groundTruth();
      const std::vector<hps::LabelledSegment> found =
          hps::segmentsFromLabels(r.segmentation.labels, found_types);
      const hps::SegmentationScore score =
          hps::scoreSegmentation(truth, found, cloud.points.size());
      // The same with the split faces of one surface joined (joinSplitFaces): what no
      // segmentation can separate is not counted against it.
      const std::vector<hps::LabelledSegment> joined = hps::joinSplitFaces(cloud);
      const hps::SegmentationScore joined_score =
          hps::scoreSegmentation(joined, found, cloud.points.size());
      std::printf("%-8s %7zu %5zu %5zu %7.3f %7.3f %7.2f %7.3f\n", name.c_str(),
                  cloud.points.size(), truth.size(), found.size(), score.mean_iou,
                  score.type_accuracy, sec, joined_score.mean_iou);
      if (args.verbose) {
        const hps::StageTimings& t = r.timings;
        std::printf("    seconds: knn %.2f normals %.2f orientation %.2f curvatures %.2f "
                    "clustering %.2f cut %.2f refinement %.2f fitting %.2f; noise level %.2e\n",
                    t.knn, t.normals, t.orientation, t.curvatures, t.clustering, t.cut,
                    t.refinement, t.fitting, r.geometry.noise_level);
      }
      if (args.verbose)
        for (std::size_t g = 0; g < truth.size(); ++g)
          std::printf("    Primitive%-3d %-9s %6zu points  IoU %.3f  matched %s\n",
                      cloud.primitives[g].id, hps::toString(truth[g].type),
                      truth[g].points.size(), score.iou[g],
                      score.matched[g] >= 0 ? hps::toString(found[score.matched[g]].type)
                                            : "-");
      if (csv)
        csv << name << ',' << cloud.points.size() << ',' << truth.size() << ',' << found.size()
            << ',' << score.mean_iou << ',' << score.type_accuracy << ','
            << score.segment_type_accuracy << ',' << sec << ',' << joined.size() << ','
            << joined_score.mean_iou << std::endl;
      std::fflush(stdout); // long runs: show each cloud as it is done
      sum_iou += score.mean_iou;
      sum_joined += joined_score.mean_iou;
      sum_type += score.type_accuracy;
      sum_seconds += sec;
    }
    const double n = static_cast<double>(args.clouds.size());
    std::printf("%-8s %7s %5s %5s %7.3f %7.3f %7.2f %7.3f\n", "MEAN", "", "", "", sum_iou / n,
                sum_type / n, sum_seconds / n, sum_joined / n);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hps_eval_fit4cad: %s\n", e.what());
    return 1;
  }
}
