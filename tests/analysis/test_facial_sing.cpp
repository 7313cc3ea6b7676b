// Stabilisation on a real capture: c3d.org's Facial-Sing (OptiTrack, 6 head + 31 face markers).
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numeric>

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

// The PCA input the analysis builds for a plain capture, built again from the take: the
// stabilised face markers with gaps up to maxGapFrames filled, complete frames only, in time
// order.
FrameMatrix completeFaceFrames(const Take& take, const Layout& layout, int maxGapFrames) {
  const FrameMatrix ordered = inLayoutOrder(take, layout);
  const std::vector<int> head = layout.headMarkers();
  const StabilisedTake s = stabilise(ordered, head, referenceHead(ordered, head, -1, take.source));
  FrameMatrix face = markerBlocks(s.positionsMm, layout.faceMarkers());
  fillShortGaps(face, maxGapFrames);
  std::vector<Eigen::Index> rows;
  for (Eigen::Index r = 0; r < face.rows(); ++r)
    if (s.frameValid[r] && face.row(r).allFinite()) rows.push_back(r);
  FrameMatrix complete(static_cast<Eigen::Index>(rows.size()), face.cols());
  for (std::size_t i = 0; i < rows.size(); ++i) complete.row(i) = face.row(rows[i]);
  return complete;
}

// An affine least-squares map from the selected markers (and 1) to `outputs` (columns of
// `face`), fitted on the first half of the frames with Eigen's SVD, and the squared error of
// its prediction of the second half. NaN when the first half has fewer frames than inputs.
double heldOutSquaredError(const FrameMatrix& face, const std::vector<int>& selected,
                           const std::vector<int>& outputs) {
  const Eigen::Index train = face.rows() / 2, test = face.rows() - train;
  const Eigen::Index inputs = 1 + 3 * static_cast<Eigen::Index>(selected.size());
  if (train < inputs) return std::nan("");
  Eigen::MatrixXd x(face.rows(), inputs), y(face.rows(), 3 * outputs.size());
  x.col(0).setOnes();
  for (std::size_t s = 0; s < selected.size(); ++s)
    x.middleCols(1 + 3 * s, 3) = face.middleCols(3 * selected[s], 3);
  for (std::size_t o = 0; o < outputs.size(); ++o)
    y.middleCols(3 * o, 3) = face.middleCols(3 * outputs[o], 3);
  const Eigen::MatrixXd map = x.topRows(train)
                                  .bdcSvd(Eigen::ComputeThinU | Eigen::ComputeThinV)
                                  .solve(y.topRows(train));
  return (x.bottomRows(test) * map - y.bottomRows(test)).squaredNorm();
}

// The reconstruction error as evaluation.h defines it, computed here: the markers not
// selected predicted by heldOutSquaredError's map, the selected ones reproduced exactly, as
// the RMS 3D distance over the held-out frames and all face markers.
double reconstructionErrorByHand(const FrameMatrix& face, const std::vector<int>& selected) {
  const int markers = static_cast<int>(face.cols() / 3);
  std::vector<int> others;
  for (int m = 0; m < markers; ++m)
    if (std::find(selected.begin(), selected.end(), m) == selected.end()) others.push_back(m);
  if (others.empty()) return 0.0;
  const Eigen::Index test = face.rows() - face.rows() / 2;
  return std::sqrt(heldOutSquaredError(face, selected, others) /
                   (static_cast<double>(test) * markers));
}

// Every sweep point's error is the one computed by hand (NaN where it is NaN).
void expectErrorsByHand(const ActorAnalysis& a, const FrameMatrix& face) {
  for (const SweepPoint& s : a.sweep) {
    const double byHand = reconstructionErrorByHand(face, s.faceMarkers);
    if (std::isnan(byHand)) {
      EXPECT_TRUE(std::isnan(s.error)) << s.faceMarkers.size() << " markers";
      continue;
    }
    // 1e-5: most errors agree to 1e-10, but a map with as many inputs as frames to fit on (13
    // markers on 40 frames) solves a square system, whose rounding the SVD and the analysis's
    // QR spread differently (6e-6 apart).
    EXPECT_NEAR(s.error, byHand, 1e-5 * (1.0 + byHand)) << s.faceMarkers.size() << " markers";
  }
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
  const FrameMatrix face = completeFaceFrames(study.actors[0].takes[0], study.actors[0].layout,
                                              p.maxGapFrames);
  ASSERT_EQ(face.rows(), a.framesUsed);
  expectErrorsByHand(a, face);
  // The analysis takes the complete set's error as 0 without a fit. With 1500 frames to fit
  // on, a map from all 31 markers to all 31 is determined, and it predicts the held-out half
  // exactly: the 0 is what the fit gives.
  std::vector<int> all(31);
  std::iota(all.begin(), all.end(), 0);
  ASSERT_EQ(a.sweep.back().faceMarkers, all);
  const double heldOutFrames = static_cast<double>(face.rows() - face.rows() / 2);
  const double fitted = std::sqrt(heldOutSquaredError(face, all, all) / (heldOutFrames * 31));
  EXPECT_LT(fitted, 1e-6);
  EXPECT_NEAR(a.sweep.back().error, fitted, 1e-6);
  // A handful of markers cannot predict 31 to a millimetre.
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
  // Every error as computed by hand. The complete set's 0 here comes from evaluation.h's rule
  // that selected markers are reproduced, not fitted (40 frames cannot determine its map);
  // PlainCaptureIsJudgedByReconstructionError shows a fit agrees where one is determined.
  const FrameMatrix face = completeFaceFrames(take, study.actors[0].layout, p.maxGapFrames);
  ASSERT_EQ(face.rows(), a.framesUsed);
  expectErrorsByHand(a, face);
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
