#pragma once
/// \file hierarchical_clustering.h
/// \brief Algorithm 1 of the paper: bottom-up clustering over the k-NN graph U, merging
/// the two adjacent clusters whose union is best explained by a primitive, to one root.

#include <pcl_hierarchical_seg/core/cluster_tree.h>
#include <pcl_hierarchical_seg/core/neighbour_graph.h>

#include <functional>

namespace hps {

struct ClusteringOptions
{
  /// Algorithm 1 exactly as printed: every arc of a new node re-keyed at once with fits on
  /// all of the union's points. The oracle of the fast default; O(N^2) on smooth surfaces,
  /// where one cluster absorbs its neighbours one at a time.
  static ClusteringOptions
  reference()
  {
    ClusteringOptions o;
    o.lazy_updates = false;
    o.sample_size = 0;
    return o;
  }

  /// Primitive types that compete for Cost(e).
  PrimitiveMask primitives = kAllPrimitives;
  /// RMS residual (length units) below which a union counts as perfectly explained (cost 0).
  /// Section 3.3: below ~8 points every primitive interpolates and the early costs are ~0;
  /// what is left is round-off and float quantisation of the input, which would otherwise
  /// decide the early order at random. Flooring makes those merges exact ties, broken by the
  /// deterministic rule of the queue (see buildClusterTree). Typically 1e-5 of the diagonal.
  double cost_floor_rms = 0;
  /// Beyond the paper: Cost(e) also charges normal_weight (length^2) per unit of
  /// sum w (1 - (n_i . n_primitive)^2), the disagreement of the point normals with the
  /// primitive's. Early on, when clusters are a few noise levels across, positions cannot
  /// tell a cluster that straddles a sharp edge from one that does not; normals can. 0: the
  /// paper's cost.
  double normal_weight = 0;
  /// Beyond the paper (its own future work: "an initial segmentation that splits the input
  /// properly"): one label per point of an over-segmentation into small edge-respecting
  /// patches (superpoints.h). Arcs inside a patch are all contracted before any arc between
  /// patches, so the arbitrary early merges (section 3.3) stay inside patches instead of
  /// straddling edges. Empty: none.
  std::vector<std::uint32_t> superpoints;
  /// Arcs inside a superpoint cost the plane's residual alone (exact, from moments, with the
  /// sampled fits), not the best of the enabled types: a superpoint is grown as a nearly
  /// planar patch, its inside order only shapes the tree below the patch, and those merges
  /// are most of the N - 1. Only when the plane is an enabled type.
  bool planes_inside_superpoints = false;
  /// The input's bounding-box diagonal, for ClusterTree::relativeRms(); 0: computed here.
  double bbox_diagonal = 0;
  /// Re-key the arcs of a new node lazily: each is queued with a lower bound of its cost
  /// (the largest of the keys its parent arcs had and of the merge costs of its two ends;
  /// a superset's best residual is never below a subset's), and its true cost is computed
  /// only when it reaches the top; if that is no longer the least, it goes back in. With
  /// exact least-squares fits the merge order is Algorithm 1's; the closed-form fits of
  /// section 4 are close to, not exactly, least squares, so it can differ slightly.
  bool lazy_updates = true;
  /// Fit the sphere, cylinder, cone and torus of a union on a bottom-k sample of at most
  /// this many of its points (cluster_statistics.h), scaling the sample's residual by the
  /// weight ratio; the plane is always exact, from moments. 0: fit every point, as printed.
  /// Unions of up to sample_size points are exact either way.
  std::size_t sample_size = 48;
  /// OpenMP threads for evaluating the arcs of a new node (eager updates only);
  /// <= 0: omp_get_max_threads().
  int threads = 0;
  /// Called now and then with (merges done, merges in all); may be empty.
  std::function<void(std::size_t, std::size_t)> progress;
};

/// Runs Algorithm 1 to the root and returns the whole tree.
///
/// Every arc of U is keyed by Cost(e) = min over the enabled types of the weighted sum of
/// squared residuals of the union's best fit (section 3.1, fits of section 4). The cheapest
/// arc is contracted, duplicate arcs at the new node are merged, and the costs of all arcs
/// incident to it are recomputed (ClusteringOptions::reference(): exactly as printed; the
/// default: lazily and on samples, see the options). When U has several connected
/// components, the arcs of their Euclidean minimum spanning tree (componentBridges()) are
/// added and contracted after every arc of U (section 5), so there is one root.
///
/// Ties are broken by (cost, larger node id, smaller node id), smallest first: older
/// clusters merge first, so a wave of zero-cost merges pairs up the points evenly instead of
/// growing one chain; the same input always gives the same tree.
///
/// \param data positions (and normals, weights, curvatures as the enabled types need; a
///        type whose inputs are missing simply never fits).
/// \param graph U over the same N points (symmetricKnnGraph()).
/// \throws std::invalid_argument on an empty cloud or a graph of another size.
ClusterTree
buildClusterTree(const PointData& data, const NeighbourGraph& graph,
                 const ClusteringOptions& options = {});

/// The bounding-box diagonal of the points (0 for fewer than two distinct points).
double
boundingBoxDiagonal(const std::vector<Eigen::Vector3d>& positions);

} // namespace hps
