#pragma once
/// \file normal_sharpening.h
/// \brief Normals that do not blur across sharp edges (beyond the paper).
///
/// A PCA normal (section 2.1) averages every neighbour, so within a neighbourhood's radius of
/// a sharp edge it tilts halfway between the two faces. Those tilted normals make clusters
/// straddle edges early in Algorithm 1 and bias the normal-based fits. Each point here takes
/// the normal of the neighbourhood, among its own and its neighbours', that fits its plane
/// best and still passes through the point: next to an edge that is a neighbourhood lying
/// wholly on the point's own face. Smooth regions keep their normals (their own plane fits
/// about as well as any neighbour's).

#include <pcl_hierarchical_seg/core/neighbour_graph.h>

#include <Eigen/Core>

#include <vector>

namespace hps {

/// Replaces each normal by that of the best-fitting neighbourhood through the point (see the
/// file comment), keeping the sign of the point's own normal.
/// \param plane_residuals N local plane RMS residuals of the normals (NormalEstimate).
/// \param k neighbours considered (the first k columns of the table).
/// \param tolerance how far (length units) a neighbour's plane may pass from the point;
///        about two noise levels.
/// \param changed_points when given, set to 1 for each point whose normal changed, else 0.
/// \return how many normals changed.
std::size_t
sharpenNormals(const std::vector<Eigen::Vector3d>& positions,
               std::vector<Eigen::Vector3d>& normals,
               const std::vector<double>& plane_residuals, const KnnTable& table, std::size_t k,
               double tolerance, int threads = 0, std::vector<char>* changed_points = nullptr);

} // namespace hps
