#pragma once
/// \file neighbour_search.h
/// \brief The k-NN table of a PCL cloud (core/neighbour_graph.h) from a pcl::search::Search,
/// queried in parallel; the same table, ties included, as the core's brute-force oracle.

#include <pcl_hierarchical_seg/core/neighbour_graph.h>

#include <pcl/point_cloud.h>
#include <pcl/search/search.h>
#include <pcl/types.h>

#include <cstddef>

namespace hps {

/// k-NN table of the points `indices` of `cloud`.
///
/// Row i of the table is the point cloud[indices[i]], and the table's neighbour entries are
/// ROW numbers (0 .. indices.size() - 1), not cloud indices: map back with indices[row].
/// Distances are recomputed in double from the float coordinates (exact), ranked, and ties
/// broken by row, so the table does not depend on the search structure, its float rounding
/// or the number of threads.
///
/// \param cloud the cloud (any number of points, NaNs allowed outside `indices`).
/// \param indices the points to use, in row order: finite, distinct, in range (e.g. from
///        pcl::removeNaNFromPointCloud). pcl::Indices is std::vector<int> in PCL's default
///        build.
/// \param k neighbours per row, self excluded (>= 1); clamped to indices.size() - 1.
/// \param search null: a private FLANN index, the one pcl::KdTreeFLANN builds, over a copy of
///        the indexed points in Z-order (the queries run in that order too, so their
///        candidates lie near them in memory) and asked a block of queries a call (PCL's
///        interface asks one; the same table, its stage 3.0 -> 1.2 s at 1M points). Otherwise a
///        search whose input cloud is already `cloud` (the very object: getInputCloud().get()
///        == &cloud), over any indices; results outside `indices` are skipped, and it must
///        contain all of them. Its queries must be safe to run concurrently (true of PCL's
///        KdTree, as NormalEstimationOMP relies on).
/// \param threads OpenMP threads; <= 0 means omp_get_max_threads().
/// \throws std::invalid_argument for empty indices, k == 0, an index out of range, repeated
///         or pointing at a non-finite point, a search bound to another cloud, or a search that
///         does not hold all the indexed points.
template <typename PointT>
KnnTable
computeKnnTable(const pcl::PointCloud<PointT>& cloud, const pcl::Indices& indices,
                std::size_t k, typename pcl::search::Search<PointT>::Ptr search = nullptr,
                int threads = 0);

} // namespace hps

#ifdef PCL_NO_PRECOMPILE
#include <pcl_hierarchical_seg/impl/neighbour_search.hpp>
#endif
