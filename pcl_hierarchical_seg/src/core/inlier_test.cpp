#include <pcl_hierarchical_seg/core/description_length.h>
#include <pcl_hierarchical_seg/core/inlier_test.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace hps {

namespace {
/// Share of the weight within the distance tolerance and with agreeing normals; stops as
/// soon as either share is known to fall short.
bool
explains(const Primitive& primitive, const PointSubset& all, const InlierTestOptions& options,
         InlierTestResult& r)
{
  const double tol =
      std::max(options.distance_factor * options.noise_level, options.distance_floor);
  const double cos_tol = std::cos(options.max_normal_angle);
  const double total = weightSum(all);
  const double max_far = (1 - options.inlier_fraction) * total;
  const double max_bent = (1 - options.normal_fraction) * total;
  double far = 0, bent = 0;
  const bool normals = all.hasNormals();
  bool ok = true;
  const PrimitiveEvaluator at(primitive);
  for (std::size_t i = 0; i < all.size && ok; ++i) {
    const Eigen::Vector3d& p = all.position(i);
    const double w = all.weight(i);
    if (at.distance(p) > tol)
      far += w;
    if (normals && std::abs(at.normalAt(p).dot(all.normal(i))) < cos_tol)
      bent += w;
    ok = far <= max_far && bent <= max_bent;
  }
  r.inlier_fraction = 1 - far / total;
  r.normal_fraction = 1 - bent / total;
  return ok;
}
} // namespace

DescriptionLengthOptions
descriptionLengthOptions(const InlierTestOptions& options)
{
  DescriptionLengthOptions d;
  d.noise_level = options.noise_level;
  d.noise_floor = options.distance_floor / options.distance_factor;
  d.segment_cost = options.segment_cost;
  d.fit = options.fit;
  return d;
}

InlierTestResult
testInliers(const PointData& data, const PointIndex* points, std::size_t count,
            const InlierTestOptions& options)
{
  InlierTestResult r;
  if (count < 3) {
    r.explained = true;
    r.inlier_fraction = r.normal_fraction = 1;
    return r;
  }
  const PointSubset all = PointSubset::of(data, points, count);
  const std::vector<PointIndex> strided = evenStride(points, count, options.fit_points);
  const PointSubset fit_points =
      strided.empty() ? all : all.withIndices(strided.data(), strided.size());
  // First the closed-form fit (fast); only a set it fails to explain gets the geometric
  // polish and a second look, since the closed forms take their axes from noisy normals.
  SegmentFitOptions quick = options.fit;
  quick.geometric_refinement = false;
  r.fit = fitSegment(fit_points, quick);
  if (r.fit.ok() && explains(r.fit.primitive, all, options, r)) {
    r.explained = true;
    return r;
  }
  if (!options.fit.geometric_refinement)
    return r;
  r.fit = fitSegment(fit_points, options.fit);
  r.explained = r.fit.ok() && explains(r.fit.primitive, all, options, r);
  return r;
}

} // namespace hps

#include <omp.h>

namespace hps {

std::vector<NodeId>
cutByInlierTest(const ClusterTree& tree, const PointData& data,
                const InlierTestOptions& options, int threads)
{
  std::vector<NodeId> cut;
  if (tree.empty())
    return cut;
  const int nthreads = threads > 0 ? threads : omp_get_max_threads();
  const DescriptionLengthOptions mdl = descriptionLengthOptions(options);
  const auto explained = [&](NodeId n) {
    if (tree.isLeaf(n))
      return true;
    const PointSpan pts = tree.points(n);
    bool ok = testInliers(data, pts.begin(), pts.size(), options).explained;
    // An explained node still splits when its two children describe it better: the
    // node's range holds the left child's points first.
    if (ok && options.use_description_length && pts.size() >= 16)
      ok = !compareSplit(data, pts.begin(), pts.size(), tree.size(tree.children(n)[0]), mdl)
                .splitIsBetter();
    return ok;
  };
  // The larger child, when the other is small enough to make the node a spine link.
  const auto spineChild = [&](NodeId n) {
    const auto kids = tree.children(n);
    const bool left_big = tree.size(kids[0]) >= tree.size(kids[1]);
    const NodeId big = left_big ? kids[0] : kids[1], small = left_big ? kids[1] : kids[0];
    return static_cast<double>(tree.size(small)) <
                   options.spine_fraction * static_cast<double>(tree.size(n))
               ? big
               : kNoNode;
  };
  // Tests one frontier node; on failure adds what is to be tried next to `next`.
  const auto visit = [&](NodeId n, std::vector<NodeId>& found, std::vector<NodeId>& next) {
    if (explained(n)) {
      found.push_back(n);
      return;
    }
    std::vector<NodeId> spine = { n }; // spine[0] failed
    for (NodeId c = spineChild(n); c != kNoNode && !tree.isLeaf(c); c = spineChild(c))
      spine.push_back(c);
    // The first explained link: galloping from the top, then bisection between the last
    // failure and the first success (spine.size() when every link tested fails).
    std::size_t failed = 0, first_ok = spine.size();
    for (std::size_t step = 1; first_ok == spine.size() && failed + 1 < spine.size();
         step *= 2) {
      const std::size_t at = std::min(failed + step, spine.size() - 1);
      (explained(spine[at]) ? first_ok : failed) = at;
    }
    while (first_ok < spine.size() && first_ok - failed > 1) {
      const std::size_t mid = failed + (first_ok - failed) / 2;
      (explained(spine[mid]) ? first_ok : failed) = mid;
    }
    // The links above the explained one failed: their small children are tried next; with
    // none explained, the last link splits as a node that failed.
    const std::size_t failing = first_ok < spine.size() ? first_ok : spine.size() - 1;
    for (std::size_t j = 0; j < failing; ++j) {
      const auto kids = tree.children(spine[j]);
      next.push_back(kids[0] == spine[j + 1] ? kids[1] : kids[0]);
    }
    if (first_ok < spine.size()) {
      found.push_back(spine[first_ok]);
    } else {
      const auto kids = tree.children(spine.back());
      next.push_back(kids[0]);
      next.push_back(kids[1]);
    }
  };
  std::vector<NodeId> frontier = { tree.root() }, next;
  std::vector<std::vector<NodeId>> found, after;
  while (!frontier.empty()) {
    found.assign(frontier.size(), {});
    after.assign(frontier.size(), {});
#pragma omp parallel for schedule(dynamic) num_threads(nthreads)
    for (std::size_t i = 0; i < frontier.size(); ++i)
      visit(frontier[i], found[i], after[i]);
    next.clear();
    for (std::size_t i = 0; i < frontier.size(); ++i) {
      cut.insert(cut.end(), found[i].begin(), found[i].end());
      next.insert(next.end(), after[i].begin(), after[i].end());
    }
    frontier.swap(next);
  }
  std::sort(cut.begin(), cut.end());
  return cut;
}

} // namespace hps
