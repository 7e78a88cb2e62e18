#pragma once

#include <pcl_hierarchical_seg/core/spatial_order.h>
#include <pcl_hierarchical_seg/neighbour_search.h>

#include <pcl/common/point_tests.h>
#include <pcl/search/kdtree.h>

#include <exception>
#include <limits>
#include <omp.h>
#include <stdexcept>
#include <string>

template <typename PointT>
hps::KnnTable
hps::computeKnnTable(const pcl::PointCloud<PointT>& cloud, const pcl::Indices& indices,
                     std::size_t k, typename pcl::search::Search<PointT>::Ptr search,
                     int threads)
{
  const std::string where = "[hps::computeKnnTable] ";
  const std::size_t n = indices.size();
  if (n == 0)
    throw std::invalid_argument(where + "no points: indices is empty");
  if (k == 0)
    throw std::invalid_argument(where + "k must be at least 1");
  if (n > std::numeric_limits<PointIndex>::max())
    throw std::invalid_argument(where + "more than 2^32 - 1 points");
  // Row of every cloud point, -1 when it is not indexed.
  std::vector<std::int64_t> row_of(cloud.size(), -1);
  for (std::size_t i = 0; i < n; ++i) {
    const auto idx = indices[i];
    if (idx < 0 || static_cast<std::size_t>(idx) >= cloud.size())
      throw std::invalid_argument(where + "index " + std::to_string(idx) + " is out of range");
    if (!pcl::isFinite(cloud[idx]))
      throw std::invalid_argument(where + "point " + std::to_string(idx) + " is not finite");
    if (row_of[idx] >= 0)
      throw std::invalid_argument(where + "index " + std::to_string(idx) + " is repeated");
    row_of[idx] = static_cast<std::int64_t>(i);
  }

  KnnTable table;
  table.point_count = n;
  table.k = std::min(k, n - 1);
  table.neighbours.resize(n * table.k);
  table.sq_distances.resize(n * table.k);
  if (table.k == 0)
    return table;

  if (!search) {
    search.reset(new pcl::search::KdTree<PointT>(true));
    // Non-owning: the tree lives only in this call.
    const typename pcl::PointCloud<PointT>::ConstPtr view(
        &cloud, [](const pcl::PointCloud<PointT>*) {});
    search->setInputCloud(view, pcl::IndicesConstPtr(new pcl::Indices(indices)));
  } else if (search->getInputCloud().get() != &cloud) {
    throw std::invalid_argument(where + "the search is not bound to this cloud "
                                        "(call setInputCloud with it, or pass a null search)");
  }

  const auto position = [&cloud](pcl::index_t idx) {
    return Eigen::Vector3d(cloud[idx].x, cloud[idx].y, cloud[idx].z);
  };
  // Rows are searched in Z-order: consecutive queries then walk the same branches of the
  // tree and the same points, which stay in cache (1M points, one thread: 8.6 -> 7.6 s,
  // docs/SPEED.md).
  std::vector<Eigen::Vector3d> row_positions(n);
  for (std::size_t i = 0; i < n; ++i)
    row_positions[i] = position(indices[i]);
  const std::vector<PointIndex> query_order = mortonOrder(row_positions);
  std::vector<Eigen::Vector3d>().swap(row_positions);
  const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(n);
  std::exception_ptr failure;
#pragma omp parallel num_threads(threads > 0 ? threads : omp_get_max_threads())
  {
    pcl::Indices found;
    std::vector<float> found_d2;
    std::vector<KnnCandidate> candidates;
#pragma omp for schedule(static)
    for (std::ptrdiff_t ii = 0; ii < count; ++ii) {
      const std::size_t i = query_order[static_cast<std::size_t>(ii)];
      try {
        const PointT& query = cloud[indices[i]];
        const Eigen::Vector3d q = position(indices[i]);
        // Itself, k neighbours and one more to rule out a tie at the k-th place (k + 1 would
        // always need a second search).
        for (std::size_t m = table.k + 2;; m *= 2) {
          found.clear();
          search->nearestKSearch(query, static_cast<int>(m), found, found_d2);
          candidates.clear();
          for (const auto idx : found)
            if (row_of[idx] >= 0)
              candidates.emplace_back((position(idx) - q).squaredNorm(),
                                      static_cast<PointIndex>(row_of[idx]));
          // FLANN ranks by float distances: the margin covers their rounding.
          if (finishKnnRow(static_cast<PointIndex>(i), candidates, table.k, found.size() < m,
                           1e-5, table.neighbours.data() + i * table.k,
                           table.sq_distances.data() + i * table.k))
            break;
        }
      } catch (...) {
        // No exception may leave an OpenMP region: keep the first, rethrow after it.
#pragma omp critical(hps_compute_knn_table_failure)
        if (!failure)
          failure = std::current_exception();
      }
    }
  }
  if (failure)
    std::rethrow_exception(failure);
  return table;
}
