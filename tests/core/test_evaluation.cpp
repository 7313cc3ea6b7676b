#include <gtest/gtest.h>

#include <cmath>

#include "core/animation/basis.h"
#include "core/util/error.h"
#include "core/evaluation/evaluation.h"
#include "core/util/random.h"

using namespace markerlab;

TEST(Evaluation, WeightMseIsTheMeanOverFramesAndShapesLeavingOutNaN) {
  Eigen::MatrixXd w(2, 2), ref(2, 2);
  w << 0.5, 0.0, 1.0, std::nan("");
  ref << 0.0, 0.0, 0.5, 0.3;
  // (0.25 + 0 + 0.25) / 3 finite entries
  EXPECT_DOUBLE_EQ(weightMse(w, ref), 0.5 / 3.0);
  EXPECT_DOUBLE_EQ(weightRmse(w, ref), std::sqrt(0.5 / 3.0));
}

TEST(Evaluation, ReconstructionErrorIsZeroForLinearlyDependentMarkersAndGrowsWithNoise) {
  // Marker 1 = 2 * marker 0 + offset, marker 2 independent: from marker 0 alone, marker 1 is
  // predicted exactly, marker 2 not; from markers 0 and 2, everything is.
  Random random(3);
  const int frames = 400;
  FrameMatrix face(frames, 9);
  for (int f = 0; f < frames; ++f) {
    const Eigen::Vector3d a(random.normal(), random.normal(), random.normal());
    const Eigen::Vector3d c(random.normal(), random.normal(), random.normal());
    face.block<1, 3>(f, 0) = a.transpose();
    face.block<1, 3>(f, 3) = (2.0 * a + Eigen::Vector3d(10, 20, 30)).transpose();
    face.block<1, 3>(f, 6) = c.transpose();
  }
  EXPECT_LT(reconstructionErrorMm(face, {0, 2}), 1e-10);
  // From marker 0 only, marker 2 (unit variance per axis, independent) is predicted by its
  // mean: the error is its RMS 3D distance over 3 markers, about sqrt(3 / 3) = 1.
  EXPECT_NEAR(reconstructionErrorMm(face, {0}), 1.0, 0.15);
}

TEST(Evaluation, KneeRuleTakesThePointNearestTheIdealCorner) {
  // 10 face markers in all; errors normalised by the largest (0.4).
  const std::vector<CurvePoint> curve = {{2, 0.4}, {4, 0.1}, {6, 0.05}, {8, 0.04}, {10, 0.0}};
  // scores: 0.04+1 = 1.04; 0.16+0.0625 = 0.2225; 0.36+0.015625 = 0.3756; 0.64+0.01 = 0.65
  EXPECT_EQ(chooseBestSet(curve, 10, {}), 1);
  BestSetRule errorFirst;
  errorFirst.errorWeight = 10.0;  // 0.16 + 6.25 ; 0.36 + 1.5625 ; 0.64 + 1.0 = 1.64
  EXPECT_EQ(chooseBestSet(curve, 10, errorFirst), 3);
}

TEST(Evaluation, ThresholdRuleTakesTheFewestMarkersUnderTheThreshold) {
  const std::vector<CurvePoint> curve = {{2, 0.4}, {4, 0.1}, {4, 0.08}, {6, 0.05}, {10, 0.0}};
  BestSetRule rule;
  rule.kind = BestSetRuleKind::Threshold;
  rule.threshold = 0.09;
  bool met = false;
  EXPECT_EQ(chooseBestSet(curve, 10, rule, &met), 2);  // 4 markers, the lower error of the two
  EXPECT_TRUE(met);
  rule.threshold = 0.01;  // nothing incomplete is that good: the lowest error, flagged
  EXPECT_EQ(chooseBestSet(curve, 10, rule, &met), 3);
  EXPECT_FALSE(met);
}

TEST(Basis, HoldSpansThePlateauAndStopsAtTheRamps) {
  // One marker: rest 0 for frames 0..19, ramp up over 20..29, hold at 10 mm over 30..69,
  // ramp down 70..79, rest. At 100 Hz the cap of 0.5 s is 50 frames.
  const int frames = 100;
  FrameMatrix face = FrameMatrix::Zero(frames, 3);
  for (int f = 0; f < frames; ++f) {
    double x = 0;
    if (f >= 20 && f < 30) x = (f - 19) * 1.0;
    if (f >= 30 && f < 70) x = 10.0;
    if (f >= 70 && f < 80) x = 10.0 - (f - 69) * 1.0;
    face(f, 0) = x;
  }
  const BasisHold hold = findHold(face, 100.0, 50, {});
  // x reaches 10 at frame 29. The smoothed frame (mean of +-2) must stay within 1 mm of 10:
  // frame 29: mean(27..31) = (8+9+10+10+10)/5 = 9.4 -> in; 28: (7+8+9+10+10)/5 = 8.8 -> out;
  // frame 69: mean(67..71) = (10+10+10+9+8)/5 = 9.4 -> in; 70: (10+10+9+8+7)/5 = 8.8 -> out.
  EXPECT_EQ(hold.first, 29);
  EXPECT_EQ(hold.last, 69);
  BasisWindow fixed;
  fixed.fixed = true;
  fixed.fixedHalfWidth = 3;
  const BasisHold f = findHold(face, 100.0, 50, fixed);
  EXPECT_EQ(f.first, 47);
  EXPECT_EQ(f.last, 53);
  // The cap: a hold of the whole take at 10 Hz is at most +-5 frames.
  const BasisHold capped = findHold(FrameMatrix::Zero(100, 3), 10.0, 50, {});
  EXPECT_EQ(capped.first, 45);
  EXPECT_EQ(capped.last, 55);
}

TEST(Basis, ShapesAreHoldMeansMinusTheNeutral) {
  const int frames = 60;
  FrameMatrix face = FrameMatrix::Zero(frames, 6);
  for (int f = 30; f < 60; ++f) face.row(f) << 0, 5, 0, 1, 1, 1;
  face(40, 0) = std::nan("");  // a gap inside the hold is ignored
  face(40, 1) = std::nan("");
  face(40, 2) = std::nan("");
  const MocapBasis b = buildBasis(face, 100.0, 10, {{"open", 45}}, {}, {"m0", "m1"});
  ASSERT_EQ(b.shapesMm.cols(), 1);
  EXPECT_LT((b.shapesMm.col(0) - (Eigen::VectorXd(6) << 0, 5, 0, 1, 1, 1).finished())
                .cwiseAbs()
                .maxCoeff(),
            1e-12);
  EXPECT_EQ(b.neutralHold.first, 0);
  EXPECT_EQ(b.shapeHolds[0].last, 59);
}

TEST(Basis, ABasisFrameWithoutAnyValidFaceMarkerIsAnError) {
  FrameMatrix face = FrameMatrix::Zero(100, 3);
  for (int f = 48; f <= 52; ++f) face.row(f).setConstant(std::nan(""));
  EXPECT_THROW(findHold(face, 100.0, 50, {}), InputError);
  // One valid frame nearby is enough to define the reference.
  face.row(52).setZero();
  EXPECT_NO_THROW(findHold(face, 100.0, 50, {}));
}

TEST(Evaluation, ReconstructionErrorIsUndefinedWithTooFewFrames) {
  FrameMatrix face = FrameMatrix::Random(10, 12);  // 5 training frames, 1 + 9 inputs
  EXPECT_TRUE(std::isnan(reconstructionErrorMm(face, {0, 1, 2})));
  EXPECT_TRUE(std::isfinite(reconstructionErrorMm(face, {0})));
}
