// The joins after Algorithm 2 on clean clouds (segmentTree, docs/SEGMENTATION.md "Joins after
// Algorithm 2"): pieces of one face that the joins before the refinement could not unite,
// because each carried a neighbour's points along its border, are united once Algorithm 2
// has straightened the borders.
#include <gtest/gtest.h>

#include <cstdio>

#include "pipeline_fixtures.h"

namespace {

struct CleanPart
{
  const char* model;
  std::size_t faces;
};

// Measured at 100,000 points before the joins after Algorithm 2: stepped_shaft 12 segments,
// mIoU 0.943 (its large end face and its shoulder face each in two planes); hex_nut 12
// segments, 0.963. After: 10 and 11 segments, 1.000 both.
const CleanPart kParts[] = { { "stepped_shaft", 10 }, { "hex_nut", 11 } };

} // namespace

TEST(JoinsAfterRefinement, CleanDenseFacesComeOutWhole)
{
  for (const CleanPart& part : kParts) {
    const hps::generator::GeneratedModel m = hps_test::generatedPart(part.model, 100000);
    const hps::PipelineResult r = hps::runSegmentationPipeline(m.points.positions, {});
    const double miou = hps::labellingAgreement(m.labels, r.segmentation.labels);
    std::printf("%s, clean, 100,000 points: %zu segments (%zu faces), mIoU %.3f\n", part.model,
                r.segmentation.segments.size(), part.faces, miou);
    EXPECT_EQ(r.segmentation.segments.size(), part.faces) << part.model;
    EXPECT_GE(miou, 0.99) << part.model;
  }
}

// The stages that run on several threads (the k-NN table, the per-point geometry, Algorithm
// 1's first phase, the cut's frontier, the fits of the segments) must give the segments of
// one thread. The noisy countersunk_plate joins hundreds of fragments after its cut.
TEST(JoinsAfterRefinement, TheSameSegmentsOnOneAndTwoThreads)
{
  const struct
  {
    const char* model;
    double noise;
  } runs[] = { { "countersunk_plate", 0.002 }, { "stepped_shaft", 0 } };
  for (const auto& run : runs) {
    const hps::generator::GeneratedModel m =
        hps_test::generatedPart(run.model, 30000, run.noise);
    hps::SegmentationParameters one, two;
    one.threads = 1;
    two.threads = 2;
    const hps::PipelineResult a = hps::runSegmentationPipeline(m.points.positions, one);
    const hps::PipelineResult b = hps::runSegmentationPipeline(m.points.positions, two);
    std::printf("%s, noise %g: %zu segments on one thread, %zu on two\n", run.model, run.noise,
                a.segmentation.segments.size(), b.segmentation.segments.size());
    EXPECT_GT(a.segmentation.segments.size(), 1u);
    EXPECT_EQ(a.segmentation.labels, b.segmentation.labels) << run.model;
  }
}
