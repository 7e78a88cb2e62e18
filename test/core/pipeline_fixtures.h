#pragma once
// Generated parts and the pipeline run on them, shared by the core tests of pipeline stages.
#include <pcl_hierarchical_seg/core/segmentation_metrics.h>
#include <pcl_hierarchical_seg/core/segmentation_pipeline.h>
#include <pcl_hierarchical_seg/generator/generator.h>

namespace hps_test {

inline hps::generator::GeneratedModel
generatedPart(const char* name, std::size_t points, double noise = 0)
{
  hps::generator::GeneratorOptions options;
  options.points = points;
  options.noise = noise;
  return hps::generator::generateModel(name, options);
}

/// The per-point geometry of the pipeline (before any provisional pass).
inline hps::PointGeometry
framedGeometry(const std::vector<Eigen::Vector3d>& positions,
               const hps::SegmentationParameters& params = {})
{
  const hps::NormalisedFrame frame = hps::NormalisedFrame::of(positions);
  std::vector<Eigen::Vector3d> framed(positions.size());
  for (std::size_t i = 0; i < framed.size(); ++i)
    framed[i] = frame.toFrame(positions[i]);
  const hps::KnnTable table = hps::computeKnnTable(framed, hps::knnColumns(params));
  return hps::computePointGeometry(std::move(framed), frame, table, params);
}

/// The pipeline on one part with two parameter sets, each scored against the truth.
struct TwoRuns
{
  hps::PipelineResult a, b;
  double miou_a = 0, miou_b = 0;
};

inline TwoRuns
runBoth(const hps::generator::GeneratedModel& m, const hps::SegmentationParameters& a,
        const hps::SegmentationParameters& b)
{
  TwoRuns r;
  r.a = hps::runSegmentationPipeline(m.points.positions, a);
  r.b = hps::runSegmentationPipeline(m.points.positions, b);
  r.miou_a = hps::labellingAgreement(m.labels, r.a.segmentation.labels);
  r.miou_b = hps::labellingAgreement(m.labels, r.b.segmentation.labels);
  return r;
}

} // namespace hps_test
