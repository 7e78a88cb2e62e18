// How well any labelling could do on the generator's noisy parts: two labellings built from
// the ground truth itself, scored like the segmentation (mIoU with Hungarian matching).
//
//   hps_eval_ceiling [--models a,b,...] [--points N] [--noise S] [--seed K] [--dense F]
//
// "nearest primitive": each point takes, among the true faces of itself and its k_graph
// nearest neighbours, the face whose exact (untrimmed) primitive is nearest. That is the rule
// of Algorithm 2 given the exact primitives: the most a segmentation can reach by placing
// boundaries at the nearer primitive. "nearest surface": each point takes the face of the
// nearest point of a noise-free sampling F times as dense (the nearest point of the trimmed
// surface; about what the best labelling from positions alone can reach under isotropic
// noise). The third column is the default segmentation's, for comparison.
#include <pcl_hierarchical_seg/core/neighbour_graph.h>
#include <pcl_hierarchical_seg/core/segmentation_metrics.h>
#include <pcl_hierarchical_seg/core/segmentation_pipeline.h>
#include <pcl_hierarchical_seg/generator/generator.h>

#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>

#include <cmath>
#include <cstdio>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_args.h"

namespace {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using Point = bg::model::point<double, 3, bg::cs::cartesian>;
using Entry = std::pair<Point, std::uint32_t>;

Point
toPoint(const Eigen::Vector3d& p)
{
  return Point(p.x(), p.y(), p.z());
}

struct Args
{
  std::vector<std::string> models;
  hps::generator::GeneratorOptions gen;
  std::size_t dense = 30;
};

Args
parse(int argc, char** argv)
{
  Args a;
  a.gen.points = 30000;
  a.gen.noise = 0.002;
  hps_bench::ArgReader args(argc, argv);
  while (args.next()) {
    if (args.is("--models"))
      a.models = hps_bench::splitList(args.value());
    else if (args.is("--points"))
      a.gen.points = std::stoul(args.value());
    else if (args.is("--noise"))
      a.gen.noise = std::stod(args.value());
    else if (args.is("--seed"))
      a.gen.seed = std::stoull(args.value());
    else if (args.is("--dense"))
      a.dense = std::stoul(args.value());
    else
      args.unknown();
  }
  if (a.gen.points < 2 || a.dense < 1)
    throw std::invalid_argument("--points must be at least 2 and --dense at least 1");
  if (a.models.empty())
    for (const auto& m : hps::generator::listModels())
      a.models.push_back(m.name);
  return a;
}

/// Each point's face by the nearer exact primitive among the faces around it.
std::vector<std::uint32_t>
nearestPrimitiveLabels(const hps::generator::GeneratedModel& model, std::size_t k)
{
  const auto& x = model.points.positions;
  const hps::KnnTable table = hps::computeKnnTable(x, k);
  const std::size_t columns = table.columnsFor(k);
  std::vector<std::uint32_t> labels(x.size(), hps::kUnlabelled);
  for (std::size_t i = 0; i < x.size(); ++i) {
    double best = INFINITY;
    const auto consider = [&](std::uint32_t face) {
      if (face >= model.patches.size())
        return; // an outlier's label
      const double d = std::abs(hps::signedDistance(model.patches[face].primitive, x[i]));
      if (d < best) {
        best = d;
        labels[i] = face;
      }
    };
    consider(model.labels[i]);
    for (std::size_t c = 0; c < columns; ++c)
      consider(model.labels[table.row(i)[c]]);
  }
  return labels;
}

/// Each point's face by the nearest point of a noise-free sampling `dense` times as dense.
std::vector<std::uint32_t>
nearestSurfaceLabels(const hps::generator::GeneratedModel& model, const Args& args)
{
  hps::generator::GeneratorOptions clean = args.gen;
  clean.points = args.gen.points * args.dense;
  clean.noise = 0;
  clean.seed = args.gen.seed + 1;
  const hps::generator::GeneratedModel surface =
      hps::generator::generateModel(model.name, clean);
  // Boost.Geometry's R-tree, as the core's component bridges use it, for the exact nearest.
  std::vector<Entry> entries;
  entries.reserve(surface.points.positions.size());
  for (std::uint32_t i = 0; i < surface.points.positions.size(); ++i)
    entries.emplace_back(toPoint(surface.points.positions[i]), i);
  const bgi::rtree<Entry, bgi::rstar<16>> tree(entries.begin(), entries.end());
  std::vector<std::uint32_t> labels(model.labels.size(), hps::kUnlabelled);
  std::vector<Entry> nearest;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    nearest.clear();
    tree.query(bgi::nearest(toPoint(model.points.positions[i]), 1),
               std::back_inserter(nearest));
    if (!nearest.empty())
      labels[i] = surface.labels[nearest.front().second];
  }
  return labels;
}

} // namespace

int
main(int argc, char** argv)
{
  try {
    const Args args = parse(argc, argv);
    std::printf("%-22s %7s %9s %9s %9s\n", "model", "points", "nearest", "nearest", "found");
    std::printf("%-22s %7s %9s %9s %9s\n", "", "", "primitive", "surface", "");
    double sums[3] = { 0, 0, 0 };
    const hps::SegmentationParameters params;
    for (const std::string& name : args.models) {
      const hps::generator::GeneratedModel model =
          hps::generator::generateModel(name, args.gen);
      std::vector<hps::PrimitiveType> types;
      for (const auto& p : model.patches)
        types.push_back(p.type);
      const auto truth = hps::segmentsFromLabels(model.labels, types);
      const auto score = [&](const std::vector<std::uint32_t>& labels,
                             const std::vector<hps::PrimitiveType>& label_types) {
        return hps::scoreSegmentation(truth, hps::segmentsFromLabels(labels, label_types),
                                      model.labels.size())
            .mean_iou;
      };
      const hps::PipelineResult r =
          hps::runSegmentationPipeline(model.points.positions, params);
      std::vector<hps::PrimitiveType> found_types;
      for (const auto& s : r.segmentation.segments)
        found_types.push_back(s.fit.ok() ? s.fit.type() : hps::PrimitiveType::Plane);
      const double m[3] = { score(nearestPrimitiveLabels(model, params.k_graph), types),
                            score(nearestSurfaceLabels(model, args), types),
                            score(r.segmentation.labels, found_types) };
      std::printf("%-22s %7zu %9.3f %9.3f %9.3f\n", name.c_str(), model.labels.size(), m[0],
                  m[1], m[2]);
      for (int j = 0; j < 3; ++j)
        sums[j] += m[j];
    }
    const double n = static_cast<double>(args.models.size());
    std::printf("%-22s %7s %9.3f %9.3f %9.3f\n", "MEAN", "", sums[0] / n, sums[1] / n,
                sums[2] / n);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hps_eval_ceiling: %s\n", e.what());
    return 1;
  }
}
