#include <pcl_hierarchical_seg/core/component_bridges.h>

#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <boost/pending/disjoint_sets.hpp>

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <tuple>

namespace hps {

namespace {
namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using BoxPoint = bg::model::point<double, 3, bg::cs::cartesian>;
using Entry = std::pair<BoxPoint, PointIndex>;

BoxPoint
toBoxPoint(const Eigen::Vector3d& p)
{
  return BoxPoint(p.x(), p.y(), p.z());
}

/// Sets of more points than this find their bridge from the outside (see below).
constexpr std::size_t kLargeSet = 512;

/// A candidate bridge, ordered by length then indices (so that ties are deterministic).
struct Candidate
{
  double sq_length = std::numeric_limits<double>::infinity();
  PointIndex i = 0, j = 0;
  bool
  operator<(const Candidate& o) const
  {
    return std::tie(sq_length, i, j) < std::tie(o.sq_length, o.i, o.j);
  }
};
} // namespace

std::vector<std::pair<PointIndex, PointIndex>>
componentBridges(const std::vector<Eigen::Vector3d>& positions,
                 const std::vector<PointIndex>& component, std::size_t count)
{
  if (component.size() != positions.size())
    throw std::invalid_argument("componentBridges: one component label per point is needed");
  std::vector<std::pair<PointIndex, PointIndex>> bridges;
  if (count <= 1)
    return bridges;

  std::vector<Entry> entries;
  entries.reserve(positions.size());
  for (std::size_t p = 0; p < positions.size(); ++p)
    entries.emplace_back(toBoxPoint(positions[p]), static_cast<PointIndex>(p));
  const bgi::rtree<Entry, bgi::rstar<16>> tree(entries.begin(), entries.end());

  std::vector<std::size_t> rank(count), parent(count);
  boost::disjoint_sets<std::size_t*, std::size_t*> sets(rank.data(), parent.data());
  for (std::size_t c = 0; c < count; ++c)
    sets.make_set(c);

  std::size_t remaining = count;
  std::vector<std::size_t> set_of(positions.size()), set_size(count);
  while (remaining > 1) {
    std::fill(set_size.begin(), set_size.end(), 0);
    for (std::size_t p = 0; p < positions.size(); ++p) {
      set_of[p] = sets.find_set(component[p]);
      ++set_size[set_of[p]];
    }
    // Every set but the largest looks for its shortest way out; each such edge belongs to the
    // minimum spanning tree (cut property), and each set is joined to another.
    const std::size_t largest = static_cast<std::size_t>(
        std::max_element(set_size.begin(), set_size.end()) - set_size.begin());
    // A set's nearest foreign point, asked of the tree of every point with a predicate, walks
    // the set's own points first: m^2 for a set of m points (half the time of a 200,000-point
    // stereo scan with many components). So a large set is asked the other way round: its
    // own tree, queried from every point outside it, n log m.
    std::vector<Candidate> best(count);
    const auto offer = [&](std::size_t s, std::size_t p, PointIndex q) {
      Candidate c{ (positions[p] - positions[q]).squaredNorm(),
                   std::min<PointIndex>(static_cast<PointIndex>(p), q),
                   std::max<PointIndex>(static_cast<PointIndex>(p), q) };
      if (c < best[s])
        best[s] = c;
    };
    std::vector<Entry> found;
    for (std::size_t p = 0; p < positions.size(); ++p) {
      const std::size_t s = set_of[p];
      if (s == largest || set_size[s] > kLargeSet)
        continue;
      found.clear();
      tree.query(bgi::nearest(toBoxPoint(positions[p]), 1) &&
                     bgi::satisfies([&](const Entry& e) { return set_of[e.second] != s; }),
                 std::back_inserter(found));
      if (!found.empty())
        offer(s, p, found.front().second);
    }
    for (std::size_t s = 0; s < count; ++s) {
      if (s == largest || set_size[s] <= kLargeSet)
        continue;
      std::vector<Entry> own;
      own.reserve(set_size[s]);
      for (std::size_t p = 0; p < positions.size(); ++p)
        if (set_of[p] == s)
          own.push_back(entries[p]);
      const bgi::rtree<Entry, bgi::rstar<16>> set_tree(own.begin(), own.end());
      for (std::size_t q = 0; q < positions.size(); ++q) {
        if (set_of[q] == s)
          continue;
        found.clear();
        set_tree.query(bgi::nearest(toBoxPoint(positions[q]), 1), std::back_inserter(found));
        offer(s, found.front().second, static_cast<PointIndex>(q));
      }
    }
    std::vector<Candidate> round;
    for (std::size_t s = 0; s < count; ++s)
      if (std::isfinite(best[s].sq_length))
        round.push_back(best[s]);
    std::sort(round.begin(), round.end());
    for (const Candidate& c : round) {
      const std::size_t a = sets.find_set(component[c.i]), b = sets.find_set(component[c.j]);
      if (a == b)
        continue;
      sets.link(a, b);
      bridges.emplace_back(c.i, c.j);
      --remaining;
    }
  }
  return bridges;
}

} // namespace hps
