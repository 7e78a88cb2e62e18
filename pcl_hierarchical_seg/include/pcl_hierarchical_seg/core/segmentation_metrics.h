#pragma once
/// \file segmentation_metrics.h
/// \brief Segmentation quality against ground truth: segment mIoU with Hungarian matching and
/// primitive-type accuracy (the measures the project's quality floors are stated in).

#include <pcl_hierarchical_seg/core/primitive.h>

#include <cstdint>
#include <vector>

namespace hps {

/// A labelled set of points: the ground truth of one primitive, or one predicted segment.
struct LabelledSegment
{
  std::vector<PointIndex> points; ///< may overlap other segments (shared CAD edges)
  PrimitiveType type = PrimitiveType::Plane;
};

struct SegmentationScore
{
  /// Mean over ground-truth segments of the IoU with the predicted segment matched to it
  /// (0 when none is), the matching maximising the total IoU (Hungarian).
  double mean_iou = 0;
  /// Fraction of the ground-truth points whose predicted segment has the (or, on a shared
  /// edge, one of the) ground-truth type(s). Points without a prediction count as wrong.
  double type_accuracy = 0;
  /// Fraction of matched ground-truth segments (IoU > 0.5) whose matched segment has its type.
  double segment_type_accuracy = 0;
  std::size_t ground_truth_segments = 0;
  std::size_t predicted_segments = 0;
  std::vector<double> iou;  ///< per ground-truth segment
  std::vector<int> matched; ///< per ground-truth segment: predicted index or -1
};

/// Scores `predicted` against `truth` over a cloud of `point_count` points.
SegmentationScore
scoreSegmentation(const std::vector<LabelledSegment>& truth,
                  const std::vector<LabelledSegment>& predicted, std::size_t point_count);

/// Segments from per-point labels and a type per label (labels >= types.size(), e.g.
/// 0xFFFFFFFF for outliers, are left out).
std::vector<LabelledSegment>
segmentsFromLabels(const std::vector<std::uint32_t>& labels,
                   const std::vector<PrimitiveType>& type_of_label);

/// How far two segmentations of the same points agree, whatever their label numbers: the
/// matched mean IoU of `other`'s segments against `reference`'s (types ignored).
double
labellingAgreement(const std::vector<std::uint32_t>& reference,
                   const std::vector<std::uint32_t>& other);

} // namespace hps
