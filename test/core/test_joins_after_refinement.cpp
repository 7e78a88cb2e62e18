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
