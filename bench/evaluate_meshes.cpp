// Segmentation of clouds sampled from the CAD meshes of the shared data (cad_meshes/: CGAL's
// OFF models and trimesh's STL parts; no labels). Each mesh is sampled uniformly by area
// (sampleMeshSurface, a fixed seed; STL read by PCL, io/mesh_io.h) and segmented at the
// defaults (runSegmentationPipeline). Without labels the tool reports what can be checked: the
// segments by type, the share of the points their own segment's primitive explains (within
// max(4 noise levels, 1e-3) of the diagonal), the fragments, and the time. The table of
// docs/REAL_DATA.md comes from here.
//
//   hps_eval_meshes [--data DIR] [--meshes fandisk.off,...] [--points N] [--seed S]
//                   [--facet-normals] [--write-clouds DIR] [--csv FILE] [--set NAME=VALUE]
//                   [--verbose]
#include <pcl_hierarchical_seg/core/hierarchical_clustering.h>
#include <pcl_hierarchical_seg/core/mesh_sampling.h>
#include <pcl_hierarchical_seg/core/segmentation_pipeline.h>
#include <pcl_hierarchical_seg/io/mesh_io.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_args.h"
#include "bench_settings.h"

namespace {

struct Args
{
  std::string data;
  std::vector<std::string> meshes;
  std::size_t points = 30000;
  std::uint64_t seed = 1;
  std::string write_clouds;
  std::string csv;
  bool verbose = false;
  bool facet_normals = false;
  hps::SegmentationParameters params;
};

void
printHelp()
{
  std::printf(
      "Usage: hps_eval_meshes [options]\n"
      "  --data DIR          the meshes (default %s)\n"
      "  --meshes A,B,...    only these files (default: every .off and .stl in DIR)\n"
      "  --points N          points sampled from each mesh (default 30000)\n"
      "  --seed S            the sampling's seed (default 1)\n"
      "  --write-clouds DIR  also write each sampled cloud as DIR/<mesh>.xyz\n"
      "  --csv FILE          one row per mesh\n"
      "  --set NAME=VALUE    any parameter of config/default.yaml (repeatable)\n"
      "  --facet-normals     give each point its triangle's normal (default: estimated)\n"
      "  --verbose           each segment's type, size and RMS\n",
      hps_bench::dataDir("cad_meshes").c_str());
}

std::string
lowerExtension(const std::string& name)
{
  std::string ext = std::filesystem::path(name).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

Args
parse(int argc, char** argv)
{
  Args a;
  a.data = hps_bench::dataDir("cad_meshes");
  hps_bench::ArgReader r(argc, argv);
  while (r.next()) {
    if (r.is("--data"))
      a.data = r.value();
    else if (r.is("--meshes"))
      a.meshes = hps_bench::splitList(r.value());
    else if (r.is("--points"))
      a.points = std::stoul(r.value());
    else if (r.is("--seed"))
      a.seed = std::stoull(r.value());
    else if (r.is("--write-clouds"))
      a.write_clouds = r.value();
    else if (r.is("--csv"))
      a.csv = r.value();
    else if (r.is("--set"))
      hps_bench::applySetting(a.params, r.value());
    else if (r.is("--verbose"))
      a.verbose = true;
    else if (r.is("--facet-normals"))
      a.facet_normals = true;
    else if (r.is("--help") || r.is("-h")) {
      printHelp();
      std::exit(0);
    } else
      r.unknown();
  }
  hps::validateParameters(a.params);
  if (a.meshes.empty() && std::filesystem::is_directory(a.data))
    for (const auto& entry : std::filesystem::directory_iterator(a.data)) {
      const std::string ext = lowerExtension(entry.path().string());
      if (ext == ".off" || ext == ".stl")
        a.meshes.push_back(entry.path().filename().string());
    }
  std::sort(a.meshes.begin(), a.meshes.end());
  if (a.meshes.empty())
    throw std::runtime_error("no .off or .stl meshes in " + a.data);
  return a;
}

/// Segments of each type, indexed by PrimitiveType; the last entry: segments without a fit.
std::array<int, hps::kPrimitiveTypeCount + 1>
countByType(const hps::Segmentation& seg)
{
  std::array<int, hps::kPrimitiveTypeCount + 1> count{};
  for (const hps::Segment& s : seg.segments)
    ++count[s.fit.ok() ? static_cast<std::size_t>(s.fit.type()) : hps::kPrimitiveTypeCount];
  return count;
}

/// "planes/spheres/cylinders/cones/tori", and the unfitted ones if any.
std::string
typeCounts(const std::array<int, hps::kPrimitiveTypeCount + 1>& count)
{
  std::string out;
  for (int t = 0; t < hps::kPrimitiveTypeCount; ++t)
    out += (t ? "/" : "") + std::to_string(count[static_cast<std::size_t>(t)]);
  if (count.back() > 0)
    out += " +" + std::to_string(count.back()) + " unfitted";
  return out;
}

} // namespace

int
main(int argc, char** argv)
{
  try {
    const Args args = parse(argc, argv);
    std::ofstream csv = hps_bench::openCsv(
        args.csv, "mesh,triangles,points,segments,planes,spheres,cylinders,cones,tori,"
                  "explained,fragments,noise_level,seconds");
    std::printf("%-18s %6s %7s %5s  %-16s %9s %9s %9s %6s\n", "mesh", "tris", "points", "segs",
                "P/S/C/K/T", "explained", "fragments", "noise", "sec");
    for (const std::string& name : args.meshes) {
      const std::string path = args.data + "/" + name;
      const hps::TriangleMesh mesh = hps::readTriangleMesh(path);
      std::vector<std::uint32_t> triangle_of;
      const std::vector<Eigen::Vector3d> points =
          hps::sampleMeshSurface(mesh, args.points, args.seed, &triangle_of);
      std::vector<Eigen::Vector3d> facet_normals; // the winding's side, only when asked for
      if (args.facet_normals)
        for (const std::uint32_t t : triangle_of) {
          const Eigen::Vector3i& tri = mesh.triangles[t];
          facet_normals.push_back((mesh.vertices[tri[1]] - mesh.vertices[tri[0]])
                                      .cross(mesh.vertices[tri[2]] - mesh.vertices[tri[0]])
                                      .normalized());
        }
      if (!args.write_clouds.empty()) {
        std::ofstream out(args.write_clouds + "/" +
                          std::filesystem::path(name).stem().string() + ".xyz");
        out.precision(9);
        for (const Eigen::Vector3d& p : points)
          out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
        if (!out)
          throw std::runtime_error("cannot write the cloud of " + name);
      }
      const auto t0 = std::chrono::steady_clock::now();
      const hps::PipelineResult r = hps::runSegmentationPipeline(
          points, args.params, args.facet_normals ? &facet_normals : nullptr);
      const double sec =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const hps::Segmentation& seg = r.segmentation;
      // Explained: within max(4 noise levels, 1e-3) of the diagonal of the own segment's
      // primitive (the primitives are in the input's units).
      const double diagonal = hps::boundingBoxDiagonal(points);
      const double tolerance = std::max(4.0 * r.geometry.noise_level, 1e-3) * diagonal;
      std::size_t explained = 0, fragments = 0;
      for (const hps::Segment& s : seg.segments) {
        if (s.points.size() * 1000 < points.size())
          fragments += s.points.size();
        if (!s.fit.ok())
          continue;
        const hps::PrimitiveEvaluator at(s.fit.primitive);
        for (const hps::PointIndex p : s.points)
          explained += at.distance(points[p]) <= tolerance;
      }
      const double n = static_cast<double>(points.size());
      const auto count = countByType(seg);
      std::printf("%-18s %6zu %7zu %5zu  %-16s %9.3f %9.3f %9.2e %6.2f\n", name.c_str(),
                  mesh.triangles.size(), points.size(), seg.segments.size(),
                  typeCounts(count).c_str(), explained / n, fragments / n,
                  r.geometry.noise_level, sec);
      if (args.verbose)
        for (std::size_t s = 0; s < seg.segments.size(); ++s)
          std::printf("    segment %3zu %-9s %6zu points  RMS %.2e of the diagonal\n", s,
                      seg.segments[s].fit.ok() ? hps::toString(seg.segments[s].fit.type())
                                               : "-",
                      seg.segments[s].points.size(), seg.segments[s].relative_rms);
      if (csv) {
        csv << name << ',' << mesh.triangles.size() << ',' << points.size() << ','
            << seg.segments.size();
        for (int t = 0; t < hps::kPrimitiveTypeCount; ++t)
          csv << ',' << count[static_cast<std::size_t>(t)];
        csv << ',' << explained / n << ',' << fragments / n << ',' << r.geometry.noise_level
            << ',' << sec << std::endl;
      }
      std::fflush(stdout);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hps_eval_meshes: %s\n", e.what());
    return 1;
  }
}
