#include <pcl_hierarchical_seg/core/primitive_normals.h>

#include <stdexcept>
#include <string>

namespace hps {

std::size_t
adoptPrimitiveNormals(const Segmentation& segmentation,
                      const std::vector<Eigen::Vector3d>& positions,
                      std::vector<Eigen::Vector3d>& normals, double tolerance,
                      std::size_t min_points)
{
  if (normals.size() != positions.size())
    throw std::invalid_argument("adoptPrimitiveNormals: " + std::to_string(normals.size()) +
                                " normals for " + std::to_string(positions.size()) + " points");
  std::size_t replaced = 0;
  for (const Segment& s : segmentation.segments) {
    if (!s.fit.ok() || s.points.size() < min_points)
      continue;
    const PrimitiveEvaluator at(s.fit.primitive);
    for (const PointIndex p : s.points) {
      if (p >= positions.size())
        throw std::invalid_argument("adoptPrimitiveNormals: segment point " +
                                    std::to_string(p) + " out of range");
      if (!(at.distance(positions[p]) <= tolerance))
        continue;
      Eigen::Vector3d n = at.normalAt(positions[p]);
      if (!n.allFinite())
        continue; // on an axis or at an apex the primitive has no normal
      normals[p] = n.dot(normals[p]) < 0 ? Eigen::Vector3d(-n) : n;
      ++replaced;
    }
  }
  return replaced;
}

} // namespace hps
