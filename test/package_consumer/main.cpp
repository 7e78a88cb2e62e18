// Fits a plane to a PCL cloud with the installed core and prints its pcl::ModelCoefficients:
// what a user's first program does. Exits 1 if the plane is not the one sampled.
#include <pcl_hierarchical_seg/core/plane.h>
#include <pcl_hierarchical_seg/neighbour_search.h>
#include <pcl_hierarchical_seg/primitive_coefficients.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstdio>
#include <numeric>

int
main()
{
  // 2x - y + 2z = 3 sampled on a 20 x 20 grid: unit normal (2, -1, 2) / 3, d = -1.
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) {
      const float x = 0.1f * i, y = 0.1f * j;
      cloud.push_back(pcl::PointXYZ(x, y, (3.0f - 2.0f * x + y) / 2.0f));
    }

  hps::PointData data;
  for (const auto& p : cloud)
    data.positions.push_back(p.getVector3fMap().cast<double>());
  hps::Plane plane;
  if (hps::fitPlane(hps::PointSubset::all(data), plane) != hps::FitStatus::Ok) {
    std::fprintf(stderr, "consumer: fitPlane failed\n");
    return 1;
  }
  if (plane.d > 0) { // the fit's sign is free without normals; print the sampled one
    plane.normal = -plane.normal;
    plane.d = -plane.d;
  }
  const pcl::ModelCoefficients mc = hps::toModelCoefficients(hps::Primitive(plane));
  std::printf("plane coefficients:");
  for (float v : mc.values)
    std::printf(" %.4f", v);
  std::printf("\n");

  // The PCL adapter too (an explicit instantiation in the installed library).
  pcl::Indices indices(cloud.size());
  std::iota(indices.begin(), indices.end(), 0);
  const hps::KnnTable table = hps::computeKnnTable(cloud, indices, 8);
  std::printf("k-NN table: %zu points x %zu neighbours\n", table.size(), table.k);

  const float expected[4] = { 2.0f / 3, -1.0f / 3, 2.0f / 3, -1.0f };
  bool ok = mc.values.size() == 4 && table.size() == cloud.size() && table.k == 8;
  for (int c = 0; ok && c < 4; ++c)
    ok = std::abs(mc.values[c] - expected[c]) < 1e-4f;
  std::printf("%s\n", ok ? "consumer: OK" : "consumer: WRONG");
  return ok ? 0 : 1;
}
