// Stabilisation on a real capture: c3d.org's Facial-Sing (OptiTrack, 6 head + 31 face markers).
#include <gtest/gtest.h>

#include <cmath>

#include "core/study/analysis.h"
#include "core/capture/marker_data.h"
#include "core/capture/stabilizer.h"
#include "io/layout_io.h"
#include "io/study_io.h"
#include "io/take_io.h"
#include "test_data.h"

using namespace markerlab;

namespace {

// Mean over face markers and axes of the standard deviation over the take (valid samples).
double meanSpreadMm(const FrameMatrix& positions, const std::vector<int>& face) {
  double sum = 0;
  int count = 0;
  for (int m : face)
    for (int a = 0; a < 3; ++a) {
      double s = 0, s2 = 0;
      int n = 0;
      for (int f = 0; f < positions.rows(); ++f) {
        const double v = positions(f, 3 * m + a);
        if (std::isfinite(v)) s += v, s2 += v * v, ++n;
      }
      const double mean = s / n;
      sum += std::sqrt(std::max(0.0, s2 / n - mean * mean));
      ++count;
    }
  return sum / count;
}

}  // namespace

TEST(FacialSing, StabilisationOnTheHeadMarkersRemovesTheHeadMotion) {
  MARKERLAB_REQUIRE_DATA(data);
  const Take take = readTake(data / "facial-sing" / "Facial-Sing.c3d");
  const Layout layout = readLayout(data / "facial-sing" / "facial-sing.layout.json");
  std::vector<std::string> ignored;
  const FrameMatrix ordered = inLayoutOrder(take, layout, &ignored);
  EXPECT_EQ(ignored, (std::vector<std::string>{"Unlabeled1"}));  // not in the layout
  const std::vector<int> head = layout.headMarkers(), face = layout.faceMarkers();
  ASSERT_EQ(head.size(), 6u);
  ASSERT_EQ(face.size(), 31u);
  const StabilisedTake s = stabilise(ordered, head, markerColumns(ordered, 0, head));
  EXPECT_EQ(s.framesSkipped, 0);
  // An independent Kabsch fit gives 1.17 mm RMS (max 3.5 mm); the head band is not rigid.
  EXPECT_LE(s.headResidualRmsMm, 1.3);
  EXPECT_GE(s.headResidualRmsMm, 1.0);
  // Our max is the largest single head-marker distance over the take (5.3 mm here, the head
  // band slipping), not a per-frame RMS.
  EXPECT_LE(s.headResidualMaxMm, 6.0);
  const double before = meanSpreadMm(ordered, face), after = meanSpreadMm(s.positionsMm, face);
  EXPECT_NEAR(before, 20.5, 0.5);
  EXPECT_LE(after, 3.5);
  RecordProperty("head_residual_rms_mm", std::to_string(s.headResidualRmsMm));
  RecordProperty("face_spread_mm", std::to_string(before) + " -> " + std::to_string(after));
  std::printf("Facial-Sing: head residual RMS %.3f mm (max %.2f), face spread %.2f -> %.2f mm\n",
              s.headResidualRmsMm, s.headResidualMaxMm, before, after);
}

TEST(FacialSing, PlainCaptureIsJudgedByReconstructionError) {
  MARKERLAB_REQUIRE_DATA(data);
  const Study study = readStudy(data / "facial-sing" / "facial-sing.study.json");
  ASSERT_EQ(study.actors.size(), 1u);
  ASSERT_TRUE(study.actors[0].isPlainCapture());
  AnalysisParameters p;
  p.pfa.restarts = 30;
  const ActorAnalysis a = analyzeActor(study.actors[0], p);
  EXPECT_EQ(a.metric, ErrorMetric::ReconstructionMm);
  EXPECT_FALSE(a.basis.has_value());
  // section5-1 and section6-1 have gaps of 188 and 192 frames (longer than --max-gap 30): the
  // frames they cover stay incomplete and are left out of the PCA, but not the others.
  EXPECT_GT(a.framesIncomplete, 188);
  EXPECT_LT(a.framesIncomplete, 500);
  EXPECT_EQ(a.framesUsed + a.framesIncomplete, 3000);
  ASSERT_TRUE(a.sweepComplete);
  // The complete set predicts itself; a handful of markers cannot predict 31 to a millimetre.
  EXPECT_LT(a.sweep.back().error, 1e-6);
  EXPECT_GT(a.sweep.front().error, 2.0);
  EXPECT_LT(a.sweep[a.best].error, a.sweep.front().error);
  std::printf("Facial-Sing: q %d, %zu k values, best %zu markers at %.3f mm\n", a.q, a.sweep.size(),
              a.sweep[a.best].faceMarkers.size(), a.sweep[a.best].error);
}

TEST(FacialSing, AShortPlainCaptureLeavesLargeSetsUndeterminedInsteadOfFailing) {
  MARKERLAB_REQUIRE_DATA(data);
  Study study = readStudy(data / "facial-sing" / "facial-sing.study.json");
  Take& take = study.actors[0].takes[0];
  take.positionsMm = FrameMatrix(take.positionsMm.topRows(80));  // 40 training frames
  AnalysisParameters p;
  p.pfa.restarts = 10;
  const ActorAnalysis a = analyzeActor(study.actors[0], p);
  ASSERT_TRUE(a.sweepComplete);
  EXPECT_EQ(a.sweep.back().error, 0.0);  // the complete set predicts itself
  bool undetermined = false;
  for (const auto& s : a.sweep)
    if (s.faceMarkers.size() * 3 + 1 > 40 && s.faceMarkers.size() < 31) {
      EXPECT_TRUE(std::isnan(s.error)) << s.faceMarkers.size() << " markers";
      undetermined = true;
    }
  EXPECT_TRUE(undetermined);
  ASSERT_GE(a.best, 0);
  EXPECT_TRUE(std::isfinite(a.sweep[a.best].error));
}
