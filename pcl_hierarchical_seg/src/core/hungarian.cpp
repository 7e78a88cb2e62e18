#include <pcl_hierarchical_seg/core/hungarian.h>

#include <algorithm>
#include <limits>

namespace hps {

std::vector<int>
minimumCostAssignment(const Eigen::MatrixXd& cost)
{
  const int rows = static_cast<int>(cost.rows()), cols = static_cast<int>(cost.cols());
  std::vector<int> assignment(static_cast<std::size_t>(rows), -1);
  if (rows == 0 || cols == 0)
    return assignment;
  // Square it with zero-cost padding, then the shortest-augmenting-path form with potentials
  // (u for rows, v for columns), 1-based with column 0 as the virtual start.
  const int n = std::max(rows, cols);
  auto c = [&](int i, int j) { return (i < rows && j < cols) ? cost(i, j) : 0.0; };
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0), v(n + 1, 0), minv(n + 1);
  std::vector<int> match(n + 1, 0), way(n + 1, 0); // match[col] = row (1-based)
  std::vector<bool> used(n + 1);
  for (int i = 1; i <= n; ++i) {
    match[0] = i;
    int j0 = 0;
    std::fill(minv.begin(), minv.end(), inf);
    std::fill(used.begin(), used.end(), false);
    do {
      used[j0] = true;
      const int i0 = match[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= n; ++j) {
        if (used[j])
          continue;
        const double cur = c(i0 - 1, j - 1) - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= n; ++j) {
        if (used[j]) {
          u[match[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (match[j0] != 0);
    do {
      const int j1 = way[j0];
      match[j0] = match[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  for (int j = 1; j <= n; ++j)
    if (match[j] - 1 < rows && j - 1 < cols)
      assignment[static_cast<std::size_t>(match[j] - 1)] = j - 1;
  return assignment;
}

} // namespace hps
