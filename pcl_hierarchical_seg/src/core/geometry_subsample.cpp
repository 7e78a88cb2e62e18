#include <pcl_hierarchical_seg/core/geometry_subsample.h>
#include <pcl_hierarchical_seg/core/segmentation.h>
#include <pcl_hierarchical_seg/core/spatial_order.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hps {

GeometrySubsample
subsampleGeometry(const PointGeometry& geometry, std::size_t max_points, std::size_t k_graph,
                  int threads)
{
  const std::size_t n = geometry.data.size();
  if (n == 0)
    throw std::invalid_argument("subsampleGeometry: the cloud is empty");
  if (max_points < 2)
    throw std::invalid_argument("subsampleGeometry: max_points must be at least 2");
  GeometrySubsample sub;
  const std::size_t stride = (n + max_points - 1) / max_points;
  sub.chosen = zOrderStride(geometry.data.positions, stride);
  std::sort(sub.chosen.begin(), sub.chosen.end());

  PointGeometry& s = sub.geometry;
  s.frame = geometry.frame;
  s.data.positions = gatherInOrder(geometry.data.positions, sub.chosen);
  s.data.normals = gatherInOrder(geometry.data.normals, sub.chosen);
  s.data.weights = gatherInOrder(geometry.data.weights, sub.chosen);
  s.data.curvatures = gatherInOrder(geometry.data.curvatures, sub.chosen);
  s.plane_residuals = gatherInOrder(geometry.plane_residuals, sub.chosen);
  s.quadric_residuals = gatherInOrder(geometry.quadric_residuals, sub.chosen);
  s.noise_level = geometry.noise_level;
  s.normals_estimated = geometry.normals_estimated;

  const KnnTable table = computeKnnTable(s.data.positions, k_graph, threads);
  s.graph = symmetricKnnGraph(table, table.columnsFor(k_graph));
  s.spacing = medianNeighbourDistance(table, k_graph); // as computePointGeometry measures it
  return sub;
}

void
takeNormals(GeometrySubsample& subsample, const PointGeometry& geometry)
{
  subsample.geometry.data.normals = gatherInOrder(geometry.data.normals, subsample.chosen);
}

std::vector<std::uint32_t>
spreadLabels(const NeighbourGraph& graph, const std::vector<PointIndex>& chosen,
             const std::vector<std::uint32_t>& chosen_labels)
{
  if (chosen.size() != chosen_labels.size())
    throw std::invalid_argument("spreadLabels: one label per chosen point is needed");
  std::vector<std::uint32_t> labels(graph.size(), kUnlabelled);
  // Breadth-first from every labelled chosen point at once: the queue holds each hop
  // distance's points in the order of `chosen`, so the first to reach a point is the
  // nearest, ties to the earliest.
  std::vector<PointIndex> queue;
  queue.reserve(graph.size());
  for (std::size_t s = 0; s < chosen.size(); ++s) {
    if (chosen[s] >= graph.size())
      throw std::invalid_argument("spreadLabels: a chosen point is not in the graph");
    if (chosen_labels[s] != kUnlabelled && labels[chosen[s]] == kUnlabelled) {
      labels[chosen[s]] = chosen_labels[s];
      queue.push_back(chosen[s]);
    }
  }
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const PointIndex p = queue[head];
    for (const PointIndex* q = graph.begin(p); q != graph.end(p); ++q)
      if (labels[*q] == kUnlabelled) {
        labels[*q] = labels[p];
        queue.push_back(*q);
      }
  }
  return labels;
}

} // namespace hps
