#include <pcl_hierarchical_seg/core/cluster_statistics.h>
#include <pcl_hierarchical_seg/core/label_smoothing.h>

// GCC 12 warns of maybe-uninitialized iterators inside Boost's max-flow template (an
// optional<pair<iterator>> it reads only when set): a false positive in Boost's code.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/boykov_kolmogorov_max_flow.hpp>
#pragma GCC diagnostic pop

#include <algorithm>
#include <tuple>

namespace hps {

namespace {

using CutTraits = boost::adjacency_list_traits<boost::vecS, boost::vecS, boost::directedS>;
using CutGraph = boost::adjacency_list<
    boost::vecS, boost::vecS, boost::directedS,
    boost::property<boost::vertex_color_t, boost::default_color_type,
                    boost::property<boost::vertex_distance_t, long,
                                    boost::property<boost::vertex_predecessor_t,
                                                    CutTraits::edge_descriptor>>>,
    boost::property<
        boost::edge_capacity_t, double,
        boost::property<boost::edge_residual_capacity_t, double,
                        boost::property<boost::edge_reverse_t, CutTraits::edge_descriptor>>>>;

void
addArcPair(CutGraph& g, std::size_t u, std::size_t v, double capacity_uv, double capacity_vu)
{
  auto capacity = boost::get(boost::edge_capacity, g);
  auto reverse = boost::get(boost::edge_reverse, g);
  const auto uv = boost::add_edge(u, v, g).first;
  const auto vu = boost::add_edge(v, u, g).first;
  capacity[uv] = capacity_uv;
  capacity[vu] = capacity_vu;
  reverse[uv] = vu;
  reverse[vu] = uv;
}

} // namespace

LabelSmoothingResult
smoothLabels(const PointData& data, const NeighbourGraph& graph,
             const std::vector<std::optional<Primitive>>& primitives,
             std::vector<std::uint32_t>& labels, const LabelSmoothingOptions& options)
{
  LabelSmoothingResult result;
  const std::size_t n = labels.size();
  if (n == 0 || graph.size() != n || !(options.noise_level > 0) || !(options.arc_price >= 0))
    return result;
  const double beta = options.arc_price;
  const auto labelNoise = [&](std::uint32_t l) {
    return l < options.label_noise_levels.size() ? options.label_noise_levels[l]
                                                 : options.noise_level;
  };
  // Each evaluator refers to its primitive in `primitives`, which outlives this call.
  std::vector<std::optional<PrimitiveEvaluator>> evaluators(primitives.size());
  for (std::size_t l = 0; l < primitives.size(); ++l)
    if (primitives[l])
      evaluators[l].emplace(*primitives[l]);
  double cap = 0, inv_two_sigma2 = 0; // the current pair's truncation and 1 / (2 sigma^2)
  const bool have_angles =
      options.normals && options.normals->size() == n && options.normal_sigma > 0;
  bool angles = have_angles;
  const double angle_cap = options.truncation * options.normal_sigma;
  const double inv_two_tau2 =
      have_angles ? 1.0 / (2.0 * options.normal_sigma * options.normal_sigma) : 0.0;
  const auto dataCost = [&](PointIndex p, std::uint32_t l) {
    double d = cap, a = angle_cap;
    if (l < evaluators.size() && evaluators[l]) {
      const Eigen::Vector3d& x = data.positions[p];
      d = std::min(cap, evaluators[l]->distance(x));
      if (angles) {
        const double c = std::abs(evaluators[l]->normalAt(x).dot((*options.normals)[p]));
        a = std::min(angle_cap, std::acos(std::min(1.0, c)));
      }
    }
    return d * d * inv_two_sigma2 + (angles ? a * a * inv_two_tau2 : 0.0);
  };
  // Boundary points are visited in place order, so that the cuts do not depend on the
  // input's order.
  const std::vector<std::uint64_t> place = placeKeys(data.positions);

  std::vector<PairBoundaryPoint> boundary;
  std::vector<long> vertex(n, -1); // a point's vertex in the pair's cut graph, or -1
  std::vector<int> hops(n, -1);    // arcs from the pair's boundary, -1: not in the band
  std::vector<PointIndex> variables, band;
  std::vector<double> cost_a, cost_b;
  std::vector<std::uint32_t> chosen, before; // per band point: its fixed label, its label
  for (int sweep = 0; sweep < options.max_sweeps; ++sweep) {
    // The points on each pair's boundary: a pair's work is proportional to its boundary, not
    // to the sizes of its two segments.
    boundary = pairBoundaryPoints(graph, labels, place);
    std::size_t moved = 0;
    for (std::size_t first = 0; first < boundary.size();) {
      const std::uint32_t a = boundary[first].a, b = boundary[first].b;
      std::size_t last = first;
      while (last < boundary.size() && boundary[last].a == a && boundary[last].b == b)
        ++last;
      const double sigma =
          std::min(options.noise_level, std::max(labelNoise(a), labelNoise(b)));
      if (!(sigma > 0)) { // primitives through their points exactly: an exact boundary
        first = last;
        continue;
      }
      cap = options.truncation * sigma;
      inv_two_sigma2 = 1.0 / (2.0 * sigma * sigma);
      angles = have_angles && sigma >= options.angle_min_noise * options.noise_level;
      // An a-b swap: points labelled a or b may take either label, nothing else moves. Only
      // the band within `band_hops` arcs of the a-b boundary takes part: the energy has no
      // term for connectivity, and a primitive's extension passes near points of other faces
      // far from the boundary.
      const auto inPair = [&](PointIndex q) { return labels[q] == a || labels[q] == b; };
      band.clear();
      for (std::size_t i = first; i < last; ++i) {
        const PointIndex p = boundary[i].point;
        if (inPair(p) && hops[p] < 0) { // an earlier pair of this sweep may have relabelled it
          hops[p] = 0;
          band.push_back(p);
        }
      }
      first = last;
      for (std::size_t head = 0; head < band.size(); ++head) {
        const PointIndex p = band[head];
        if (hops[p] >= options.band_hops)
          continue;
        for (const PointIndex* q = graph.begin(p); q != graph.end(p); ++q)
          if (inPair(*q) && hops[*q] < 0) {
            hops[*q] = hops[p] + 1;
            band.push_back(*q);
          }
      }
      variables.clear();
      cost_a.clear();
      cost_b.clear();
      chosen.assign(band.size(), kUnlabelled);
      before.resize(band.size());
      for (std::size_t i = 0; i < band.size(); ++i)
        before[i] = labels[band[i]];
      for (std::size_t i = 0; i < band.size(); ++i) {
        const PointIndex p = band[i];
        const double da = dataCost(p, a), db = dataCost(p, b);
        int degree = 0;
        for (const PointIndex* q = graph.begin(p); q != graph.end(p); ++q)
          degree += inPair(*q);
        // A point whose data prefer one label by more than all its arcs could cost takes that
        // label in every optimum: it needs no vertex.
        if (std::abs(da - db) > beta * degree) {
          chosen[i] = da < db ? a : b;
          continue;
        }
        vertex[p] = static_cast<long>(variables.size());
        variables.push_back(p);
        cost_a.push_back(da);
        cost_b.push_back(db);
      }
      for (std::size_t i = 0; i < band.size(); ++i)
        if (chosen[i] != kUnlabelled)
          labels[band[i]] = chosen[i]; // first: the variables' terms see the fixed labels
      if (!variables.empty()) {
        const std::size_t source = variables.size(), sink = source + 1;
        CutGraph g(variables.size() + 2);
        for (std::size_t v = 0; v < variables.size(); ++v) {
          const PointIndex p = variables[v];
          for (const PointIndex* q = graph.begin(p); q != graph.end(p); ++q) {
            if (!inPair(*q))
              continue; // a third label's neighbour costs beta whichever of a, b p takes
            if (vertex[*q] >= 0) {
              if (p < *q)
                addArcPair(g, v, static_cast<std::size_t>(vertex[*q]), beta, beta);
            } else if (labels[*q] == a) {
              cost_b[v] += beta;
            } else {
              cost_a[v] += beta;
            }
          }
          const double base = std::min(cost_a[v], cost_b[v]);
          // Source side: label a. Cutting source->p (p takes b) pays b's cost.
          addArcPair(g, source, v, cost_b[v] - base, 0.0);
          addArcPair(g, v, sink, cost_a[v] - base, 0.0);
        }
        boost::boykov_kolmogorov_max_flow(g, source, sink);
        const auto color = boost::get(boost::vertex_color, g);
        for (std::size_t v = 0; v < variables.size(); ++v) {
          const PointIndex p = variables[v];
          labels[p] = boost::get(color, v) == boost::black_color ? a : b;
          vertex[p] = -1;
        }
      }
      for (std::size_t i = 0; i < band.size(); ++i) {
        moved += labels[band[i]] != before[i];
        hops[band[i]] = -1;
      }
    }
    ++result.sweeps;
    result.moved += moved;
    if (moved == 0)
      break;
  }
  return result;
}

} // namespace hps
