// Boost.Geometry 1.74 still includes a header Boost itself deprecated (a #pragma message).
#define BOOST_ALLOW_DEPRECATED_HEADERS
#include <pcl_hierarchical_seg/core/neighbour_graph.h>
#include <pcl_hierarchical_seg/core/parallel_sort.h>

#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <boost/graph/connected_components.hpp>
#include <boost/graph/graph_traits.hpp>
#include <boost/iterator/counting_iterator.hpp>
#include <boost/iterator/iterator_facade.hpp>
#include <boost/pending/disjoint_sets.hpp>
#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <omp.h>
#include <stdexcept>
#include <string>
#include <tuple>

namespace hps {

// ---------------------------------------------------------------------------------------
// NeighbourGraph as a Boost.Graph undirected graph (IncidenceGraph, VertexListGraph) without
// copying it, for connected_components: an edge is an arc of the CSR; out_edges(v) are the
// arcs of row v.
namespace graph_adaptor {

struct Edge
{
  std::size_t source;
  std::size_t target;
  bool
  operator==(const Edge& o) const
  {
    return std::minmax(source, target) == std::minmax(o.source, o.target);
  }
  bool
  operator!=(const Edge& o) const
  {
    return !(*this == o);
  }
};

/// Walks the arcs [arc, end) of one row.
class ArcIterator
  : public boost::iterator_facade<ArcIterator, Edge, boost::forward_traversal_tag, Edge>
{
public:
  ArcIterator() = default;
  ArcIterator(const NeighbourGraph* g, std::size_t vertex, std::size_t arc) :
    g_(g), vertex_(vertex), arc_(arc)
  {}

private:
  friend class boost::iterator_core_access;
  void
  increment()
  {
    ++arc_;
  }
  bool
  equal(const ArcIterator& o) const
  {
    return arc_ == o.arc_;
  }
  Edge
  dereference() const
  {
    return { vertex_, g_->targets[arc_] };
  }

  const NeighbourGraph* g_ = nullptr;
  std::size_t vertex_ = 0;
  std::size_t arc_ = 0;
};

} // namespace graph_adaptor
} // namespace hps

namespace boost {
template <>
struct graph_traits<hps::NeighbourGraph>
{
  using vertex_descriptor = std::size_t;
  using edge_descriptor = hps::graph_adaptor::Edge;
  using directed_category = undirected_tag;
  using edge_parallel_category = disallow_parallel_edge_tag;
  struct traversal_category : incidence_graph_tag, vertex_list_graph_tag
  {
  };
  using out_edge_iterator = hps::graph_adaptor::ArcIterator;
  using vertex_iterator = counting_iterator<std::size_t>;
  using degree_size_type = std::size_t;
  using vertices_size_type = std::size_t;
  using in_edge_iterator = void;
  using adjacency_iterator = void;
  static vertex_descriptor
  null_vertex()
  {
    return std::numeric_limits<std::size_t>::max();
  }
};
} // namespace boost

namespace hps {

// Found by argument-dependent lookup from the Boost.Graph algorithms.
using GraphTraits = boost::graph_traits<NeighbourGraph>;
inline std::pair<GraphTraits::out_edge_iterator, GraphTraits::out_edge_iterator>
out_edges(std::size_t v, const NeighbourGraph& g)
{
  return { { &g, v, g.offsets[v] }, { &g, v, g.offsets[v + 1] } };
}
inline std::size_t
out_degree(std::size_t v, const NeighbourGraph& g)
{
  return g.degree(v);
}
inline std::size_t
source(const graph_adaptor::Edge& e, const NeighbourGraph&)
{
  return e.source;
}
inline std::size_t
target(const graph_adaptor::Edge& e, const NeighbourGraph&)
{
  return e.target;
}
inline std::pair<GraphTraits::vertex_iterator, GraphTraits::vertex_iterator>
vertices(const NeighbourGraph& g)
{
  return { GraphTraits::vertex_iterator(0), GraphTraits::vertex_iterator(g.size()) };
}
inline std::size_t
num_vertices(const NeighbourGraph& g)
{
  return g.size();
}

// ---------------------------------------------------------------------------------------
// k-NN table

namespace {

std::string
where(const char* function)
{
  return std::string("[hps::") + function + "] ";
}

/// Effective column count for a cloud of n points asking for k; throws on misuse.
std::size_t
effectiveK(const char* function, std::size_t n, std::size_t k)
{
  if (n == 0)
    throw std::invalid_argument(where(function) + "the cloud is empty");
  if (k == 0)
    throw std::invalid_argument(where(function) + "k must be at least 1");
  if (n > std::numeric_limits<PointIndex>::max())
    throw std::invalid_argument(where(function) + "more than 2^32 - 1 points");
  return std::min(k, n - 1);
}

void
requireFinite(const char* function, const std::vector<Eigen::Vector3d>& positions)
{
  for (std::size_t i = 0; i < positions.size(); ++i)
    if (!positions[i].allFinite())
      throw std::invalid_argument(where(function) + "position " + std::to_string(i) +
                                  " is not finite");
}

KnnTable
emptyTable(std::size_t n, std::size_t k)
{
  KnnTable table;
  table.k = k;
  table.point_count = n;
  table.neighbours.resize(n * k);
  table.sq_distances.resize(n * k);
  return table;
}

} // namespace

std::size_t
KnnTable::columnsFor(std::size_t wanted) const
{
  if (wanted == 0)
    throw std::invalid_argument(where("KnnTable::columnsFor") + "0 neighbours asked for");
  if (wanted <= k)
    return wanted;
  if (isComplete())
    return k;
  throw std::invalid_argument(where("KnnTable::columnsFor") + "the table has " +
                              std::to_string(k) + " columns and " + std::to_string(wanted) +
                              " are asked for: compute it with the largest k needed");
}

bool
finishKnnRow(PointIndex self, std::vector<KnnCandidate>& candidates, std::size_t k,
             bool returned_all, double relative_margin, PointIndex* out_indices,
             float* out_sq_distances)
{
  candidates.erase(std::remove_if(candidates.begin(), candidates.end(),
                                  [self](const KnnCandidate& c) { return c.second == self; }),
                   candidates.end());
  if (candidates.size() < k) {
    if (returned_all)
      throw std::invalid_argument(where("finishKnnRow") + "the search returned " +
                                  std::to_string(candidates.size()) + " other points, " +
                                  std::to_string(k) +
                                  " needed: is it bound to all the points of the table?");
    return false;
  }
  if (k == 0)
    return true;
  // (distance, index) lexicographic order: the tie-break by index.
  std::partial_sort(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(k),
                    candidates.end());
  if (!returned_all) {
    // Every point the structure did not return is at least as far as the farthest one it did;
    // when that one is strictly beyond the k-th distance, no point tying with the k-th can be
    // missing.
    const double kth = candidates[k - 1].first;
    double farthest = -1;
    for (std::size_t c = k; c < candidates.size(); ++c)
      farthest = std::max(farthest, candidates[c].first);
    if (!(farthest > kth * (1 + relative_margin)))
      return false;
  }
  for (std::size_t c = 0; c < k; ++c) {
    out_indices[c] = candidates[c].second;
    out_sq_distances[c] = static_cast<float>(candidates[c].first);
  }
  return true;
}

KnnTable
bruteForceKnnTable(const std::vector<Eigen::Vector3d>& positions, std::size_t k)
{
  const std::size_t n = positions.size();
  k = effectiveK("bruteForceKnnTable", n, k);
  requireFinite("bruteForceKnnTable", positions);
  KnnTable table = emptyTable(n, k);
  std::vector<KnnCandidate> candidates;
  candidates.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    candidates.clear();
    for (std::size_t j = 0; j < n; ++j)
      candidates.emplace_back((positions[j] - positions[i]).squaredNorm(),
                              static_cast<PointIndex>(j));
    finishKnnRow(static_cast<PointIndex>(i), candidates, k, true, 0.0,
                 table.neighbours.data() + i * k, table.sq_distances.data() + i * k);
  }
  return table;
}

KnnTable
computeKnnTable(const std::vector<Eigen::Vector3d>& positions, std::size_t k, int threads)
{
  namespace bg = boost::geometry;
  namespace bgi = boost::geometry::index;
  using BPoint = bg::model::point<double, 3, bg::cs::cartesian>;
  using Value = std::pair<BPoint, PointIndex>;

  const std::size_t n = positions.size();
  k = effectiveK("computeKnnTable", n, k);
  requireFinite("computeKnnTable", positions);
  KnnTable table = emptyTable(n, k);
  if (k == 0)
    return table;

  std::vector<Value> values(n);
  for (std::size_t i = 0; i < n; ++i)
    values[i] = { BPoint(positions[i].x(), positions[i].y(), positions[i].z()),
                  static_cast<PointIndex>(i) };
  // The range constructor bulk-loads with the packing algorithm (deterministic, balanced).
  const bgi::rtree<Value, bgi::rstar<16>> tree(values.begin(), values.end());

  const int thread_count = threads > 0 ? threads : omp_get_max_threads();
  const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel num_threads(thread_count)
  {
    std::vector<Value> found;
    std::vector<KnnCandidate> candidates;
    found.reserve(2 * (k + 1));
    candidates.reserve(2 * (k + 1));
#pragma omp for schedule(static)
    for (std::ptrdiff_t ii = 0; ii < count; ++ii) {
      const std::size_t i = static_cast<std::size_t>(ii);
      const BPoint query(positions[i].x(), positions[i].y(), positions[i].z());
      // The point itself, its k neighbours and one more: finishKnnRow needs a returned point
      // beyond the k-th to know that no tie with it is missing (with k + 1, every row would
      // be searched twice).
      for (std::size_t m = std::min(k + 2, n);; m = std::min(2 * m, n)) {
        found.clear();
        tree.query(bgi::nearest(query, static_cast<unsigned>(m)), std::back_inserter(found));
        candidates.clear();
        for (const Value& v : found)
          candidates.emplace_back((positions[v.second] - positions[i]).squaredNorm(), v.second);
        if (finishKnnRow(static_cast<PointIndex>(i), candidates, k, m >= n, 0.0,
                         table.neighbours.data() + i * k, table.sq_distances.data() + i * k))
          break;
      }
    }
  }
  return table;
}

void
validateKnnTable(const KnnTable& table)
{
  const auto fail = [](const std::string& why) {
    throw std::invalid_argument(where("validateKnnTable") + why);
  };
  const std::size_t n = table.point_count, k = table.k;
  if (table.neighbours.size() != n * k || table.sq_distances.size() != n * k)
    fail("neighbours and sq_distances must have point_count * k entries");
  if (n > 0 && k > n - 1)
    fail("k = " + std::to_string(k) + " exceeds point_count - 1");
  for (std::size_t i = 0; i < n; ++i) {
    const PointIndex* row = table.row(i);
    const float* d = table.sqDistanceRow(i);
    for (std::size_t c = 0; c < k; ++c) {
      if (row[c] >= n || row[c] == i)
        fail("row " + std::to_string(i) + " has an invalid neighbour " +
             std::to_string(row[c]));
      if (!(d[c] >= 0) || !std::isfinite(d[c]))
        fail("row " + std::to_string(i) + " has an invalid distance");
      // The order is decided on double distances, which float storage may make equal, so
      // the index order of equal stored distances is not checked.
      if (c > 0 && d[c] < d[c - 1])
        fail("row " + std::to_string(i) + " is not sorted by distance");
    }
  }
}

void
requireTableOf(const KnnTable& table, const std::vector<Eigen::Vector3d>& positions,
               const char* caller)
{
  if (table.point_count != positions.size() ||
      table.neighbours.size() != table.k * table.point_count)
    throw std::invalid_argument(where(caller) + "the k-NN table has " +
                                std::to_string(table.point_count) + " rows for " +
                                std::to_string(positions.size()) + " points");
  requireFinite(caller, positions);
}

void
requireNormals(const std::vector<Eigen::Vector3d>& normals, std::size_t count,
               const char* caller)
{
  if (normals.size() != count)
    throw std::invalid_argument(where(caller) + std::to_string(normals.size()) +
                                " normals for " + std::to_string(count) + " points");
  for (std::size_t i = 0; i < count; ++i)
    if (!normals[i].allFinite() || !(normals[i].squaredNorm() > 0))
      throw std::invalid_argument(where(caller) + "normal " + std::to_string(i) +
                                  " is zero or not finite");
}

std::size_t
countInParallel(std::size_t n, int threads, const std::function<bool(std::size_t)>& body)
{
  std::size_t counted = 0;
  const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) reduction(+ : counted)                             \
    num_threads(threads > 0 ? threads : omp_get_max_threads())
  for (std::ptrdiff_t i = 0; i < count; ++i)
    counted += body(static_cast<std::size_t>(i)) ? 1 : 0;
  return counted;
}

// ---------------------------------------------------------------------------------------
// The symmetric graph

std::size_t
NeighbourGraph::findArc(std::size_t i, std::size_t j) const
{
  const PointIndex* first = begin(i);
  const PointIndex* last = end(i);
  const PointIndex* it = std::lower_bound(first, last, static_cast<PointIndex>(j));
  if (it == last || *it != j)
    return arcCount();
  return static_cast<std::size_t>(it - targets.data());
}

double
medianNeighbourDistance(const KnnTable& table, std::size_t k)
{
  const std::size_t n = table.point_count;
  if (n == 0 || table.k == 0)
    return 0;
  const std::size_t col = table.columnsFor(k) - 1;
  std::vector<double> d(n);
  for (std::size_t i = 0; i < n; ++i)
    d[i] = std::sqrt(static_cast<double>(table.sqDistanceRow(i)[col]));
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(n / 2), d.end());
  return d[n / 2];
}

NeighbourGraph
symmetricKnnGraph(const KnnTable& table, std::size_t k_graph)
{
  const std::size_t n = table.point_count;
  NeighbourGraph graph;
  graph.offsets.assign(n + 1, 0);
  if (n == 0)
    return graph;
  const std::size_t kg = table.columnsFor(k_graph);
  // Every arc of the table in both directions, with duplicates, grouped by source...
  std::vector<std::size_t> start(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    start[i + 1] += kg;
    for (std::size_t c = 0; c < kg; ++c)
      ++start[table.row(i)[c] + 1];
  }
  for (std::size_t i = 0; i < n; ++i)
    start[i + 1] += start[i];
  std::vector<PointIndex> raw(start[n]);
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t c = 0; c < kg; ++c) {
      const PointIndex j = table.row(i)[c];
      raw[fill[i]++] = j;
      raw[fill[j]++] = static_cast<PointIndex>(i);
    }
  // ... then each row sorted and deduplicated in place (rows are independent).
  std::vector<std::size_t> unique_count(n);
  const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t ii = 0; ii < count; ++ii) {
    const std::size_t i = static_cast<std::size_t>(ii);
    PointIndex* first = raw.data() + start[i];
    PointIndex* last = raw.data() + start[i + 1];
    std::sort(first, last);
    unique_count[i] = static_cast<std::size_t>(std::unique(first, last) - first);
  }
  for (std::size_t i = 0; i < n; ++i)
    graph.offsets[i + 1] = graph.offsets[i] + unique_count[i];
  graph.targets.resize(graph.offsets[n]);
  for (std::size_t i = 0; i < n; ++i)
    std::copy_n(raw.begin() + static_cast<std::ptrdiff_t>(start[i]), unique_count[i],
                graph.targets.begin() + static_cast<std::ptrdiff_t>(graph.offsets[i]));
  return graph;
}

std::size_t
connectedComponents(const NeighbourGraph& graph, std::vector<PointIndex>& component)
{
  const std::size_t n = graph.size();
  component.assign(n, 0);
  if (n == 0)
    return 0;
  std::vector<boost::default_color_type> colour(n);
  const boost::identity_property_map index;
  // Depth-first search visits the vertices in index order, so component c is the one holding
  // the smallest index not in components 0 .. c-1.
  return boost::connected_components(
      graph, boost::make_iterator_property_map(component.begin(), index),
      boost::color_map(boost::make_iterator_property_map(colour.begin(), index)));
}

std::vector<std::pair<PointIndex, PointIndex>>
minimumSpanningForest(const NeighbourGraph& graph, const std::vector<double>& arc_weights,
                      int threads)
{
  if (arc_weights.size() != graph.arcCount())
    throw std::invalid_argument(where("minimumSpanningForest") + "arc_weights has " +
                                std::to_string(arc_weights.size()) + " entries for " +
                                std::to_string(graph.arcCount()) + " arcs");
  for (double w : arc_weights)
    if (!std::isfinite(w))
      throw std::invalid_argument(where("minimumSpanningForest") + "a weight is not finite");
  const std::size_t n = graph.size();
  std::vector<std::pair<PointIndex, PointIndex>> forest;
  if (n == 0)
    return forest;
  forest.reserve(n - 1);
  // Kruskal's rule with the edges sorted once (by weight, then by their ends: the same input
  // gives the same forest) and Boost's disjoint sets. Boost.Graph's
  // kruskal_minimum_spanning_tree keeps every edge in a binary heap instead, which is what
  // made the normal orientation cost 7.6 s at 1M points (docs/SPEED.md).
  struct WeightedEdge
  {
    double weight;
    PointIndex source, target;
  };
  std::vector<WeightedEdge> sorted;
  sorted.reserve(graph.arcCount() / 2);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t a = graph.offsets[i]; a < graph.offsets[i + 1]; ++a)
      if (graph.targets[a] > i)
        sorted.push_back({ arc_weights[a], static_cast<PointIndex>(i), graph.targets[a] });
  // Two edges never compare equal (their ends differ), so both cores may sort them: 0.54 ->
  // 0.28 s for the 5.7M edges of 1M points, the same forest.
  sortInParallel(
      sorted.begin(), sorted.end(),
      [](const WeightedEdge& x, const WeightedEdge& y) {
        return std::tie(x.weight, x.source, x.target) < std::tie(y.weight, y.source, y.target);
      },
      threads);
  std::vector<std::size_t> rank(n), parent(n);
  boost::disjoint_sets<std::size_t*, std::size_t*> sets(rank.data(), parent.data());
  for (std::size_t v = 0; v < n; ++v)
    sets.make_set(v);
  for (const WeightedEdge& e : sorted) {
    const std::size_t a = sets.find_set(e.source), b = sets.find_set(e.target);
    if (a == b)
      continue;
    sets.link(a, b);
    forest.emplace_back(e.source, e.target);
    if (forest.size() + 1 == n)
      break; // a spanning tree: nothing more can join
  }
  return forest;
}

} // namespace hps
