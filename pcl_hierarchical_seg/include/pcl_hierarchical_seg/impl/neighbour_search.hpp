#pragma once

#include <pcl_hierarchical_seg/core/spatial_order.h>
#include <pcl_hierarchical_seg/neighbour_search.h>

#include <pcl/common/point_tests.h>
#include <pcl/point_types.h>
#include <pcl/search/search.h>

#include <algorithm>
#include <cstdint>
#include <exception>
#include <flann/flann.hpp>
#include <limits>
#include <omp.h>
#include <stdexcept>
#include <string>

namespace hps::detail {

/// Rows searched by one call of a block search: enough to keep a thread on one call for a
/// while, few enough that the block's results (rows x (k + 2) entries) stay in cache.
constexpr std::size_t kKnnBlockRows = 512;

/// Fills every row of `table`, visiting them in `query_order` on `threads` threads, a block
/// of consecutive queries at a time: `nearest_block(first, count, m, found, d2)` asks for the
/// m points nearest to each of the queries first .. first + count - 1 (query c is row
/// query_order[c], at `query_position(c)`), writing count x m entries, -1 where a query has
/// fewer; `nearest(c, m, found, d2)` asks the same for one query. `row_of(idx)` is the
/// table row of a returned point (-1: not in the table) and `position_of(idx)` its position.
/// Distances are recomputed in double and ranked by finishKnnRow, and a row whose k-th place
/// may tie with a point not returned is searched again, alone, with twice as many.
template <class NearestBlock, class Nearest, class QueryPosition, class RowOf, class PositionOf>
void
fillKnnRows(KnnTable& table, const std::vector<PointIndex>& query_order, int threads,
            const NearestBlock& nearest_block, const Nearest& nearest,
            const QueryPosition& query_position, const RowOf& row_of,
            const PositionOf& position_of)
{
  const std::size_t count = query_order.size();
  const std::ptrdiff_t blocks =
      static_cast<std::ptrdiff_t>((count + kKnnBlockRows - 1) / kKnnBlockRows);
  // Itself, k neighbours and one more to rule out a tie at the k-th place (k + 1 would
  // always need a second search).
  const std::size_t first_m = table.k + 2;
  std::exception_ptr failure;
#pragma omp parallel num_threads(threads > 0 ? threads : omp_get_max_threads())
  {
    pcl::Indices block_found, found;
    std::vector<float> block_d2, found_d2;
    std::vector<KnnCandidate> candidates;
    // One query's returned points, ranked: false when more may tie at the k-th place.
    const auto finish = [&](std::size_t c, const pcl::index_t* returned, std::size_t size,
                            std::size_t m) {
      const std::size_t i = query_order[c];
      const Eigen::Vector3d q = query_position(c);
      candidates.clear();
      std::size_t valid = 0;
      for (std::size_t e = 0; e < size; ++e) {
        if (returned[e] < 0)
          continue;
        ++valid;
        const std::int64_t r = row_of(returned[e]);
        if (r >= 0)
          candidates.emplace_back((position_of(returned[e]) - q).squaredNorm(),
                                  static_cast<PointIndex>(r));
      }
      // FLANN ranks by float distances: the margin covers their rounding.
      return finishKnnRow(static_cast<PointIndex>(i), candidates, table.k, valid < m, 1e-5,
                          table.neighbours.data() + i * table.k,
                          table.sq_distances.data() + i * table.k);
    };
#pragma omp for schedule(static)
    for (std::ptrdiff_t b = 0; b < blocks; ++b) {
      try {
        const std::size_t first = static_cast<std::size_t>(b) * kKnnBlockRows;
        const std::size_t rows = std::min(kKnnBlockRows, count - first);
        nearest_block(first, rows, first_m, block_found, block_d2);
        for (std::size_t c = first; c < first + rows; ++c) {
          if (finish(c, block_found.data() + (c - first) * first_m, first_m, first_m))
            continue;
          for (std::size_t m = 2 * first_m;; m *= 2) {
            found.clear();
            nearest(c, static_cast<int>(m), found, found_d2);
            if (finish(c, found.data(), found.size(), m))
              break;
          }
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

/// A block search made of one search per query, for searches that answer one at a time.
template <class Nearest>
auto
queryByQuery(const Nearest& nearest)
{
  // No distances: finishKnnRow measures the candidates again in double.
  return [&nearest](std::size_t first, std::size_t count, std::size_t m, pcl::Indices& found,
                    std::vector<float>& /* d2 */) {
    found.assign(count * m, -1);
    pcl::Indices one;
    std::vector<float> one_d2;
    for (std::size_t c = first; c < first + count; ++c) {
      one.clear();
      nearest(c, static_cast<int>(m), one, one_d2);
      std::copy(one.begin(), one.begin() + static_cast<std::ptrdiff_t>(std::min(m, one.size())),
                found.begin() + static_cast<std::ptrdiff_t>((c - first) * m));
    }
  };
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
    // The index PCL's KdTreeFLANN builds (one kd-tree, leaves of 15 points, L2 in float),
    // asked a block of queries at a time: PCL's nearestKSearch answers one point a call, and
    // each call opens FLANN's own OpenMP region, whose team barrier cost 3 million futex calls
    // on 1M points (the k-NN 3.0 s; a query block a call: 1.0 s, docs/SPEED.md). The same
    // tree over the same floats, exact (unlimited checks, eps 0): the same candidates.
    static_assert(sizeof(pcl::index_t) == sizeof(int), "FLANN answers in int indices");
    const ::flann::Matrix<float> data(&(*copy)[0].x, n, 3, sizeof(pcl::PointXYZ));
    ::flann::Index<::flann::L2_Simple<float>> index(data, ::flann::KDTreeSingleIndexParams(15));
    index.buildIndex();
    ::flann::SearchParams params(-1, 0.0f, false); // finishKnnRow ranks the candidates
    params.cores = 1;                              // the blocks run on our threads
    const auto nearest_block = [&](std::size_t first, std::size_t count, std::size_t m,
                                   pcl::Indices& found, std::vector<float>& d2) {
      found.assign(count * m, -1);
      d2.resize(count * m);
      const std::size_t asked = std::min(m, n); // FLANN fills at most as many as there are
      const ::flann::Matrix<float> queries(&(*copy)[first].x, count, 3, sizeof(pcl::PointXYZ));
      ::flann::Matrix<int> rows(found.data(), count, asked, m * sizeof(int));
      ::flann::Matrix<float> rows_d2(d2.data(), count, asked, m * sizeof(float));
      index.knnSearch(queries, rows, rows_d2, asked, params);
    };
    detail::fillKnnRows(
        table, query_order, threads, nearest_block,
        [&](std::size_t c, int m, pcl::Indices& found, std::vector<float>& d2) {
          nearest_block(c, 1, static_cast<std::size_t>(m), found, d2);
        },
        at, [&](pcl::index_t idx) { return static_cast<std::int64_t>(query_order[idx]); },
        [&](pcl::index_t idx) { return at(static_cast<std::size_t>(idx)); });
    return table;
  }
  const auto nearest = [&](std::size_t c, int m, pcl::Indices& found, std::vector<float>& d2) {
    search->nearestKSearch(cloud[indices[query_order[c]]], m, found, d2);
  };
  detail::fillKnnRows(
      table, query_order, threads, detail::queryByQuery(nearest), nearest,
      [&](std::size_t c) { return position(indices[query_order[c]]); },
      [&](pcl::index_t idx) { return row_of[idx]; }, position);
  return table;
}
