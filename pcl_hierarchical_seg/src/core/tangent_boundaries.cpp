#include <pcl_hierarchical_seg/core/cluster_statistics.h>
#include <pcl_hierarchical_seg/core/tangent_boundaries.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace hps {

namespace {

// A point's part in the pair at hand: in its band, or next to the band outside it (a seed).
enum Mark : char
{
  kOutside = 0,
  kInBand = 1,
  kSeed = 2
};

/// Graph arcs from the sources to every marked point (band or seed), through marked points.
void
hopsFrom(const NeighbourGraph& graph, const std::vector<PointIndex>& sources,
         const std::vector<char>& mark, std::vector<int>& hops, std::vector<PointIndex>& queue)
{
  queue.clear();
  for (const PointIndex s : sources) {
    hops[s] = 0;
    queue.push_back(s);
  }
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const PointIndex p = queue[head];
    for (const PointIndex* q = graph.begin(p); q != graph.end(p); ++q)
      if (mark[*q] != kOutside && hops[*q] < 0) {
        hops[*q] = hops[p] + 1;
        queue.push_back(*q);
      }
  }
}

} // namespace

TangentBoundaryResult
placeTangentBoundaries(const PointData& data, const NeighbourGraph& graph,
                       const std::vector<std::optional<Primitive>>& primitives,
                       std::vector<std::uint32_t>& labels,
                       const TangentBoundaryOptions& options)
{
  TangentBoundaryResult result;
  const std::size_t n = labels.size();
  if (n == 0 || graph.size() != n || !(options.noise_level > 0))
    return result;
  std::vector<std::optional<PrimitiveEvaluator>> evaluators(primitives.size());
  for (std::size_t l = 0; l < primitives.size(); ++l)
    if (primitives[l])
      evaluators[l].emplace(*primitives[l]);
  std::vector<std::size_t> size(primitives.size(), 0);
  for (const std::uint32_t l : labels)
    if (l < size.size())
      ++size[l];

  const std::vector<PairBoundaryPoint> boundary =
      pairBoundaryPoints(graph, labels, placeKeys(data.positions));
  const auto fitted = [&](std::uint32_t l) { return l < evaluators.size() && evaluators[l]; };

  const double band = options.band_offset * options.noise_level;
  std::vector<char> mark(n, kOutside);
  std::vector<int> hops_a(n, -1), hops_b(n, -1);
  std::vector<PointIndex> zone, seeds_a, seeds_b, queue, edge;
  std::vector<double> angles;
  for (std::size_t first = 0; first < boundary.size();) {
    const std::uint32_t a = boundary[first].a, b = boundary[first].b;
    std::size_t last = first;
    while (last < boundary.size() && boundary[last].a == a && boundary[last].b == b)
      ++last;
    if (!fitted(a) || !fitted(b)) {
      first = last;
      continue;
    }
    const PrimitiveEvaluator& pa = *evaluators[a];
    const PrimitiveEvaluator& pb = *evaluators[b];
    const auto inPair = [&](PointIndex q) { return labels[q] == a || labels[q] == b; };
    // The offset between the two surfaces at x: the signed distances' difference, with the
    // primitives' normals turned the same way. The point's noise along the normal cancels.
    const auto inBandAt = [&](PointIndex q) {
      const Eigen::Vector3d& x = data.positions[q];
      const bool same_way = pa.normalAt(x).dot(pb.normalAt(x)) >= 0;
      const double offset = same_way ? pa.signedDistance(x) - pb.signedDistance(x)
                                     : pa.signedDistance(x) + pb.signedDistance(x);
      return std::abs(offset) < band;
    };
    // The boundary's points still on it (an earlier pair may have moved some).
    edge.clear();
    angles.clear();
    for (std::size_t i = first; i < last; ++i) {
      const PointIndex p = boundary[i].point;
      if (!inPair(p))
        continue;
      const std::uint32_t other = labels[p] == a ? b : a;
      bool on_edge = false;
      for (const PointIndex* q = graph.begin(p); q != graph.end(p) && !on_edge; ++q)
        on_edge = labels[*q] == other;
      if (!on_edge)
        continue;
      edge.push_back(p);
      const Eigen::Vector3d& x = data.positions[p];
      angles.push_back(std::acos(std::min(1.0, std::abs(pa.normalAt(x).dot(pb.normalAt(x))))));
    }
    first = last;
    if (edge.empty())
      continue;
    std::nth_element(angles.begin(), angles.begin() + angles.size() / 2, angles.end());
    if (!(angles[angles.size() / 2] < options.max_normal_angle))
      continue; // a crease: the distances themselves tell its sides apart
    // The band: the points of the two segments connected to the boundary through points
    // where the surfaces lie within `band` of each other.
    zone.clear();
    for (const PointIndex p : edge)
      if (mark[p] == kOutside && inBandAt(p)) {
        mark[p] = kInBand;
        zone.push_back(p);
      }
    seeds_a.clear();
    seeds_b.clear();
    for (std::size_t head = 0; head < zone.size(); ++head) {
      const PointIndex p = zone[head];
      for (const PointIndex* q = graph.begin(p); q != graph.end(p); ++q) {
        if (mark[*q] != kOutside || !inPair(*q))
          continue;
        if (inBandAt(*q)) {
          mark[*q] = kInBand;
          zone.push_back(*q);
        } else {
          mark[*q] = kSeed;
          (labels[*q] == a ? seeds_a : seeds_b).push_back(*q);
        }
      }
    }
    const std::size_t smaller = std::min(size[a], size[b]);
    const bool placed = seeds_a.size() >= options.min_side_points &&
                        seeds_b.size() >= options.min_side_points &&
                        static_cast<double>(zone.size()) <=
                            options.max_band_fraction * static_cast<double>(smaller);
    if (placed) {
      // Each band point takes the side that reaches it in fewer arcs (a tie keeps its label).
      hopsFrom(graph, seeds_a, mark, hops_a, queue);
      hopsFrom(graph, seeds_b, mark, hops_b, queue);
      ++result.pairs;
      for (const PointIndex p : zone) {
        const int ha = hops_a[p] < 0 ? std::numeric_limits<int>::max() : hops_a[p];
        const int hb = hops_b[p] < 0 ? std::numeric_limits<int>::max() : hops_b[p];
        const std::uint32_t to = ha < hb ? a : hb < ha ? b : labels[p];
        if (to != labels[p]) {
          --size[labels[p]];
          ++size[to];
          labels[p] = to;
          ++result.moved;
        }
      }
    }
    // The marks cleared for the next pair.
    for (const std::vector<PointIndex>* points : { &zone, &seeds_a, &seeds_b })
      for (const PointIndex p : *points)
        mark[p] = kOutside, hops_a[p] = hops_b[p] = -1;
  }
  return result;
}

} // namespace hps
