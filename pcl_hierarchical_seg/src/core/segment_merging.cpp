#include <pcl_hierarchical_seg/core/cluster_statistics.h>
#include <pcl_hierarchical_seg/core/description_length.h>
#include <pcl_hierarchical_seg/core/segment_merging.h>

#include <algorithm>
#include <map>
#include <mutex>
#include <numeric>
#include <omp.h>

namespace hps {

std::size_t
joinNeighbours(const PointData& data, const NeighbourGraph& graph,
               std::vector<std::uint32_t>& labels, std::size_t min_points,
               const UnionTest& union_passes, int threads)
{
  const std::uint32_t count = labelCount(labels);
  std::vector<std::vector<PointIndex>> members(count);
  // Members in place order (cluster_statistics.h), and segments ranked by size, then by
  // their first place: nothing here depends on the input's order.
  const std::vector<std::uint64_t> place = placeKeys(data.positions);
  std::vector<PointIndex> by_place(labels.size());
  std::iota(by_place.begin(), by_place.end(), 0);
  std::sort(by_place.begin(), by_place.end(), [&](PointIndex a, PointIndex b) {
    return place[a] != place[b] ? place[a] < place[b] : a < b;
  });
  for (const PointIndex p : by_place)
    if (labels[p] != kUnlabelled)
      members[labels[p]].push_back(p);
  // Shared boundary lengths (arcs of U between two segments), per segment.
  std::vector<std::map<std::uint32_t, std::size_t>> around(count);
  for (std::size_t p = 0; p < labels.size(); ++p)
    for (const PointIndex* q = graph.begin(p); q != graph.end(p); ++q)
      if (labels[p] != labels[*q] && labels[p] != kUnlabelled && labels[*q] != kUnlabelled)
        ++around[labels[p]][labels[*q]];
  std::vector<std::uint32_t> owner(count); // union-find of joined labels
  std::iota(owner.begin(), owner.end(), 0);
  auto find = [&](std::uint32_t l) {
    while (owner[l] != l)
      l = owner[l] = owner[owner[l]];
    return l;
  };
  // A pair's last failed test, with both sides' sizes then: retried only after a change.
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::pair<std::size_t, std::size_t>> failed;

  const int nthreads = std::max(threads > 0 ? threads : omp_get_max_threads(), 1);
  const std::size_t batch = static_cast<std::size_t>(nthreads);
  const auto sizesOf = [&](std::pair<std::uint32_t, std::uint32_t> key) {
    return std::make_pair(members[key.first].size(), members[key.second].size());
  };
  std::size_t joins = 0;
  std::vector<std::uint32_t> untried;
  std::vector<char> passed;
  std::vector<std::vector<PointIndex>> unions(batch); // a batch's candidate unions
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<std::uint32_t> order;
    for (std::uint32_t l = 0; l < count; ++l)
      if (find(l) == l && members[l].size() >= std::max<std::size_t>(min_points, 1))
        order.push_back(l);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
      if (members[a].size() != members[b].size())
        return members[a].size() < members[b].size();
      return place[members[a].front()] < place[members[b].front()];
    });
    for (std::uint32_t a : order) {
      if (find(a) != a)
        continue;
      std::vector<std::pair<std::size_t, std::uint32_t>> ranked;
      for (const auto& [other, arcs] : around[a])
        if (find(other) == other && other != a && members[other].size() >= min_points)
          ranked.emplace_back(arcs, other);
      std::sort(ranked.begin(), ranked.end(), [&](const auto& x, const auto& y) {
        if (x.first != y.first)
          return x.first > y.first;
        return place[members[x.second].front()] < place[members[y.second].front()];
      });
      untried.clear();
      for (const auto& [arcs, b] : ranked) {
        const auto key = std::minmax(a, b);
        const auto it = failed.find(key);
        if (it == failed.end() || it->second != sizesOf(key))
          untried.push_back(b);
      }
      // The untried neighbours in rank order, a batch on every thread at once: the tests
      // read only the member lists, which no test changes, so the first pass in rank order
      // is the join that testing one at a time makes, and the tests after it in its batch
      // are dropped untried. On the stereo mug scene, whose cut leaves thousands of fragments
      // with several failing candidates each, the joins were half of the time.
      std::uint32_t b = kUnlabelled;
      std::vector<PointIndex> joined;
      for (std::size_t start = 0; start < untried.size() && b == kUnlabelled; start += batch) {
        const std::size_t end = std::min(untried.size(), start + batch);
        passed.assign(end - start, 0);
#pragma omp parallel for schedule(dynamic, 1) num_threads(nthreads) if (end - start > 1)
        for (std::size_t i = start; i < end; ++i) {
          std::vector<PointIndex>& both = unions[i - start];
          both.assign(members[a].begin(), members[a].end());
          both.insert(both.end(), members[untried[i]].begin(), members[untried[i]].end());
          passed[i - start] = union_passes(both, members[a].size(), a, untried[i]);
        }
        for (std::size_t i = start; i < end && b == kUnlabelled; ++i) {
          const auto key = std::minmax(a, untried[i]);
          if (passed[i - start]) {
            b = untried[i];
            joined = std::move(unions[i - start]);
          } else {
            failed[key] = sizesOf(key);
          }
        }
      }
      if (b != kUnlabelled) {
        const std::uint32_t keep = members[a].size() >= members[b].size() ? a : b;
        const std::uint32_t gone = keep == a ? b : a;
        owner[gone] = keep;
        members[keep] = std::move(joined);
        members[gone].clear();
        // The kept segment's neighbours: both lists, without the two. The lists are
        // symmetric (U is), so only the gone segment's neighbours list it: walking every
        // list instead cost a pass over all segments a join (70 % of a noisy 300k-point
        // run, which joins thousands of fragments).
        for (const auto& [other, n] : around[gone]) {
          if (other == keep)
            continue;
          around[keep][other] += n;
          auto& list = around[other];
          list.erase(gone);
          list[keep] += n;
        }
        around[keep].erase(gone);
        around[gone].clear();
        ++joins;
        changed = true;
      }
    }
  }
  for (std::uint32_t& l : labels)
    if (l != kUnlabelled)
      l = find(l);
  return joins;
}

std::size_t
mergeExplainedNeighbours(const PointData& data, const NeighbourGraph& graph,
                         std::vector<std::uint32_t>& labels, const InlierTestOptions& options,
                         std::size_t min_points, int threads)
{
  const DescriptionLengthOptions mdl = descriptionLengthOptions(options);
  return joinNeighbours(
      data, graph, labels, min_points,
      [&](const std::vector<PointIndex>& joined, std::size_t size_a, std::uint32_t,
          std::uint32_t) {
        if (!testInliers(data, joined.data(), joined.size(), options).explained)
          return false;
        return !options.use_description_length ||
               !compareSplit(data, joined.data(), joined.size(), size_a, mdl).splitIsBetter();
      },
      threads);
}

std::size_t
mergeNeighboursWithRelativeNormals(const PointData& data, const NeighbourGraph& graph,
                                   std::vector<std::uint32_t>& labels,
                                   const InlierTestOptions& options, double normal_margin,
                                   std::size_t min_points, int threads)
{
  InlierTestOptions by_distance = options;
  by_distance.normal_fraction = 0; // the normals are read below, against the parts' own fits
  const DescriptionLengthOptions mdl = descriptionLengthOptions(options);
  // The weight of a set's points whose normals disagree with its own primitive; a segment's
  // members change only by growing, so its label and size name them.
  std::map<std::pair<std::uint32_t, std::size_t>, double> own_bent;
  std::mutex own_bent_lock; // the union tests run on several threads
  const auto bentOf = [&](const PointIndex* points, std::size_t count) {
    const InlierTestResult r = testInliers(data, points, count, by_distance);
    return (1 - r.normal_fraction) * weightSum(PointSubset::of(data, points, count));
  };
  const auto ownBent = [&](std::uint32_t label, const PointIndex* points, std::size_t count) {
    const auto key = std::make_pair(label, count);
    {
      const std::lock_guard<std::mutex> hold(own_bent_lock);
      const auto it = own_bent.find(key);
      if (it != own_bent.end())
        return it->second;
    }
    // Computed outside the lock; two threads computing one key get the same value.
    const double bent = bentOf(points, count);
    const std::lock_guard<std::mutex> hold(own_bent_lock);
    return own_bent[key] = bent;
  };
  return joinNeighbours(
      data, graph, labels, min_points,
      [&](const std::vector<PointIndex>& joined, std::size_t size_a, std::uint32_t a,
          std::uint32_t b) {
        const InlierTestResult whole =
            testInliers(data, joined.data(), joined.size(), by_distance);
        if (!whole.explained)
          return false;
        const double weight = weightSum(PointSubset::of(data, joined.data(), joined.size()));
        const double parts_bent = ownBent(a, joined.data(), size_a) +
                                  ownBent(b, joined.data() + size_a, joined.size() - size_a);
        if ((1 - whole.normal_fraction) * weight > parts_bent + normal_margin * weight)
          return false;
        return !options.use_description_length ||
               !compareSplit(data, joined.data(), joined.size(), size_a, mdl).splitIsBetter();
      },
      threads);
}

std::vector<bool>
smallSegments(const std::vector<std::uint32_t>& labels, std::size_t min_points)
{
  std::vector<std::size_t> size(labelCount(labels), 0);
  for (std::uint32_t l : labels)
    if (l != kUnlabelled)
      ++size[l];
  std::vector<bool> small(size.size());
  for (std::size_t l = 0; l < size.size(); ++l)
    small[l] = size[l] > 0 && size[l] < min_points;
  return small;
}

} // namespace hps
