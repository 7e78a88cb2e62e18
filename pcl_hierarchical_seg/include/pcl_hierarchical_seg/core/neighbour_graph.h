#pragma once
/// \file neighbour_graph.h
/// \brief The k-nearest-neighbour table of a cloud, the symmetric connectivity graph U built
/// from it (paper section 2.1 and Algorithm 1), its connected components and minimum spanning
/// forests.
///
/// The table is computed once, with the largest k any stage needs (k = 20..40 for normals and
/// curvatures), and every stage reads the prefix of columns it wants: U uses the first 10.
/// Everything is stored flat (CSR); nothing allocates per point.

#include <pcl_hierarchical_seg/core/point_subset.h>

#include <Eigen/Core>

#include <cstddef>
#include <functional>
#include <utility>
#include <vector>

namespace hps {

/// The k nearest neighbours of every point of a cloud of N points, self excluded.
///
/// Row i lists the neighbours of point i by increasing distance; equal distances are ordered
/// by increasing index, and a tie at the k-th place is resolved the same way (the points at
/// the k-th distance with the smallest indices are kept), so the table is a function of the
/// positions alone, whatever the search structure or the number of threads. Distances are
/// compared in double before they are stored as float ("equal" means equal in double: exact
/// for float input coordinates, whose squared differences double represents exactly).
/// Duplicate points are neighbours of each other at distance 0; a point is never its own
/// neighbour.
struct KnnTable
{
  /// Columns per row. A cloud with N <= k requested gets k = N - 1 (every other point).
  std::size_t k = 0;
  /// Number of points N (rows).
  std::size_t point_count = 0;
  /// N * k neighbour indices, row-major: row i is [i * k, (i + 1) * k).
  std::vector<PointIndex> neighbours;
  /// N * k squared Euclidean distances (length^2), aligned with `neighbours`.
  std::vector<float> sq_distances;

  std::size_t
  size() const
  {
    return point_count;
  }
  /// The k neighbour indices of point i.
  const PointIndex*
  row(std::size_t i) const
  {
    return neighbours.data() + i * k;
  }
  /// The k squared distances of point i.
  const float*
  sqDistanceRow(std::size_t i) const
  {
    return sq_distances.data() + i * k;
  }
  /// True when every row lists all other points (N - 1 <= the k asked for).
  bool
  isComplete() const
  {
    return k + 1 >= point_count;
  }
  /// How many columns a stage asking for `wanted` neighbours reads: `wanted`, or k when the
  /// table is complete and k < wanted (a tiny cloud). Throws std::invalid_argument when
  /// wanted == 0, or when wanted > k on a table that is not complete (the table was computed
  /// with too small a k: compute it with the largest k needed).
  std::size_t
  columnsFor(std::size_t wanted) const;
};

/// Same columns, rows, neighbours and distances.
inline bool
operator==(const KnnTable& a, const KnnTable& b)
{
  return a.k == b.k && a.point_count == b.point_count && a.neighbours == b.neighbours &&
         a.sq_distances == b.sq_distances;
}

/// Brute-force k-NN table in O(N^2 k): the oracle for the fast paths, and fine for a few
/// thousand points.
/// \param positions N points (length units), finite.
/// \param k neighbours per point (>= 1); clamped to N - 1 for tiny clouds.
/// \throws std::invalid_argument on an empty cloud, k == 0 or a non-finite position.
KnnTable
bruteForceKnnTable(const std::vector<Eigen::Vector3d>& positions, std::size_t k);

/// k-NN table from a Boost.Geometry R-tree (packed bulk load), without PCL: what the core's
/// tests and tools use. Same result as bruteForceKnnTable. Queries run in parallel.
/// \param positions N points (length units), finite.
/// \param k neighbours per point (>= 1); clamped to N - 1 for tiny clouds.
/// \param threads OpenMP threads; <= 0 means omp_get_max_threads().
/// \throws std::invalid_argument on an empty cloud, k == 0 or a non-finite position.
KnnTable
computeKnnTable(const std::vector<Eigen::Vector3d>& positions, std::size_t k, int threads = 0);

/// One candidate neighbour of a query: (squared distance in length^2, point index).
using KnnCandidate = std::pair<double, PointIndex>;

/// Turns the raw result of one k-NN query into a table row; shared by every search back end so
/// that all of them break ties alike. The back end asks its structure for the `m` nearest
/// points (m >= k + 1 at first), passes them here (any order; the query point itself and
/// points the caller cannot map may be present or absent), and gets back whether the row is
/// final. When it is not (several points tie at the k-th distance and some of them may not
/// have been returned), it must query again with a larger m, e.g. 2 m.
/// \param self the query's own index (dropped from the candidates).
/// \param candidates the returned points; sorted and filtered in place.
/// \param k the table's column count.
/// \param returned_all true when the structure returned every point it has (m >= its size).
/// \param relative_margin how much farther than the k-th distance the farthest candidate must
///        be for the row to be final: 0 for exact double distances, ~1e-5 when the structure
///        ranks by float distances (FLANN) while the candidates carry double ones.
/// \param out_indices, out_sq_distances the row (k entries each), written when returning true.
/// \return true when the row is final.
bool
finishKnnRow(PointIndex self, std::vector<KnnCandidate>& candidates, std::size_t k,
             bool returned_all, double relative_margin, PointIndex* out_indices,
             float* out_sq_distances);

/// Checks a table computed elsewhere against its invariants (sizes, ranges, no self, rows
/// sorted by distance). Throws std::invalid_argument saying what is wrong.
void
validateKnnTable(const KnnTable& table);

/// The input check every per-point stage shares: throws std::invalid_argument, prefixed with
/// `caller`, when `table` was not computed for `positions` (a different point count) or a
/// position is not finite.
void
requireTableOf(const KnnTable& table, const std::vector<Eigen::Vector3d>& positions,
               const char* caller);

/// The normal check the stages that read normals share: throws std::invalid_argument, prefixed
/// with `caller`, unless `normals` has `count` entries, all finite and non-zero.
void
requireNormals(const std::vector<Eigen::Vector3d>& normals, std::size_t count,
               const char* caller);

/// Runs body(i) for i in [0, n) with `#pragma omp parallel for schedule(static)` on `threads`
/// threads (<= 0: omp_get_max_threads()), and returns how many calls returned true (e.g. the
/// degenerate points). body must only write the state of point i.
std::size_t
countInParallel(std::size_t n, int threads, const std::function<bool(std::size_t)>& body);

/// A symmetric graph over N points in compressed sparse row form: the neighbours of point i are
/// targets[offsets[i] .. offsets[i + 1]), sorted ascending, without duplicates or self loops.
/// Each undirected edge {i, j} is stored as the two arcs i -> j and j -> i.
struct NeighbourGraph
{
  std::vector<std::size_t> offsets; ///< N + 1 entries, offsets[0] = 0
  std::vector<PointIndex> targets;  ///< offsets[N] arc targets

  std::size_t
  size() const
  {
    return offsets.empty() ? 0 : offsets.size() - 1;
  }
  /// Number of arcs (twice the number of undirected edges).
  std::size_t
  arcCount() const
  {
    return targets.size();
  }
  std::size_t
  degree(std::size_t i) const
  {
    return offsets[i + 1] - offsets[i];
  }
  const PointIndex*
  begin(std::size_t i) const
  {
    return targets.data() + offsets[i];
  }
  const PointIndex*
  end(std::size_t i) const
  {
    return targets.data() + offsets[i + 1];
  }
  /// The arc index of i -> j (binary search), or arcCount() when i and j are not adjacent.
  std::size_t
  findArc(std::size_t i, std::size_t j) const;
};

/// The symmetric k-NN graph U of the paper: an edge {i, j} when j is among the first `k_graph`
/// neighbours of i or i among those of j (paper: k = 10).
/// \param table the k-NN table; only its first k_graph columns are read.
/// \param k_graph neighbours per point (>= 1; see KnnTable::columnsFor for tiny clouds).
NeighbourGraph
symmetricKnnGraph(const KnnTable& table, std::size_t k_graph);

/// The median over the rows of the distance to the k-th neighbour (the k-th column, or the
/// last for a table with fewer): the sampling scale a cloud's point spacing is measured by.
/// 0 for an empty table.
double
medianNeighbourDistance(const KnnTable& table, std::size_t k);

/// Connected components of a symmetric graph (Boost.Graph connected_components).
/// \param graph the graph (N vertices).
/// \param component out: N labels in [0, count); components are numbered in the order of
///        their smallest point index, so labels do not depend on the search structure.
/// \return count, the number of components (0 for an empty graph).
std::size_t
connectedComponents(const NeighbourGraph& graph, std::vector<PointIndex>& component);

/// A minimum spanning forest of a symmetric weighted graph (Kruskal: edges sorted by weight,
/// ties by their ends; Boost's disjoint sets): one tree per connected component.
/// \param graph the graph (N vertices).
/// \param arc_weights arcCount() weights; the weight of i -> j must equal that of j -> i (only
///        the arc with i < j is read). Finite.
/// \return the forest's edges as (i, j) pairs with i < j, N - (number of components) of them,
///         in the order Kruskal accepted them (non-decreasing weight).
/// \param threads for the sort of the edges (<= 0: omp_get_max_threads()); the forest is the
///        same for any count.
/// \throws std::invalid_argument when arc_weights has the wrong size or a non-finite entry.
std::vector<std::pair<PointIndex, PointIndex>>
minimumSpanningForest(const NeighbourGraph& graph, const std::vector<double>& arc_weights,
                      int threads = 0);

} // namespace hps
