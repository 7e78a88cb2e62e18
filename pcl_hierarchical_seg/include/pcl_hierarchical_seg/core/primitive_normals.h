#pragma once
/// \file primitive_normals.h
/// \brief Normals taken from a provisional segmentation's primitives (beyond the paper).
///
/// A PCA normal (section 2.1) carries the noise of its neighbourhood and, within a
/// neighbourhood's radius of an edge, some of the face across it; Algorithm 1's normal term,
/// the superpoints and the closed-form fits all inherit those errors. Once a first
/// segmentation has fitted a primitive to each face, the primitive's own normal at a point
/// is a far better estimate: it averages the whole face, not twenty neighbours. Measured
/// with exact normals in place of estimated ones, the tree that follows is much closer to
/// the truth (docs/SEGMENTATION.md, "Normals from the primitives").

#include <pcl_hierarchical_seg/core/segmentation.h>

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace hps {

/// Replaces the normal of each point that lies within `tolerance` of its segment's
/// primitive by the primitive's normal at the point, signed as the point's own normal.
/// Points of segments with fewer than `min_points` points, with no fitted primitive, or
/// farther than `tolerance` from it (outliers, the far side of a blurred edge), and
/// unlabelled points, keep their normals.
/// \param segmentation primitives in the frame of `positions`
/// \return how many normals were replaced.
std::size_t
adoptPrimitiveNormals(const Segmentation& segmentation,
                      const std::vector<Eigen::Vector3d>& positions,
                      std::vector<Eigen::Vector3d>& normals, double tolerance,
                      std::size_t min_points);

} // namespace hps
