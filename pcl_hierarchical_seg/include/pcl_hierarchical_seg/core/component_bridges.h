#pragma once
/// \file component_bridges.h
/// \brief Arcs that join the connected components of U into one (paper section 5).
///
/// The paper enriches U with the arcs of the Euclidean minimum spanning tree of the points
/// and contracts those not already in U after all others. Only the EMST arcs between
/// components matter (inside a component U is already connected), and they are the edges of
/// a minimum spanning tree of the components under the closest-pair distance: what Boruvka's
/// algorithm finds, one nearest-foreign-point query per point of every component but the
/// largest, a round.

#include <pcl_hierarchical_seg/core/point_subset.h>

#include <Eigen/Core>

#include <utility>
#include <vector>

namespace hps {

/// The bridges: count - 1 point pairs (i, j), i < j, each joining two components, which
/// together connect all of them with the least total length (ties broken by indices).
/// \param positions N points.
/// \param component N labels in [0, count) (see connectedComponents()).
/// \param count the number of components.
std::vector<std::pair<PointIndex, PointIndex>>
componentBridges(const std::vector<Eigen::Vector3d>& positions,
                 const std::vector<PointIndex>& component, std::size_t count);

} // namespace hps
