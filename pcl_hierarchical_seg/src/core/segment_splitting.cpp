#include <pcl_hierarchical_seg/core/description_length.h>
#include <pcl_hierarchical_seg/core/linear_algebra.h>
#include <pcl_hierarchical_seg/core/segment_splitting.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numeric>

namespace hps {

namespace {

constexpr double kTwoPi = 6.28318530717958647692;

// Sorts `order` by t; for an angle, starts it after the widest gap between consecutive
// angles (the wrap-around's gap included), where an open arc has its ends.
void
orderAlong(const std::vector<double>& t, bool angular, std::vector<std::size_t>& order)
{
  order.resize(t.size());
  std::iota(order.begin(), order.end(), std::size_t{ 0 });
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return t[a] < t[b]; });
  if (!angular || order.size() < 2)
    return;
  std::size_t start = 0;
  double widest = t[order.front()] + kTwoPi - t[order.back()];
  for (std::size_t i = 1; i < order.size(); ++i)
    if (t[order[i]] - t[order[i - 1]] > widest) {
      widest = t[order[i]] - t[order[i - 1]];
      start = i;
    }
  std::rotate(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(start), order.end());
}

// Running sums of a 2-D point set's first and second moments: the squared distances to its
// best line are the scatter matrix's smaller eigenvalue.
struct LineMoments
{
  double n = 0, x = 0, y = 0, xx = 0, xy = 0, yy = 0;
  void
  add(double px, double py)
  {
    n += 1;
    x += px;
    y += py;
    xx += px * px;
    xy += px * py;
    yy += py * py;
  }
  LineMoments
  operator-(const LineMoments& o) const
  {
    return { n - o.n, x - o.x, y - o.y, xx - o.xx, xy - o.xy, yy - o.yy };
  }
  double
  squaredResidual() const
  {
    if (n < 2)
      return 0.0;
    const double a = xx - x * x / n, b = xy - x * y / n, c = yy - y * y / n;
    const double half = 0.5 * (a - c);
    return std::max(0.0, 0.5 * (a + c) - std::sqrt(half * half + b * b));
  }
};

// The direction of the points' greatest spread.
Eigen::Vector3d
longestDirection(const PointData& data, const std::vector<PointIndex>& points)
{
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const PointIndex p : points)
    mean += data.positions[p];
  mean /= static_cast<double>(std::max<std::size_t>(points.size(), 1));
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const PointIndex p : points) {
    const Eigen::Vector3d d = data.positions[p] - mean;
    scatter += d * d.transpose();
  }
  return symmetricEigen3(scatter).vectors.col(2);
}

} // namespace

SegmentProfile
crossSection(const PointData& data, const std::vector<PointIndex>& points,
             const Eigen::Vector3d& axis)
{
  SegmentProfile profile;
  const std::size_t n = points.size();
  if (n == 0)
    return profile;
  const Eigen::Vector3d e1 = anyPerpendicular(axis), e2 = axis.cross(e1);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const PointIndex p : points)
    mean += data.positions[p];
  mean /= static_cast<double>(n);
  profile.x.resize(n);
  profile.y.resize(n);
  CircleFit2 circle;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d d = data.positions[points[i]] - mean;
    profile.x[i] = d.dot(e1);
    profile.y[i] = d.dot(e2);
    circle.add({ profile.x[i], profile.y[i] }, 1.0);
  }
  // Along the arc the section lies on: by the angle about its circle's centre, or, for a
  // section too straight to have one, along its own line.
  std::vector<double> t(n);
  Eigen::Vector2d centre;
  double radius = 0;
  const bool arc = circle.solve(centre, radius);
  Eigen::Vector2d along = Eigen::Vector2d::UnitX();
  if (!arc) {
    double a = 0, b = 0, c = 0;
    for (std::size_t i = 0; i < n; ++i) {
      a += profile.x[i] * profile.x[i];
      b += profile.x[i] * profile.y[i];
      c += profile.y[i] * profile.y[i];
    }
    along = Eigen::Vector2d(b, 0.5 * (c - a) + std::sqrt(0.25 * (c - a) * (c - a) + b * b));
    if (along.squaredNorm() == 0)
      along = Eigen::Vector2d::UnitX();
  }
  for (std::size_t i = 0; i < n; ++i)
    t[i] = arc ? std::atan2(profile.y[i] - centre.y(), profile.x[i] - centre.x())
               : along.x() * profile.x[i] + along.y() * profile.y[i];
  orderAlong(t, arc, profile.order);
  return profile;
}

SegmentProfile
meridianProfile(const Primitive& primitive, const PointData& data,
                const std::vector<PointIndex>& points)
{
  SegmentProfile profile;
  const std::size_t n = points.size();
  std::vector<double> t(n);
  profile.x.resize(n);
  profile.y.resize(n);
  if (const auto* cone = std::get_if<Cone>(&primitive)) {
    // Ordered along the cone's generator (sin, cos of the half-angle in rho, h).
    const double s = std::sin(cone->half_angle), c = std::cos(cone->half_angle);
    for (std::size_t i = 0; i < n; ++i) {
      const Meridian m = meridianOf(data.positions[points[i]] - cone->apex, cone->axis_dir);
      profile.x[i] = m.rho;
      profile.y[i] = m.h;
      t[i] = s * m.rho + c * m.h;
    }
    orderAlong(t, false, profile.order);
  } else if (const auto* torus = std::get_if<Torus>(&primitive)) {
    // Ordered by the angle about the generating circle's centre.
    for (std::size_t i = 0; i < n; ++i) {
      const Meridian m = meridianOf(data.positions[points[i]] - torus->center, torus->axis_dir);
      profile.x[i] = m.rho;
      profile.y[i] = m.h;
      t[i] = std::atan2(m.h, m.rho - torus->major_radius);
    }
    orderAlong(t, true, profile.order);
  } else {
    profile.x.clear();
    profile.y.clear();
  }
  return profile;
}

namespace {

// Prefix sums of the ordered profile's moments at every `stride`-th point and at the end
// (about the profile's mean, so that the differences keep their digits); `at` receives the
// point index of each prefix.
std::vector<LineMoments>
profilePrefix(const SegmentProfile& profile, std::size_t stride, std::vector<std::size_t>& at)
{
  const std::size_t n = profile.order.size();
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += profile.x[i];
    my += profile.y[i];
  }
  mx /= static_cast<double>(std::max<std::size_t>(n, 1));
  my /= static_cast<double>(std::max<std::size_t>(n, 1));
  std::vector<LineMoments> prefix(1);
  at.assign(1, 0);
  LineMoments running;
  for (std::size_t i = 0; i < n; ++i) {
    running.add(profile.x[profile.order[i]] - mx, profile.y[profile.order[i]] - my);
    if ((i + 1) % stride == 0 || i + 1 == n) {
      prefix.push_back(running);
      at.push_back(i + 1);
    }
  }
  return prefix;
}

} // namespace

TwoLineBreak
bestTwoLineBreak(const SegmentProfile& profile, std::size_t min_part)
{
  TwoLineBreak best;
  const std::size_t n = profile.order.size();
  min_part = std::max<std::size_t>(min_part, 2);
  if (n < 2 * min_part)
    return best;
  std::vector<std::size_t> at;
  const std::vector<LineMoments> prefix = profilePrefix(profile, 1, at);
  for (std::size_t b = min_part; b + min_part <= n; ++b) {
    const double r = prefix[b].squaredResidual() + (prefix[n] - prefix[b]).squaredResidual();
    if (r < best.residual) {
      best.residual = r;
      best.at = b;
    }
  }
  return best;
}

ThreeLineBreaks
bestThreeLineBreaks(const SegmentProfile& profile, std::size_t min_part, std::size_t max_steps)
{
  ThreeLineBreaks best;
  const std::size_t n = profile.order.size();
  min_part = std::max<std::size_t>(min_part, 2);
  if (n < 3 * min_part)
    return best;
  // Breaks on a grid of at most max_steps steps: the search over pairs is quadratic in it.
  const std::size_t stride = (n + max_steps - 1) / std::max<std::size_t>(max_steps, 1);
  std::vector<std::size_t> at;
  const std::vector<LineMoments> prefix =
      profilePrefix(profile, std::max<std::size_t>(stride, 1), at);
  const std::size_t m = prefix.size() - 1;
  for (std::size_t i = 1; i < m; ++i) {
    if (at[i] < min_part)
      continue;
    const double first = prefix[i].squaredResidual();
    for (std::size_t j = i + 1; j < m; ++j) {
      if (at[j] - at[i] < min_part)
        continue;
      if (n - at[j] < min_part)
        break;
      const double r = first + (prefix[j] - prefix[i]).squaredResidual() +
                       (prefix[m] - prefix[j]).squaredResidual();
      if (r < best.residual) {
        best.residual = r;
        best.at = { at[i], at[j] };
      }
    }
  }
  return best;
}

namespace {

// The least angle between neighbouring parts' primitives along their common boundary.
// Below it the parts are one face bent by the scanner rather than two faces met at an edge:
// a real depth scan's background plane, fitted as a slightly curved cone or cylinder, came
// apart into nearly parallel planes without it, while the shallowest edge of the
// generator's parts is v_block's 20-degree bevel.
constexpr double kMinCreaseDegrees = 10.0;
// Points on each side of a break whose normals measure the crease there.
constexpr std::size_t kCreaseSamples = 8;

// Whether the parts (compared, with their fits, at `breaks` of the ordered points) are
// faces: each explained within max_rms, each pair of neighbours meeting at
// kMinCreaseDegrees or more (the mean angle between the two primitives' normals at the
// points around their break).
bool
partsAreFaces(const PointData& data, const std::vector<PointIndex>& ordered,
              const std::vector<std::size_t>& breaks, const SplitComparison& c, double max_rms)
{
  if (c.part_fits.size() != breaks.size() + 1)
    return false;
  for (std::size_t i = 0; i <= breaks.size(); ++i) {
    const std::size_t from = i == 0 ? 0 : breaks[i - 1];
    const std::size_t to = i == breaks.size() ? ordered.size() : breaks[i];
    const PrimitiveEvaluator primitive(c.part_fits[i].primitive);
    double sum = 0;
    for (std::size_t k = from; k < to; ++k) {
      const double d = primitive.distance(data.positions[ordered[k]]);
      sum += d * d;
    }
    if (!(std::sqrt(sum / static_cast<double>(std::max<std::size_t>(to - from, 1))) <= max_rms))
      return false;
  }
  const double max_cos = std::cos(kMinCreaseDegrees * 3.14159265358979323846 / 180.0);
  for (std::size_t i = 0; i < breaks.size(); ++i) {
    const PrimitiveEvaluator a(c.part_fits[i].primitive), b(c.part_fits[i + 1].primitive);
    const std::size_t from = breaks[i] - std::min(breaks[i], kCreaseSamples);
    const std::size_t to = std::min(ordered.size(), breaks[i] + kCreaseSamples);
    double cos_sum = 0;
    for (std::size_t k = from; k < to; ++k) {
      const Eigen::Vector3d& p = data.positions[ordered[k]];
      cos_sum += std::abs(a.normalAt(p).dot(b.normalAt(p)));
    }
    if (cos_sum > max_cos * static_cast<double>(to - from))
      return false;
  }
  return true;
}

// One way the segment may be several faces: its points along a profile, and the types its
// straight pieces stand for.
struct ProfileHypothesis
{
  SegmentProfile profile;
  PrimitiveMask part_types = 0;
  TwoLineBreak two; ///< the profile's best two pieces
};

// The hypothesis for a segment fitted as `whole`. About a cone's or torus's axis the
// meridian's straight pieces are planes, cylinders and cones, the whole's own type left out:
// with it true faces came apart into pieces of themselves (noisy cup_socket's torus: 0.933 ->
// 0.859; a real depth scan's cylinder into two). Along a cylinder's axis the cross-section's
// pieces are planes: the section is taken about the fitted axis and about the segment's
// longest direction, the straighter of the two kept (under noise the fitted axis of a bevel
// and its land need not follow their edge, while a strip of two faces is longest along it).
// A cylinder's meridian too (a bore and its chamfer: a cylinder and a cone) split nothing at
// 30,000 points and lowered the noisy parts at 100,000 from 0.912 to 0.909.
ProfileHypothesis
hypothesisOf(const PrimitiveFit& whole, const PointData& data,
             const std::vector<PointIndex>& points, std::size_t min_part)
{
  ProfileHypothesis h;
  if (const auto* cylinder = std::get_if<Cylinder>(&whole.primitive)) {
    h.part_types = maskOf(PrimitiveType::Plane);
    for (const Eigen::Vector3d& axis : { cylinder->axis_dir, longestDirection(data, points) }) {
      SegmentProfile candidate = crossSection(data, points, axis);
      const TwoLineBreak two = bestTwoLineBreak(candidate, min_part);
      if (two.residual < h.two.residual) {
        h.two = two;
        h.profile = std::move(candidate);
      }
    }
    return h;
  }
  const PrimitiveMask about_axis = maskOf(PrimitiveType::Plane) |
                                   maskOf(PrimitiveType::Cylinder) |
                                   maskOf(PrimitiveType::Cone);
  h.profile = meridianProfile(whole.primitive, data, points);
  h.part_types = static_cast<PrimitiveMask>(about_axis & ~maskOf(whole.type()));
  h.two = bestTwoLineBreak(h.profile, min_part);
  return h;
}

// The profile split of `points` (fitted as `fit`) that describes them best: the breaks
// into two or three parts (empty when none beats the whole), `ordered` the points along
// the chosen profile and `part_types` the types its parts were judged as.
std::vector<std::size_t>
bestProfileSplit(const PointData& data, const std::vector<PointIndex>& points,
                 const PrimitiveFit& fit, const ProfileSplitOptions& options,
                 const DescriptionLengthOptions& mdl, std::vector<PointIndex>& ordered,
                 PrimitiveMask& part_types)
{
  const std::size_t min_part = options.min_part_points;
  const ProfileHypothesis h = hypothesisOf(fit, data, points, min_part);
  if (h.profile.order.size() != points.size())
    return {};
  ordered.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    ordered[i] = points[h.profile.order[i]];
  part_types = h.part_types;
  DescriptionLengthOptions judge = mdl;
  judge.part_primitives = h.part_types;
  judge.face_part_points = static_cast<std::size_t>(
      std::ceil(options.face_part_fraction * static_cast<double>(data.size())));
  judge.face_part_cost = options.face_part_cost;
  // Two pieces or three, whichever saves more nats (the whole and every alternative's parts
  // are fitted on one sample of the profile's order).
  std::vector<std::vector<std::size_t>> alternatives;
  if (h.two.at > 0)
    alternatives.push_back({ h.two.at });
  const ThreeLineBreaks three = bestThreeLineBreaks(h.profile, min_part);
  if (three.at[0] > 0)
    alternatives.push_back({ three.at[0], three.at[1] });
  if (alternatives.empty())
    return {};
  const std::vector<SplitComparison> compared =
      compareAlternatives(data, ordered.data(), ordered.size(), alternatives, judge);
  std::vector<std::size_t> best;
  double best_saving = 0;
  for (std::size_t a = 0; a < alternatives.size(); ++a) {
    const SplitComparison& c = compared[a];
    const double saving = c.whole - c.parts;
    if (saving > best_saving &&
        partsAreFaces(data, ordered, alternatives[a], c, options.max_part_rms)) {
      best_saving = saving;
      best = alternatives[a];
    }
  }
  return best;
}

} // namespace

std::size_t
splitCompositeSegments(const PointData& data, std::vector<std::uint32_t>& labels,
                       const InlierTestOptions& options, const ProfileSplitOptions& split,
                       std::vector<PrimitiveMask>* part_types)
{
  if (part_types)
    part_types->assign(labelCount(labels), kAllPrimitives);
  if (!options.use_description_length)
    return 0;
  const DescriptionLengthOptions mdl = descriptionLengthOptions(options);
  std::uint32_t next = labelCount(labels);
  std::vector<std::vector<PointIndex>> members(next);
  for (std::size_t p = 0; p < labels.size(); ++p)
    if (labels[p] != kUnlabelled)
      members[labels[p]].push_back(static_cast<PointIndex>(p));
  // Segments in label order, then their parts in the order they are made: the same labels
  // give the same splits.
  std::deque<std::pair<std::uint32_t, int>> pending;
  for (std::uint32_t l = 0; l < next; ++l)
    pending.emplace_back(l, 0);
  std::size_t splits = 0;
  std::vector<PointIndex> ordered;
  while (!pending.empty()) {
    const auto [label, depth] = pending.front();
    pending.pop_front();
    const std::vector<PointIndex>& points = members[label];
    if (points.size() < 2 * split.min_part_points)
      continue;
    const std::vector<PointIndex> strided =
        evenStride(points.data(), points.size(), mdl.fit_points);
    const PointSubset all = PointSubset::of(data, points.data(), points.size());
    const PrimitiveFit fit = fitSegment(
        strided.empty() ? all : all.withIndices(strided.data(), strided.size()), mdl.fit);
    if (!fit.ok() || fit.type() == PrimitiveType::Plane || fit.type() == PrimitiveType::Sphere)
      continue;
    PrimitiveMask judged = kAllPrimitives;
    std::vector<std::size_t> breaks =
        bestProfileSplit(data, points, fit, split, mdl, ordered, judged);
    if (breaks.empty())
      continue;
    // The first part keeps the label, each other takes a fresh one.
    breaks.insert(breaks.begin(), 0);
    breaks.push_back(ordered.size());
    for (std::size_t part = 0; part + 1 < breaks.size(); ++part) {
      const std::uint32_t target = part == 0 ? label : next++;
      if (part_types) {
        part_types->resize(next, kAllPrimitives);
        (*part_types)[target] = judged;
      }
      if (part > 0)
        members.emplace_back();
      std::vector<PointIndex>& mine = members[target];
      mine.assign(ordered.begin() + static_cast<std::ptrdiff_t>(breaks[part]),
                  ordered.begin() + static_cast<std::ptrdiff_t>(breaks[part + 1]));
      std::sort(mine.begin(), mine.end());
      for (const PointIndex p : mine)
        labels[p] = target;
      if (depth + 1 < split.max_depth)
        pending.emplace_back(target, depth + 1);
    }
    ++splits;
  }
  return splits;
}

} // namespace hps
