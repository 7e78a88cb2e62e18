// Primitive-fit accuracy on the SHREC 2022 training clouds (one primitive each, exact
// parameters, no normals): normals, orientation and curvatures estimated as the pipeline does,
// then the true type fitted and polished, and its parameters compared with the truth; and the
// type the pipeline's selection picks among all five. The tables of docs/REAL_DATA.md come
// from this tool.
//
//   hps_eval_shrec [--data DIR] [--k-normals K] [--variants N] [--fraction F] [--noise S]
//                  [--seed K] [--no-sharpen] [--csv FILE] [--quiet]
//
// --variants N adds N altered copies of every cloud: odd ones a random subset of a fraction F
// of the points, even ones the part of the cloud on one side of a random plane (the same
// fraction: a partial primitive); --noise S adds Gaussian noise of S times the diagonal to
// the copies. Seeds are fixed, so runs repeat exactly.
#include <pcl_hierarchical_seg/core/dataset_readers.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_args.h"

namespace {

struct Args
{
  std::string data;
  hps::SegmentationParameters params;
  int variants = 0;
  double fraction = 0.5;
  double noise = 0;
  unsigned long long seed = 1;
  std::string csv;
  bool quiet = false;
};

Args
parse(int argc, char** argv)
{
  Args a;
  a.data = hps_bench::dataDir("shrec2022_train");
  hps_bench::ArgReader r(argc, argv);
  while (r.next()) {
    if (r.is("--data"))
      a.data = r.value();
    else if (r.is("--k-normals"))
      a.params.k_normals = std::stoul(r.value());
    else if (r.is("--variants"))
      a.variants = std::stoi(r.value());
    else if (r.is("--fraction"))
      a.fraction = std::stod(r.value());
    else if (r.is("--noise"))
      a.noise = std::stod(r.value());
    else if (r.is("--seed"))
      a.seed = std::stoull(r.value());
    else if (r.is("--no-sharpen"))
      a.params.sharpen_normals = false;
    else if (r.is("--csv"))
      a.csv = r.value();
    else if (r.is("--quiet"))
      a.quiet = true;
    else if (r.is("--help") || r.is("-h")) {
      std::printf("Usage: hps_eval_shrec [--data DIR (default %s)] [--k-normals K (20)]\n"
                  "  [--variants N (0)] [--fraction F (0.5)] [--noise S (0)] [--seed K (1)]\n"
                  "  [--no-sharpen] [--csv FILE] [--quiet]\n",
                  hps_bench::dataDir("shrec2022_train").c_str());
      std::exit(0);
    } else
      r.unknown();
  }
  if (a.variants < 0 || !(a.fraction > 0 && a.fraction <= 1) || !(a.noise >= 0))
    throw std::invalid_argument("--variants must be >= 0, --fraction in (0, 1], --noise >= 0");
  return a;
}

/// Variant v >= 1 of a cloud (see the file comment). The truth does not change: rigid
/// motions would only add round-off, since every stage works in the normalised frame.
std::vector<Eigen::Vector3d>
makeVariant(int v, const Args& args, std::mt19937_64& rng,
            const std::vector<Eigen::Vector3d>& cloud)
{
  std::normal_distribution<double> gauss(0, 1);
  const hps::NormalisedFrame frame = hps::NormalisedFrame::of(cloud);
  const std::size_t keep =
      std::max<std::size_t>(30, static_cast<std::size_t>(args.fraction * cloud.size()));
  std::vector<std::size_t> order(cloud.size());
  for (std::size_t i = 0; i < order.size(); ++i)
    order[i] = i;
  if (v % 2 == 1) {
    std::shuffle(order.begin(), order.end(), rng);
  } else {
    const Eigen::Vector3d u = Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return (cloud[a] - frame.center).dot(u) > (cloud[b] - frame.center).dot(u);
    });
  }
  order.resize(std::min(keep, order.size()));
  std::sort(order.begin(), order.end());
  std::vector<Eigen::Vector3d> out;
  out.reserve(order.size());
  for (std::size_t i : order)
    out.push_back(cloud[i] + args.noise * frame.scale *
                                 Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)));
  return out;
}

double
quantile(std::vector<double> v, double q)
{
  if (v.empty())
    return 0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

constexpr double kDeg = 180.0 / 3.14159265358979323846;

/// Median and 90th percentile of each error, per type.
void
printErrorTable(const char* title, const std::vector<std::vector<hps::ParameterErrors>>& errors,
                const std::vector<int>& failures)
{
  std::printf("\n%s (median / 90th percentile); radius relative to the true one, position "
              "relative to the diagonal, angles in degrees\n",
              title);
  std::printf("%-9s %5s %6s %21s %21s %21s %21s %21s\n", "type", "fits", "failed", "radius",
              "minor radius", "axis deg", "position", "half-angle deg");
  for (std::size_t t = 0; t < errors.size(); ++t) {
    const std::vector<hps::ParameterErrors>& es = errors[t];
    if (es.empty() && failures[t] == 0)
      continue;
    auto column = [&](double hps::ParameterErrors::*field, double scale) {
      std::vector<double> v;
      for (const hps::ParameterErrors& e : es)
        v.push_back(e.*field * scale);
      char buf[64];
      std::snprintf(buf, sizeof buf, "%9.2e / %9.2e", quantile(v, 0.5), quantile(v, 0.9));
      return std::string(buf);
    };
    std::printf("%-9s %5zu %6d %21s %21s %21s %21s %21s\n",
                hps::toString(static_cast<hps::PrimitiveType>(t)), es.size(), failures[t],
                column(&hps::ParameterErrors::radius, 1).c_str(),
                column(&hps::ParameterErrors::minor_radius, 1).c_str(),
                column(&hps::ParameterErrors::axis_angle, kDeg).c_str(),
                column(&hps::ParameterErrors::position, 1).c_str(),
                column(&hps::ParameterErrors::half_angle, kDeg).c_str());
  }
}

void
writeErrors(std::ostream& csv, const hps::ParameterErrors& e)
{
  csv << e.radius << ',' << e.minor_radius << ',' << e.axis_angle * kDeg << ',' << e.position
      << ',' << e.half_angle * kDeg;
}

} // namespace

int
main(int argc, char** argv)
{
  try {
    const Args args = parse(argc, argv);
    const std::vector<int> ids = hps::listShrecClouds(args.data);
    if (ids.empty())
      throw std::runtime_error("no pointCloudN.txt + GTpointCloudN.txt pairs in " + args.data);
    std::ofstream csv = hps_bench::openCsv(
        args.csv,
        "id,variant,points,type,status,radius_rel,minor_radius_rel,axis_deg,position_rel,"
        "half_angle_deg,cf_radius_rel,cf_minor_radius_rel,cf_axis_deg,cf_position_rel,"
        "cf_half_angle_deg,selected,seconds");
    if (!args.quiet)
      std::printf("%-6s %3s %6s %-9s %10s %10s %9s %10s %9s %-9s %6s\n", "cloud", "var",
                  "points", "type", "radius", "minor", "axis_deg", "position", "angle_deg",
                  "selected", "sec");
    const int T = hps::kPrimitiveTypeCount;
    std::vector<std::vector<hps::ParameterErrors>> errors(T), closed_form(T);
    std::vector<int> failures(T, 0);
    // confusion[truth][selected], column T: no type fitted.
    std::vector<std::vector<int>> confusion(T, std::vector<int>(T + 1, 0));
    double total_seconds = 0;
    for (int id : ids) {
      const std::string n = std::to_string(id);
      const std::vector<Eigen::Vector3d> original =
          hps::readShrecCloud(args.data + "/pointCloud" + n + ".txt");
      const hps::ShrecGroundTruth gt =
          hps::readShrecGroundTruth(args.data + "/GTpointCloud" + n + ".txt", &original);
      std::mt19937_64 rng(args.seed * 1000003ULL + static_cast<unsigned long long>(id));
      for (int v = 0; v <= args.variants; ++v) {
        const std::vector<Eigen::Vector3d> cloud =
            v > 0 ? makeVariant(v, args, rng, original) : original;
        const auto t0 = std::chrono::steady_clock::now();
        const hps::SinglePrimitiveFit r =
            hps::fitSinglePrimitive(cloud, gt.primitive, args.params);
        const double sec =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        total_seconds += sec;
        const int type = static_cast<int>(gt.type);
        const int selected = r.selected.ok() ? static_cast<int>(r.selected.type()) : T;
        ++confusion[type][selected];
        const bool ok = r.status == hps::FitStatus::Ok;
        if (ok) {
          errors[type].push_back(r.errors);
          closed_form[type].push_back(r.closed_form_errors);
        } else
          ++failures[type];
        const hps::ParameterErrors& e = r.errors;
        const char* selected_name =
            selected < T ? hps::toString(static_cast<hps::PrimitiveType>(selected)) : "none";
        if (!args.quiet)
          std::printf("%-6d %3d %6zu %-9s %10.2e %10.2e %9.4f %10.2e %9.4f %-9s %6.2f%s\n", id,
                      v, cloud.size(), hps::toString(gt.type), e.radius, e.minor_radius,
                      e.axis_angle * kDeg, e.position, e.half_angle * kDeg, selected_name, sec,
                      ok ? "" : "  (fit failed)");
        if (csv)
          csv << id << ',' << v << ',' << cloud.size() << ',' << hps::toString(gt.type) << ','
              << hps::toString(r.status) << ',';
        if (csv) {
          writeErrors(csv, e);
          csv << ',';
          writeErrors(csv, r.closed_form_errors);
          csv << ',' << selected_name << ',' << sec << '\n';
        }
      }
    }

    printErrorTable("Closed-form fit of the true type, before the polish", closed_form,
                    failures);
    printErrorTable("Polished fit of the true type (refineGeometrically)", errors, failures);

    std::printf(
        "\nType selection (fitSegment): rows the true type, columns the selected one\n");
    std::printf("%-9s", "");
    for (int s = 0; s <= T; ++s)
      std::printf(" %8s", s < T ? hps::toString(static_cast<hps::PrimitiveType>(s)) : "none");
    std::printf(" %9s\n", "correct");
    int right = 0, all = 0;
    for (int t = 0; t < T; ++t) {
      int row = 0;
      for (int s = 0; s <= T; ++s)
        row += confusion[t][s];
      if (row == 0)
        continue;
      std::printf("%-9s", hps::toString(static_cast<hps::PrimitiveType>(t)));
      for (int s = 0; s <= T; ++s)
        std::printf(" %8d", confusion[t][s]);
      std::printf(" %8.1f%%\n", 100.0 * confusion[t][t] / row);
      right += confusion[t][t];
      all += row;
    }
    std::printf("overall %d / %d = %.1f%% correct; %.1f s\n", right, all, 100.0 * right / all,
                total_seconds);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hps_eval_shrec: %s\n", e.what());
    return 1;
  }
}
