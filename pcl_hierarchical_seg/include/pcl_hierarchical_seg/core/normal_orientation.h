#pragma once
/// \file normal_orientation.h
/// \brief Consistent, outward normal orientation: propagation along a minimum spanning forest
/// of the Riemannian graph (Hoppe et al. 1992, "Surface reconstruction from unorganized
/// points"; paper section 2.1), then one sign per connected component from a divergence vote.

#include <pcl_hierarchical_seg/core/neighbour_graph.h>

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace hps {

struct NormalOrientationParams
{
  /// Weight of the distance term of an edge, 1 - |n_i . n_j| + distance_weight * |p_i - p_j| /
  /// (mean edge length): small, it only breaks ties (flat regions, where every 1 - |n_i . n_j|
  /// is ~0) in favour of short edges, deterministically.
  double distance_weight = 1e-3;
  /// A component whose |vote| is below this fraction of sum_i w_i |p_i - c| is "flat" and takes
  /// the fallback sign (see orientNormals).
  double flat_vote_fraction = 1e-3;
  /// Threads for the spanning forest's sort (<= 0: all cores); the result is the same.
  int threads = 0;
};

struct OrientationSummary
{
  std::size_t components = 0;      ///< connected components of the graph
  std::size_t flipped = 0;         ///< normals whose sign changed
  std::size_t flat_components = 0; ///< components oriented by the fallback rule
};

/// Orients normals consistently and outward, in place.
///
/// 1. Per connected component of `graph`, a minimum spanning tree of the Riemannian graph with
///    edge cost 1 - |n_i . n_j| (+ the distance tie-break), so that the orientation travels
///    across nearly parallel normals first and crosses creases where the PCA normals blend.
///    From the component's smallest index, a breadth-first walk of the tree flips n_j when
///    n_i . n_j < 0. The relative signs do not depend on where the walk starts.
/// 2. The component's sign from the vote V = sum_i w_i n_i . (p_i - c), c its weighted
///    centroid: for a closed surface V approximates the flux integral of (p - c) through it,
///    3 x the enclosed volume > 0 when the normals point outward, whatever its shape (concave
///    parts, inner walls of holes and cavities included); for an open patch V > 0 means the
///    normals point away from the patch's centroid, i.e. to its convex side. V < 0 flips the
///    component. When |V| is below flat_vote_fraction * sum_i w_i |p_i - c| (a flat patch) the
///    weighted mean normal is made to have a positive largest-magnitude coordinate instead.
/// \param positions N finite points (length units).
/// \param graph a symmetric neighbour graph over the N points (symmetricKnnGraph; k = 10, the
///        graph U, is measured to work as well as the normals' k = 20 and costs half).
/// \param normals N finite non-zero normals, any signs; oriented in place.
/// \param weights N point weights for the vote (splat_weights.h), or empty for all 1: pass them
///        when the sampling density varies strongly.
/// \throws std::invalid_argument on mismatched sizes, a non-finite position or normal, a zero
///         normal, or a negative or non-finite weight.
OrientationSummary
orientNormals(const std::vector<Eigen::Vector3d>& positions, const NeighbourGraph& graph,
              std::vector<Eigen::Vector3d>& normals, const std::vector<double>& weights = {},
              const NormalOrientationParams& params = NormalOrientationParams());

} // namespace hps
