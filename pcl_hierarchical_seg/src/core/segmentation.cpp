#include <pcl_hierarchical_seg/core/geometric_refinement.h>
#include <pcl_hierarchical_seg/core/segmentation.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <omp.h>
#include <stdexcept>
#include <string>
#include <tuple>

namespace hps {

namespace {
/// One fit: the types in order, each polished, then the selection.
PrimitiveFit
fitSegmentOnce(const PointSubset& points, const SegmentFitOptions& options)
{
  // Residuals below round-off must not decide the type: floor them at a tiny fraction of
  // the segment's own size whatever the caller's floor.
  PrimitiveSelectionOptions selection = options.selection;
  selection.residual_floor = std::max(selection.residual_floor, 1e-7 * rmsExtent(points));
  // A plane within the floor is the choice whatever the other types fit (a richer type must
  // lower the floored residual by a factor, selectPrimitive): the curved fits and their
  // polish are skipped. On a noise-free cloud that is every planar node and segment.
  const double weight = weightSum(points); // O(n) with splat weights: once, not a type
  const double floor2 = selection.residual_floor * selection.residual_floor * weight;
  if ((options.primitives & maskOf(PrimitiveType::Plane)) &&
      selection.max_residual_ratio <= 1) {
    const PrimitiveFit flat = fitWithResidual(PrimitiveType::Plane, points);
    if (flat.ok() && flat.residual <= floor2)
      return flat;
  }
  // Types in parameter order. Polish every candidate before choosing: the closed forms take
  // their axes from noisy normals, and a cylinder or torus whose closed form is poor
  // (normals blurred in a narrow groove) can still be the type that fits once polished, so
  // choosing among unpolished residuals would pick the wrong type. A quick polish on a
  // small stride of the points ranks the candidates; the chosen one is then polished on all
  // of them. Once the choice so far is within the floor no richer type can replace it
  // (selectPrimitive: it must lower the floored residual), so the richer types are neither
  // fitted nor polished; the choice is the one all five would give.
  GeometricRefinementOptions quick;
  quick.max_points = 256;
  quick.max_iterations = 15;
  const bool choice_final_within_floor =
      selection.max_residual_ratio <= 1 && selection.penalty_per_parameter >= 0;
  PrimitiveFits fits, closed_forms;
  for (int t = 0; t < kPrimitiveTypeCount; ++t) {
    const auto type = static_cast<PrimitiveType>(t);
    if (!(options.primitives & maskOf(type)))
      continue;
    fits[t] = fitWithResidual(type, points);
    if (type == PrimitiveType::Cylinder) {
      closed_forms[t] = fits[t]; // the torus from the cylinder starts from the closed form
    } else if (type == PrimitiveType::Torus) {
      closed_forms[t] = fits[t];
      addTorusFromCylinder(points, options.primitives, closed_forms);
      fits[t] = closed_forms[t];
    }
    if (options.geometric_refinement && fits[t].ok())
      fits[t].residual = refineGeometrically(fits[t].primitive, points, quick);
    if (choice_final_within_floor) {
      const int so_far = selectPrimitive(fits, weight, points.size, selection);
      if (so_far >= 0 && fits[so_far].residual <= floor2)
        break;
    }
  }
  const int chosen = selectPrimitive(fits, weight, points.size, selection);
  if (chosen < 0)
    return PrimitiveFit{};
  PrimitiveFit fit = fits[chosen];
  if (options.geometric_refinement && points.size > 256)
    fit.residual = refineGeometrically(fit.primitive, points);
  return fit;
}

} // namespace

PrimitiveFit
fitSegment(const PointSubset& points, const SegmentFitOptions& options)
{
  PrimitiveFit fit = fitSegmentOnce(points, options);
  std::vector<double> d;
  std::vector<PointIndex> kept;
  for (int round = 0; round < options.trim_rounds && fit.ok(); ++round) {
    d.resize(points.size);
    const PrimitiveEvaluator at(fit.primitive);
    for (std::size_t i = 0; i < points.size; ++i)
      d[i] = at.distance(points.position(i));
    std::vector<double> sorted = d;
    std::nth_element(sorted.begin(),
                     sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2),
                     sorted.end());
    // 1.4826 * median estimates sigma of |N(0, sigma)|'s parent; trim beyond trim_factor of it.
    const double limit = std::max(options.trim_factor * 1.4826 * sorted[sorted.size() / 2],
                                  options.selection.residual_floor);
    kept.clear();
    for (std::size_t i = 0; i < points.size; ++i)
      if (d[i] <= limit)
        kept.push_back(static_cast<PointIndex>(points.index(i)));
    if (kept.size() == points.size || kept.size() < minimumPoints(fit.type()))
      break;
    const PointSubset inliers = points.withIndices(kept.data(), kept.size());
    PrimitiveFit trimmed = fitSegmentOnce(inliers, options);
    if (!trimmed.ok())
      break;
    trimmed.residual = weightedSquaredResidual(trimmed.primitive, points);
    fit = trimmed;
  }
  return fit;
}

std::uint32_t
labelCount(const std::vector<std::uint32_t>& labels)
{
  std::uint32_t count = 0;
  for (const std::uint32_t l : labels)
    if (l != kUnlabelled)
      count = std::max(count, l + 1);
  return count;
}

std::vector<PairBoundaryPoint>
pairBoundaryPoints(const NeighbourGraph& graph, const std::vector<std::uint32_t>& labels,
                   const std::vector<std::uint64_t>& place)
{
  std::vector<PairBoundaryPoint> boundary;
  for (std::size_t p = 0; p < labels.size(); ++p) {
    const std::uint32_t own = labels[p];
    if (own == kUnlabelled)
      continue;
    for (const PointIndex* q = graph.begin(p); q != graph.end(p); ++q)
      if (labels[*q] != kUnlabelled && labels[*q] != own)
        boundary.push_back({ std::min(own, labels[*q]), std::max(own, labels[*q]), place[p],
                             static_cast<PointIndex>(p) });
  }
  const auto key = [](const PairBoundaryPoint& x) {
    return std::tie(x.a, x.b, x.place, x.point);
  };
  std::sort(
      boundary.begin(), boundary.end(),
      [&](const PairBoundaryPoint& x, const PairBoundaryPoint& y) { return key(x) < key(y); });
  boundary.erase(std::unique(boundary.begin(), boundary.end(),
                             [&](const PairBoundaryPoint& x, const PairBoundaryPoint& y) {
                               return key(x) == key(y);
                             }),
                 boundary.end());
  return boundary;
}

Segmentation
makeSegmentation(const PointData& data, const std::vector<std::uint32_t>& labels,
                 const SegmentFitOptions& options, double bbox_diagonal,
                 const std::vector<NodeId>& node_of_label, int threads,
                 const std::vector<PrimitiveMask>& types_of_label)
{
  const std::uint32_t label_count = labelCount(labels);
  std::vector<std::vector<PointIndex>> groups(label_count);
  for (std::size_t p = 0; p < labels.size(); ++p)
    if (labels[p] != kUnlabelled)
      groups[labels[p]].push_back(static_cast<PointIndex>(p));

  // Largest first; empty labels are dropped.
  std::vector<std::uint32_t> order;
  for (std::uint32_t l = 0; l < label_count; ++l)
    if (!groups[l].empty())
      order.push_back(l);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    if (groups[a].size() != groups[b].size())
      return groups[a].size() > groups[b].size();
    return groups[a].front() < groups[b].front();
  });

  Segmentation out;
  out.labels.assign(labels.size(), kUnlabelled);
  out.segments.resize(order.size());
  std::vector<PrimitiveMask> types(order.size(), options.primitives);
  for (std::size_t s = 0; s < order.size(); ++s) {
    Segment& seg = out.segments[s];
    if (order[s] < types_of_label.size())
      types[s] &= types_of_label[order[s]];
    seg.points = std::move(groups[order[s]]);
    if (order[s] < node_of_label.size())
      seg.node = node_of_label[order[s]];
    for (PointIndex p : seg.points)
      out.labels[p] = static_cast<std::uint32_t>(s);
  }
  const int nthreads = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic) num_threads(nthreads)
  for (std::size_t s = 0; s < out.segments.size(); ++s) {
    Segment& seg = out.segments[s];
    const PointSubset subset = PointSubset::of(data, seg.points.data(), seg.points.size());
    seg.weight_sum = weightSum(subset);
    if (types[s] != options.primitives && types[s] != 0) {
      SegmentFitOptions within = options;
      within.primitives = types[s];
      seg.fit = fitSegment(subset, within);
    }
    if (!seg.fit.ok())
      seg.fit = fitSegment(subset, options);
    if (seg.fit.ok() && seg.weight_sum > 0 && bbox_diagonal > 0)
      seg.relative_rms = std::sqrt(seg.fit.residual / seg.weight_sum) / bbox_diagonal;
  }
  return out;
}

void
mapToInputIndices(Segmentation& segmentation, const std::vector<PointIndex>& input_index)
{
  if (input_index.size() != segmentation.labels.size())
    throw std::invalid_argument("mapToInputIndices: " + std::to_string(input_index.size()) +
                                " indices for " + std::to_string(segmentation.labels.size()) +
                                " labels");
  std::vector<std::uint32_t> labels(segmentation.labels.size(), kUnlabelled);
  for (std::size_t p = 0; p < input_index.size(); ++p)
    labels.at(input_index[p]) = segmentation.labels[p];
  segmentation.labels = std::move(labels);
  for (Segment& segment : segmentation.segments) {
    for (PointIndex& p : segment.points)
      p = input_index[p];
    std::sort(segment.points.begin(), segment.points.end());
  }
}

} // namespace hps
