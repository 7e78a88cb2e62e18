#pragma once

#include <pcl_hierarchical_seg/core/spatial_order.h>
#include <pcl_hierarchical_seg/neighbour_search.h>

#include <pcl/common/point_tests.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <cstdint>
#include <exception>
#include <limits>
#include <omp.h>
#include <stdexcept>
#include <string>

namespace hps::detail {

/// Fills every row of `table`, visiting them in `query_order` on `threads` threads:
/// `nearest(c, m, found, d2)` asks the search for the m points nearest to row
/// query_order[c]'s point, whose position is `query_position(c)`; `row_of(idx)` is
/// the table row of a returned point (-1: not in the table) and `position_of(idx)` its
/// position. Distances are recomputed in double and ranked by finishKnnRow, and a row whose
/// k-th place may tie with a point not returned is searched again with twice as many.
template <class Nearest, class QueryPosition, class RowOf, class PositionOf>
void
fillKnnRows(KnnTable& table, const std::vector<PointIndex>& query_order, int threads,
            const Nearest& nearest, const QueryPosition& query_position, const RowOf& row_of,
            const PositionOf& position_of)
{
  const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(query_order.size());
  std::exception_ptr failure;
#pragma omp parallel num_threads(threads > 0 ? threads : omp_get_max_threads())
  {
    pcl::Indices found;
    std::vector<float> found_d2;
    std::vector<KnnCandidate> candidates;
#pragma omp for schedule(static)
    for (std::ptrdiff_t cc = 0; cc < count; ++cc) {
      const std::size_t c = static_cast<std::size_t>(cc);
      try {
        const std::size_t i = query_order[c];
        const Eigen::Vector3d q = query_position(c);
        // Itself, k neighbours and one more to rule out a tie at the k-th place (k + 1 would
        // always need a second search).
        for (std::size_t m = table.k + 2;; m *= 2) {
          found.clear();
          nearest(c, static_cast<int>(m), found, found_d2);
          candidates.clear();
          for (const auto idx : found) {
            const std::int64_t r = row_of(idx);
            if (r >= 0)
              candidates.emplace_back((position_of(idx) - q).squaredNorm(),
                                      static_cast<PointIndex>(r));
          }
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
}

} // namespace hps::detail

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

  const auto position = [&cloud](pcl::index_t idx) {
    return Eigen::Vector3d(cloud[idx].x, cloud[idx].y, cloud[idx].z);
  };
  if (search && search->getInputCloud().get() != &cloud)
    throw std::invalid_argument(where + "the search is not bound to this cloud "
                                        "(call setInputCloud with it, or pass a null search)");

  // Rows are searched in Z-order: consecutive queries then walk the same branches of the
  // tree and the same points, which stay in cache (1M points, one thread: 8.6 -> 7.6 s,
  // docs/SPEED.md).
  std::vector<PointIndex> query_order;
  {
    std::vector<Eigen::Vector3d> row_positions(n);
    for (std::size_t i = 0; i < n; ++i)
      row_positions[i] = position(indices[i]);
    query_order = mortonOrder(row_positions);
  }
  if (!search) {
    // A private tree over a copy of the points in that order: a query's candidates then lie
    // near it in memory too, where in the cloud they are wherever its writer put them (1M
    // shuffled points: 3.80 -> 3.37 s, docs/SPEED.md). The copy's floats are the cloud's, so
    // the distances and the table are the same.
    pcl::PointCloud<pcl::PointXYZ>::Ptr copy(new pcl::PointCloud<pcl::PointXYZ>);
    copy->resize(n);
    for (std::size_t c = 0; c < n; ++c) {
      const PointT& p = cloud[indices[query_order[c]]];
      (*copy)[c] = pcl::PointXYZ(p.x, p.y, p.z);
    }
    const auto at = [&copy](std::size_t c) {
      const pcl::PointXYZ& p = (*copy)[c];
      return Eigen::Vector3d(p.x, p.y, p.z);
    };
    pcl::search::KdTree<pcl::PointXYZ> tree(false); // finishKnnRow ranks the candidates
    tree.setInputCloud(copy);
    detail::fillKnnRows(
        table, query_order, threads,
        [&](std::size_t c, int m, pcl::Indices& found, std::vector<float>& d2) {
          tree.nearestKSearch((*copy)[c], m, found, d2);
        },
        at, [&](pcl::index_t idx) { return static_cast<std::int64_t>(query_order[idx]); },
        [&](pcl::index_t idx) { return at(static_cast<std::size_t>(idx)); });
    return table;
  }
  detail::fillKnnRows(
      table, query_order, threads,
      [&](std::size_t c, int m, pcl::Indices& found, std::vector<float>& d2) {
        search->nearestKSearch(cloud[indices[query_order[c]]], m, found, d2);
      },
      [&](std::size_t c) { return position(indices[query_order[c]]); },
      [&](pcl::index_t idx) { return row_of[idx]; }, position);
  return table;
}
