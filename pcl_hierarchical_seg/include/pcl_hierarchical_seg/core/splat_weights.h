#pragma once
/// \file splat_weights.h
/// \brief Point weights from splat areas [WK04] for unevenly sampled clouds (paper section 4;
/// PAPER_NOTES "Splat areas").

#include <pcl_hierarchical_seg/core/neighbour_graph.h>

#include <cstddef>
#include <vector>

namespace hps {

/// w_i proportional to the area pi r_i^2 of a disc whose radius r_i reaches the point's k-th
/// neighbour, normalised to mean 1 so that the residual thresholds (epsilon) keep their
/// meaning: a region sampled 4x more densely gets 4x smaller weights, and the sum of the
/// weights over a region measures its area whatever the density. \param table the k-NN table
/// (KnnTable::columnsFor(k) columns: column k-1 is read). \param k the neighbour whose distance
/// is the radius (>= 1; e.g. the normals' k). \param min_relative_area floor of pi r_i^2 as a
/// fraction of the mean area, so that a point
///        with k duplicates (r_i = 0) still counts (default 1 %). In [0, 1].
/// \return N weights, mean 1; all 1 when every radius is 0 (every point on one spot) or N = 1.
/// \throws std::invalid_argument for k == 0, too few columns, or min_relative_area outside
///         [0, 1].
std::vector<double>
splatWeights(const KnnTable& table, std::size_t k, double min_relative_area = 0.01);

} // namespace hps
