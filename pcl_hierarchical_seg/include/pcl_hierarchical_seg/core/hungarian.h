#pragma once
/// \file hungarian.h
/// \brief Minimum-cost assignment (Hungarian / Kuhn-Munkres algorithm), for matching
/// predicted segments to ground-truth ones.

#include <Eigen/Core>

#include <vector>

namespace hps {

/// Assigns rows to columns of a rows x cols cost matrix so that the total cost is least;
/// every row gets a distinct column when rows <= cols, otherwise every column a distinct row.
/// O(n^3) for n = max(rows, cols).
/// \return for each row its column, or -1 when the row is left unassigned (rows > cols).
std::vector<int>
minimumCostAssignment(const Eigen::MatrixXd& cost);

} // namespace hps
