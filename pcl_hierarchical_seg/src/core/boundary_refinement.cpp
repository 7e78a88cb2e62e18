#include <pcl_hierarchical_seg/core/boundary_refinement.h>
#include <pcl_hierarchical_seg/core/cluster_statistics.h>
#include <pcl_hierarchical_seg/core/segment_merging.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <omp.h>
#include <optional>

namespace hps {

namespace {
bool
isMovable(const std::vector<bool>* movable, std::uint32_t label)
{
  if (label == kUnlabelled)
    return false;
  return !movable || (label < movable->size() && (*movable)[label]);
}
} // namespace

BoundaryRefinementResult
refineBoundaries(const PointData& data, const NeighbourGraph& graph,
                 std::vector<std::uint32_t>& labels, const BoundaryRefinementOptions& options,
                 const std::vector<bool>* movable)
{
  BoundaryRefinementResult result;
  const std::size_t n = labels.size();
  if (n == 0 || graph.size() != n)
    return result;
  const std::uint32_t label_count = labelCount(labels);
  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();

  // Sweeps visit points in the order of their place (cluster_statistics.h), not of their
  // indices: a point's move changes its neighbours' options, so the order matters, and it
  // must not be the input's.
  const std::vector<std::uint64_t> place = placeKeys(data.positions);
  std::vector<PointIndex> sweep_order(n);
  std::iota(sweep_order.begin(), sweep_order.end(), 0);
  std::sort(sweep_order.begin(), sweep_order.end(), [&](PointIndex a, PointIndex b) {
    return place[a] != place[b] ? place[a] < place[b] : a < b;
  });
  std::vector<std::optional<Primitive>> primitive(label_count);
  std::vector<double> rms(label_count,
                          0.0); // of each primitive over the points it was fitted on
  std::vector<std::vector<PointIndex>> members(label_count);
  std::vector<std::uint8_t> pending(n); // to be looked at in the coming sweeps
  // `count` rounds at most, the clusters marked in `dissolve` without a primitive.
  const auto runRounds = [&](int count, const std::vector<bool>* dissolve) {
    for (int round = 0; round < count; ++round) {
      ++result.rounds;
      // 1. The best-fitting primitive of every cluster that may take part.
      for (auto& m : members)
        m.clear();
      for (const PointIndex p : sweep_order) // in place order: the fits' sums do not depend on
        if (isMovable(movable, labels[p]))   // the input's order
          members[labels[p]].push_back(p);
#pragma omp parallel for schedule(dynamic) num_threads(threads)
      for (std::size_t l = 0; l < label_count; ++l) {
        primitive[l].reset();
        if (members[l].empty() || (dissolve && l < dissolve->size() && (*dissolve)[l]))
          continue;
        const std::vector<PointIndex> strided =
            evenStride(members[l].data(), members[l].size(), options.max_fit_points);
        const std::vector<PointIndex>& fitted = strided.empty() ? members[l] : strided;
        const PointSubset points = PointSubset::of(data, fitted.data(), fitted.size());
        const PrimitiveFit fit = fitSegment(points, options.fit);
        if (fit.ok()) {
          primitive[l] = fit.primitive;
          rms[l] = std::sqrt(fit.residual / std::max(weightSum(points), 1e-300));
        }
      }
      std::vector<std::optional<PrimitiveEvaluator>> at(label_count);
      for (std::size_t l = 0; l < label_count; ++l)
        if (primitive[l])
          at[l].emplace(*primitive[l]);
      auto distanceTo = [&](std::uint32_t l, const Eigen::Vector3d& x) {
        return at[l] ? at[l]->distance(x) : std::numeric_limits<double>::infinity();
      };

      // 2. Boundary points jump to the nearest adjacent primitive, sweep after sweep. A point's
      // choice depends only on its own and its neighbours' labels (the primitives are fixed
      // within a round), and a point that has just moved would not move again among the same
      // labels, so a point is looked at again only once a neighbour has moved (U is symmetric:
      // the points that see p are p's neighbours). Interior points (no neighbour in another
      // movable cluster) cannot move and cost no distance. Same moves, same order as visiting
      // every point in every sweep.
      std::fill(pending.begin(), pending.end(), std::uint8_t{ 1 });
      std::size_t moved_this_round = 0;
      for (int sweep = 0; sweep < options.max_sweeps; ++sweep) {
        std::size_t moved = 0;
        for (const PointIndex p : sweep_order) {
          if (!pending[p])
            continue;
          pending[p] = 0;
          const std::uint32_t own = labels[p];
          if (!isMovable(movable, own))
            continue;
          bool boundary = false;
          for (const PointIndex* q = graph.begin(p); q != graph.end(p) && !boundary; ++q)
            boundary = labels[*q] != own && isMovable(movable, labels[*q]);
          if (!boundary)
            continue;
          const Eigen::Vector3d& x = data.positions[p];
          std::uint32_t best = own;
          const double own_d = distanceTo(own, x);
          double best_d = own_d;
          for (const PointIndex* q = graph.begin(p); q != graph.end(p); ++q) {
            const std::uint32_t other = labels[*q];
            if (other == own || other == best || !isMovable(movable, other))
              continue;
            const double d = distanceTo(other, x);
            // Closer than its own primitive by more than the margin (the noise both
            // segments' fits show: under noise the nearest primitive is a biased judge, see
            // the header) and than the best so far by more than the tie distance; a tie
            // keeps the point where it is, or (leaving) gives it to the lower label:
            // round-off and the order of the point's neighbours (the input's, among equal
            // distances) cannot decide.
            const double margin = std::max(
                options.tie_distance, options.margin_factor * std::min(rms[own], rms[other]));
            const bool closer = d < own_d - margin && d < best_d - options.tie_distance;
            const bool tie_to_lower =
                best != own && other < best && std::abs(d - best_d) <= options.tie_distance;
            if (closer || tie_to_lower) {
              best_d = d;
              best = other;
            }
          }
          if (best != own) {
            labels[p] = best;
            ++moved;
            for (const PointIndex* q = graph.begin(p); q != graph.end(p); ++q)
              pending[*q] = 1;
          }
        }
        moved_this_round += moved;
        if (moved == 0)
          break;
      }
      result.moved += moved_this_round;
      result.converged = moved_this_round == 0;
      if (result.converged)
        break;
    }
  };

  // Fragments (clusters under min_segment_points) are those of the input during the rounds;
  // a cluster the rounds shrink under the size dissolves in a few further rounds (each can
  // only leave smaller remnants of fewer clusters).
  const auto fragments = [&](std::vector<bool>& small) {
    if (options.min_segment_points > 0)
      small = smallSegments(labels, options.min_segment_points);
    return std::find(small.begin(), small.end(), true) != small.end();
  };
  std::vector<bool> small;
  const bool any = fragments(small);
  if (options.max_rounds > 0 || any)
    runRounds(std::max(options.max_rounds, 1), any ? &small : nullptr);
  for (int extra = 0; extra < 3 && fragments(small); ++extra)
    runRounds(1, &small);
  return result;
}

std::vector<std::uint32_t>
adjacentLabels(const NeighbourGraph& graph, const std::vector<std::uint32_t>& labels,
               std::uint32_t label)
{
  std::vector<std::uint32_t> out;
  for (std::size_t p = 0; p < labels.size(); ++p) {
    if (labels[p] != label)
      continue;
    for (const PointIndex* q = graph.begin(p); q != graph.end(p); ++q)
      if (labels[*q] != label && labels[*q] != kUnlabelled)
        out.push_back(labels[*q]);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

} // namespace hps
