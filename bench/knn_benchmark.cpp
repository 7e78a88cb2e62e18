// k-NN micro-benchmark (docs/SPEED.md): the k nearest neighbours of every point of a
// generated part, by PCL's KdTreeFLANN queried directly, by the core's R-tree
// (hps::computeKnnTable(positions, k)) and by the PCL adapter the pipeline uses
// (hps::computeKnnTable<PointT>(cloud, indices, k, search, threads)), each on the points in
// the generator's random order and in Morton (Z-order) order. Median of R runs, wall time.
//
//   hps_bench_knn [--points 1000000] [--model stepped_shaft] [--k 20] [--threads 2]
//                 [--runs 3] [--csv FILE] [--cloud FILE.pcd]
//
// --cloud: a PCD file's finite points instead of a generated part. Last, the core's table as
// runSegmentationPipeline makes it (in the frame, in processing order) against the adapter's
// on the same points: on a pixel grid, whose neighbours tie exactly, round-off ranks them
// differently in the two units (docs/ARCHITECTURE.md, "Known limit").
#include <pcl_hierarchical_seg/core/neighbour_graph.h>
#include <pcl_hierarchical_seg/core/segmentation_pipeline.h>
#include <pcl_hierarchical_seg/core/spatial_order.h>
#include <pcl_hierarchical_seg/generator/generator.h>
#include <pcl_hierarchical_seg/neighbour_search.h>

#include <pcl/common/point_tests.h>
#include <pcl/io/pcd_io.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <numeric>
#include <omp.h>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_args.h"

namespace {

using Clock = std::chrono::steady_clock;

double
since(Clock::time_point start)
{
  return std::chrono::duration<double>(Clock::now() - start).count();
}

struct Args
{
  std::size_t points = 1000000;
  std::string model = "stepped_shaft";
  std::size_t k = 20;
  int threads = 2;
  std::size_t runs = 3;
  std::string csv;
  std::string cloud; ///< a PCD file instead of a generated part
};

Args
parse(int argc, char** argv)
{
  Args a;
  hps_bench::ArgReader args(argc, argv);
  while (args.next()) {
    if (args.is("--points"))
      a.points = std::stoul(args.value());
    else if (args.is("--model"))
      a.model = args.value();
    else if (args.is("--k"))
      a.k = std::stoul(args.value());
    else if (args.is("--threads"))
      a.threads = std::stoi(args.value());
    else if (args.is("--runs"))
      a.runs = std::stoul(args.value());
    else if (args.is("--csv"))
      a.csv = args.value();
    else if (args.is("--cloud"))
      a.cloud = args.value();
    else if (args.is("-h") || args.is("--help")) {
      std::printf("hps_bench_knn [--points N] [--model NAME] [--k K] [--threads T] [--runs R] "
                  "[--csv FILE] [--cloud FILE.pcd]\n");
      std::exit(0);
    } else
      args.unknown();
  }
  if (a.points < 2 || a.k == 0 || a.threads < 1 || a.runs == 0)
    throw std::invalid_argument("need --points >= 2, --k >= 1, --threads >= 1, --runs >= 1");
  return a;
}

/// The positions sorted by Morton code.
std::vector<Eigen::Vector3d>
mortonSorted(const std::vector<Eigen::Vector3d>& positions)
{
  std::vector<Eigen::Vector3d> sorted;
  sorted.reserve(positions.size());
  for (const hps::PointIndex i : hps::mortonOrder(positions))
    sorted.push_back(positions[i]);
  return sorted;
}

struct Timing
{
  double build = -1, query = -1, total = 0;
};

/// PCL's KdTreeFLANN as a user calls it: setInputCloud, then nearestKSearch(k + 1) for every
/// point (the point itself comes back first), queries in parallel with OpenMP.
Timing
flannKnn(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, std::size_t k, int threads,
         bool sorted, std::vector<int>& out)
{
  Timing t;
  const Clock::time_point start = Clock::now();
  pcl::KdTreeFLANN<pcl::PointXYZ> tree(sorted);
  tree.setInputCloud(cloud);
  t.build = since(start);
  const Clock::time_point query = Clock::now();
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(cloud->size());
  const int m = static_cast<int>(k + 1);
  out.assign(static_cast<std::size_t>(n) * (k + 1), -1);
#pragma omp parallel num_threads(threads)
  {
    pcl::Indices found(k + 1);
    std::vector<float> d2(k + 1);
#pragma omp for schedule(static)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      tree.nearestKSearch((*cloud)[static_cast<std::size_t>(i)], m, found, d2);
      std::copy(found.begin(), found.end(), out.begin() + i * m);
    }
  }
  t.query = since(query);
  t.total = since(start);
  return t;
}

double
median(std::vector<double> v)
{
  if (v.empty() || v[0] < 0)
    return -1;
  std::sort(v.begin(), v.end());
  return v[(v.size() - 1) / 2];
}

/// Seconds with 3 decimals, `none` for a phase a method does not have (negative).
std::string
seconds(double s, const char* none = "-")
{
  if (s < 0)
    return none;
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f", s);
  return buffer;
}

/// Rows whose neighbour sets (self excluded) agree between the core's table and the raw FLANN
/// result; they differ only where distances tie at the k-th place or float rounding reorders.
double
agreement(const hps::KnnTable& table, const std::vector<int>& flann)
{
  const std::size_t k = table.k;
  std::size_t same = 0;
  std::vector<int> a, b;
  for (std::size_t i = 0; i < table.size(); ++i) {
    a.assign(table.row(i), table.row(i) + k);
    b.clear();
    for (std::size_t c = 0; c < k + 1; ++c)
      if (flann[i * (k + 1) + c] != static_cast<int>(i))
        b.push_back(flann[i * (k + 1) + c]);
    b.resize(std::min(b.size(), k));
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    same += a == b;
  }
  return static_cast<double>(same) / static_cast<double>(table.size());
}

} // namespace

int
main(int argc, char** argv)
{
  try {
    const Args args = parse(argc, argv);
    std::ofstream csv = hps_bench::openCsv(
        args.csv, "method,order,points,k,threads,runs,build_s,query_s,total_s,total_min_s,"
                  "total_max_s,rows_agreeing");
    hps::generator::GeneratorOptions options;
    options.points = args.points;
    // Rounded to float, as a PCD file holds them: the core and the adapter then see the very
    // same coordinates.
    std::vector<Eigen::Vector3d> random_order;
    if (args.cloud.empty()) {
      random_order = hps::generator::generateModel(args.model, options).points.positions;
      for (Eigen::Vector3d& p : random_order)
        p = p.cast<float>().cast<double>();
    } else {
      pcl::PointCloud<pcl::PointXYZ> file;
      if (pcl::io::loadPCDFile(args.cloud, file) != 0)
        throw std::invalid_argument("cannot read " + args.cloud);
      for (const pcl::PointXYZ& p : file)
        if (pcl::isFinite(p))
          random_order.emplace_back(p.x, p.y, p.z);
    }
    std::vector<double> sort_times;
    std::vector<Eigen::Vector3d> morton_order;
    for (std::size_t r = 0; r < args.runs; ++r) {
      const Clock::time_point start = Clock::now();
      morton_order = mortonSorted(random_order);
      sort_times.push_back(since(start));
    }
    std::printf("hps_bench_knn: %s, %zu points, k = %zu, %d threads, median of %zu runs\n",
                args.cloud.empty() ? args.model.c_str() : args.cloud.c_str(),
                random_order.size(), args.k, args.threads, args.runs);
    std::printf("  Morton sort of the positions: %.3f s\n", median(sort_times));
    std::printf("  %-24s %-7s %9s %9s %9s %9s %9s %8s\n", "method", "order", "build s",
                "query s", "total s", "min s", "max s", "agree");

    for (const char* order : { "random", "morton" }) {
      const std::vector<Eigen::Vector3d>& positions =
          std::string(order) == "random" ? random_order : morton_order;
      const pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
      for (const Eigen::Vector3d& p : positions)
        cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                       static_cast<float>(p.z())));
      pcl::Indices indices(cloud->size());
      std::iota(indices.begin(), indices.end(), 0);

      hps::KnnTable core_table;
      std::vector<int> flann_sorted, flann_unsorted;
      struct Method
      {
        const char* name;
        std::function<Timing()> run;
        std::function<double()> agree;
      };
      const std::vector<Method> methods = {
        { "pcl_kdtree_flann",
          [&] { return flannKnn(cloud, args.k, args.threads, true, flann_sorted); },
          [&] { return agreement(core_table, flann_sorted); } },
        { "pcl_kdtree_flann_unsorted",
          [&] { return flannKnn(cloud, args.k, args.threads, false, flann_unsorted); },
          [&] { return agreement(core_table, flann_unsorted); } },
        { "core_rtree",
          [&] {
            const Clock::time_point start = Clock::now();
            core_table = hps::computeKnnTable(positions, args.k, args.threads);
            Timing t;
            t.total = since(start);
            return t;
          },
          [] { return 1.0; } },
        { "pcl_adapter",
          [&] {
            const Clock::time_point start = Clock::now();
            const hps::KnnTable table = hps::computeKnnTable<pcl::PointXYZ>(
                *cloud, indices, args.k, nullptr, args.threads);
            Timing t;
            t.total = since(start);
            // The adapter promises the core's table exactly (distances from float input).
            if (table.neighbours != core_table.neighbours)
              std::printf("  (the adapter's table differs from the core's: float input)\n");
            return t;
          },
          [] { return 1.0; } },
      };
      // The core first: the others are checked against its table.
      for (const std::size_t m :
           { std::size_t(2), std::size_t(0), std::size_t(1), std::size_t(3) }) {
        std::vector<double> build, query, total;
        for (std::size_t r = 0; r < args.runs; ++r) {
          const Timing t = methods[m].run();
          build.push_back(t.build);
          query.push_back(t.query);
          total.push_back(t.total);
        }
        const double agree = methods[m].agree();
        const auto [lo, hi] = std::minmax_element(total.begin(), total.end());
        std::printf("  %-24s %-7s %9s %9s %9.3f %9.3f %9.3f %8.4f\n", methods[m].name, order,
                    seconds(median(build)).c_str(), seconds(median(query)).c_str(),
                    median(total), *lo, *hi, agree);
        std::fflush(stdout);
        if (csv.is_open())
          csv << methods[m].name << ',' << order << ',' << args.points << ',' << args.k << ','
              << args.threads << ',' << args.runs << ',' << seconds(median(build), "") << ','
              << seconds(median(query), "") << ',' << median(total) << ',' << *lo << ',' << *hi
              << ',' << agree << '\n';
      }
    }
    // The two back ends as the pipeline and the class run them, on the same points.
    const hps::FramedCloud framed = hps::frameForProcessing(random_order);
    const pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
    for (const hps::PointIndex i : framed.input_index)
      cloud->push_back(pcl::PointXYZ(static_cast<float>(random_order[i].x()),
                                     static_cast<float>(random_order[i].y()),
                                     static_cast<float>(random_order[i].z())));
    pcl::Indices indices(cloud->size());
    std::iota(indices.begin(), indices.end(), 0);
    const hps::KnnTable in_frame = hps::computeKnnTable(framed.positions, args.k, args.threads);
    const hps::KnnTable in_input =
        hps::computeKnnTable<pcl::PointXYZ>(*cloud, indices, args.k, nullptr, args.threads);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < in_frame.size(); ++i)
      differ += !std::equal(in_frame.row(i), in_frame.row(i) + in_frame.k, in_input.row(i));
    std::printf("  the core's table in the frame against the adapter's in input units: %zu of "
                "%zu rows differ\n",
                differ, in_frame.size());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "[hps_bench_knn] %s\n", e.what());
    return 1;
  }
  return 0;
}
