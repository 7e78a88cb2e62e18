#include <pcl_hierarchical_seg/core/hungarian.h>
#include <pcl_hierarchical_seg/core/segmentation.h>
#include <pcl_hierarchical_seg/core/segmentation_metrics.h>

#include <unordered_map>

namespace hps {

SegmentationScore
scoreSegmentation(const std::vector<LabelledSegment>& truth,
                  const std::vector<LabelledSegment>& predicted, std::size_t point_count)
{
  SegmentationScore score;
  score.ground_truth_segments = truth.size();
  score.predicted_segments = predicted.size();
  score.iou.assign(truth.size(), 0.0);
  score.matched.assign(truth.size(), -1);
  if (truth.empty())
    return score;

  // Which predicted segments hold each point (usually one).
  std::vector<std::vector<int>> owners(point_count);
  for (std::size_t s = 0; s < predicted.size(); ++s)
    for (PointIndex p : predicted[s].points)
      owners[p].push_back(static_cast<int>(s));

  // Intersections, sparse: each ground-truth segment meets few predicted ones.
  Eigen::MatrixXd iou = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(truth.size()),
                                              static_cast<Eigen::Index>(predicted.size()));
  for (std::size_t g = 0; g < truth.size(); ++g) {
    std::unordered_map<int, std::size_t> overlap;
    for (PointIndex p : truth[g].points)
      for (int s : owners[p])
        ++overlap[s];
    for (const auto& [s, inter] : overlap) {
      const double uni =
          static_cast<double>(truth[g].points.size() + predicted[s].points.size() - inter);
      iou(static_cast<Eigen::Index>(g), s) = static_cast<double>(inter) / uni;
    }
  }
  if (!predicted.empty()) {
    const std::vector<int> match = minimumCostAssignment(-iou);
    for (std::size_t g = 0; g < truth.size(); ++g) {
      if (match[g] >= 0 && iou(static_cast<Eigen::Index>(g), match[g]) > 0) {
        score.matched[g] = match[g];
        score.iou[g] = iou(static_cast<Eigen::Index>(g), match[g]);
      }
    }
  }
  double sum = 0;
  std::size_t confident = 0, confident_right = 0;
  for (std::size_t g = 0; g < truth.size(); ++g) {
    sum += score.iou[g];
    if (score.iou[g] > 0.5) {
      ++confident;
      confident_right += predicted[score.matched[g]].type == truth[g].type;
    }
  }
  score.mean_iou = sum / static_cast<double>(truth.size());
  score.segment_type_accuracy =
      confident ? static_cast<double>(confident_right) / confident : 0.0;

  // Per point: right when any predicted segment holding it has one of its true types.
  std::vector<std::uint8_t> true_types(point_count, 0); // bit mask of ground-truth types
  for (const LabelledSegment& g : truth)
    for (PointIndex p : g.points)
      true_types[p] |= maskOf(g.type);
  std::size_t labelled = 0, right = 0;
  for (std::size_t p = 0; p < point_count; ++p) {
    if (!true_types[p])
      continue;
    ++labelled;
    for (int s : owners[p])
      if (true_types[p] & maskOf(predicted[s].type)) {
        ++right;
        break;
      }
  }
  score.type_accuracy = labelled ? static_cast<double>(right) / labelled : 0.0;
  return score;
}

std::vector<LabelledSegment>
segmentsFromLabels(const std::vector<std::uint32_t>& labels,
                   const std::vector<PrimitiveType>& type_of_label)
{
  std::vector<LabelledSegment> segments(type_of_label.size());
  for (std::size_t s = 0; s < segments.size(); ++s)
    segments[s].type = type_of_label[s];
  for (std::size_t p = 0; p < labels.size(); ++p)
    if (labels[p] < segments.size())
      segments[labels[p]].points.push_back(static_cast<PointIndex>(p));
  return segments;
}

double
labellingAgreement(const std::vector<std::uint32_t>& reference,
                   const std::vector<std::uint32_t>& other)
{
  auto segments = [](const std::vector<std::uint32_t>& labels) {
    return segmentsFromLabels(labels, std::vector<PrimitiveType>(labelCount(labels)));
  };
  return scoreSegmentation(segments(reference), segments(other), reference.size()).mean_iou;
}

} // namespace hps
