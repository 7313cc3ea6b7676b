#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "core/study/analysis.h"
#include "core/util/error.h"
#include "core/capture/marker_data.h"
#include "core/util/random.h"
#include "core/capture/stabilizer.h"
#include "same_bits.h"

using namespace markerlab;

namespace {

Eigen::Matrix3d rotationAbout(const Eigen::Vector3d& axis, double radians) {
  return Eigen::AngleAxisd(radians, axis.normalized()).toRotationMatrix();
}

}  // namespace

TEST(Stabilizer, FitRigidRecoversAKnownMotionExactly) {
  Random random(7);
  Eigen::Matrix3Xd points(3, 5);
  for (int i = 0; i < points.cols(); ++i)
    points.col(i) << 100 * random.uniform(), 100 * random.uniform(), 100 * random.uniform();
  const Eigen::Matrix3d r = rotationAbout({0.3, -1.0, 0.2}, 0.7);
  const Eigen::Vector3d t(12.5, -300.0, 1500.0);
  const Eigen::Matrix3Xd moved = (r * points).colwise() + t;
  const RigidTransform fit = fitRigid(moved, points);  // undo the motion
  EXPECT_LT((fit.rotation - r.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((fit.translation - (-r.transpose() * t)).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(fit.rotation.determinant(), 1.0, 1e-12);
}

TEST(Stabilizer, NeverReturnsAReflection) {
  // Mirror-imaged points: the best proper rotation, not the reflection, must come back.
  Eigen::Matrix3Xd a(3, 4), b(3, 4);
  a << 0, 1, 0, 0,  //
      0, 0, 1, 0,   //
      0, 0, 0, 1;
  b = a;
  b.row(0) *= -1.0;
  EXPECT_NEAR(fitRigid(a, b).rotation.determinant(), 1.0, 1e-12);
}

TEST(Stabilizer, RemovesRigidHeadMotionFromEveryMarker) {
  // Four head markers and two face markers that move only by a known "expression".
  const int frames = 50;
  Eigen::Matrix3Xd rest(3, 6);
  rest << 0, 80, -80, 0, 20, -20,  //
      120, 60, 60, 0, -40, -40,    //
      30, -20, -20, 100, 90, 90;
  FrameMatrix positions(frames, 18);
  FrameMatrix expected(frames, 18);
  for (int f = 0; f < frames; ++f) {
    const Eigen::Matrix3d r = rotationAbout({std::sin(f), 1.0, 0.3 * f}, 0.02 * f);
    const Eigen::Vector3d t(f * 1.5, 1500 - f, 200 + 0.3 * f * f);
    for (int m = 0; m < 6; ++m) {
      Eigen::Vector3d p = rest.col(m);
      if (m >= 4) p.y() -= 0.2 * f;  // the jaw opens
      expected.block<1, 3>(f, 3 * m) = p.transpose();
      positions.block<1, 3>(f, 3 * m) = (r * p + t).transpose();
    }
  }
  positions.block<1, 3>(10, 3 * 5).setConstant(std::nan(""));  // a gap stays a gap
  const StabilisedTake s = stabilise(positions, {0, 1, 2, 3}, rest.leftCols(4));
  EXPECT_EQ(s.framesSkipped, 0);
  EXPECT_LT(s.headResidualRmsMm, 1e-9);
  for (int f = 0; f < frames; ++f)
    for (int m = 0; m < 6; ++m) {
      if (f == 10 && m == 5) {
        EXPECT_FALSE(sampleValid(s.positionsMm, f, m));
        continue;
      }
      EXPECT_LT((s.positionsMm.block<1, 3>(f, 3 * m) - expected.block<1, 3>(f, 3 * m))
                    .cwiseAbs()
                    .maxCoeff(),
                1e-9)
          << "frame " << f << " marker " << m;
    }
}

TEST(Stabilizer, FramesWithFewerThanThreeHeadMarkersAreSkippedAndCounted) {
  Eigen::Matrix3Xd rest = Eigen::Matrix3Xd::Random(3, 4) * 100;
  FrameMatrix positions(3, 12);
  for (int f = 0; f < 3; ++f)
    for (int m = 0; m < 4; ++m) positions.block<1, 3>(f, 3 * m) = rest.col(m).transpose();
  positions.block<1, 6>(1, 0).setConstant(std::nan(""));  // two of four head markers lost
  const StabilisedTake s = stabilise(positions, {0, 1, 2, 3}, rest);
  EXPECT_EQ(s.framesSkipped, 1);  // two valid head markers cannot fix a rotation
  EXPECT_EQ(s.frameValid, (std::vector<char>{1, 0, 1}));
  EXPECT_FALSE(sampleValid(s.positionsMm, 1, 3));  // left out, not zero-filled
  EXPECT_TRUE(sampleValid(s.positionsMm, 2, 3));
}

TEST(Stabilizer, CollinearHeadMarkersCannotFixARotation) {
  Eigen::Matrix3Xd line(3, 3), triangle(3, 3);
  line << 0, 50, 100, 0, 0.1, 0.2, 0, 0, 0;
  triangle << 0, 50, 100, 0, 40, 0, 0, 0, 0;
  EXPECT_TRUE(collinear(line));
  EXPECT_FALSE(collinear(triangle));
  FrameMatrix positions(2, 9);
  for (int m = 0; m < 3; ++m) {
    positions.block<1, 3>(0, 3 * m) = triangle.col(m).transpose();
    positions.block<1, 3>(1, 3 * m) = line.col(m).transpose();
  }
  const StabilisedTake s = stabilise(positions, {0, 1, 2}, triangle);
  EXPECT_EQ(s.frameValid, (std::vector<char>{1, 0}));
  EXPECT_EQ(s.framesSkipped, 1);
}

TEST(Stabilizer, AnyThreeValidHeadMarkersStabiliseAFrame) {
  // Five head markers, two of them lost in turn (a different pair every frame), and one face
  // marker: every frame still has 3 valid head markers and is stabilised exactly.
  Eigen::Matrix3Xd rest(3, 6);
  rest << 0, 80, -80, 0, 40, 10,  //
      120, 60, 60, 0, 100, -40,   //
      30, -20, -20, 100, 60, 90;
  const int frames = 10;
  FrameMatrix positions(frames, 18);
  for (int f = 0; f < frames; ++f) {
    const Eigen::Matrix3d r = rotationAbout({1.0, 0.2 * f, -0.5}, 0.05 * f);
    const Eigen::Vector3d t(3.0 * f, -2.0 * f, 700.0);
    for (int m = 0; m < 6; ++m) positions.block<1, 3>(f, 3 * m) = (r * rest.col(m) + t).transpose();
    positions.block<1, 3>(f, 3 * (f % 5)).setConstant(std::nan(""));
    positions.block<1, 3>(f, 3 * ((f + 2) % 5)).setConstant(std::nan(""));
  }
  const StabilisedTake s = stabilise(positions, {0, 1, 2, 3, 4}, rest.leftCols(5));
  EXPECT_EQ(s.framesSkipped, 0);
  EXPECT_EQ(s.frameValid, std::vector<char>(frames, 1));
  EXPECT_LT(s.headResidualMaxMm, 1e-9);
  for (int f = 0; f < frames; ++f)
    EXPECT_LT((s.positionsMm.block<1, 3>(f, 15).transpose() - rest.col(5)).cwiseAbs().maxCoeff(),
              1e-9)
        << "frame " << f;
}

TEST(Stabilizer, AFrameRangeWithoutHeadMarkersIsSkippedAndCountedNotZeroFilled) {
  Eigen::Matrix3Xd rest = Eigen::Matrix3Xd::Random(3, 5) * 100;
  FrameMatrix positions(20, 15);
  for (int f = 0; f < 20; ++f)
    for (int m = 0; m < 5; ++m) positions.block<1, 3>(f, 3 * m) = rest.col(m).transpose();
  positions.block(5, 0, 8, 12).setConstant(std::nan(""));  // frames 5..12: no head marker
  const StabilisedTake s = stabilise(positions, {0, 1, 2, 3}, rest.leftCols(4));
  EXPECT_EQ(s.framesSkipped, 8);
  for (int f = 0; f < 20; ++f) {
    EXPECT_EQ(s.frameValid[f] != 0, f < 5 || f > 12) << f;
    // The face marker was seen in every frame, but a frame without a head pose has no place
    // for it: a gap, never 0.
    EXPECT_EQ(sampleValid(s.positionsMm, f, 4), f < 5 || f > 12) << f;
  }
}

TEST(Stabilizer, ReferencePoseOfAPlainCaptureIsTheFirstFrameWithEveryHeadMarker) {
  // Four head markers under a known rigid motion per frame; marker 3 is lost in frames 0-1.
  Eigen::Matrix3Xd rest(3, 4);
  rest << 0, 80, -80, 0,  //
      120, 60, 60, 0,     //
      30, -20, -20, 100;
  FrameMatrix positions(6, 12);
  for (int f = 0; f < 6; ++f) {
    const Eigen::Matrix3d r = rotationAbout({0.2, 1.0, 0.1 * f}, 0.1 * f);
    const Eigen::Vector3d t(5.0 * f, 0.0, -3.0 * f);
    for (int m = 0; m < 4; ++m) positions.block<1, 3>(f, 3 * m) = (r * rest.col(m) + t).transpose();
  }
  const FrameMatrix complete = positions;
  positions.block<2, 3>(0, 9).setConstant(std::nan(""));
  const std::vector<int> head = {0, 1, 2, 3};
  // Plain capture (formats.md): frame 2, the first with all four.
  const Eigen::Matrix3Xd plain = referenceHead(positions, head, -1, "take t");
  EXPECT_LT((plain - markerColumns(complete, 2, head)).cwiseAbs().maxCoeff(), 1e-12);
  // With a basis: its neutral frame 0, marker 3 brought in from frame 2 by the rigid fit on
  // the three markers the frames share, which here puts it exactly where it was.
  const Eigen::Matrix3Xd neutral = referenceHead(positions, head, 0, "basis take b");
  EXPECT_LT((neutral - markerColumns(complete, 0, head)).cwiseAbs().maxCoeff(), 1e-9);
  // No frame with every head marker: the first with 3, the missing one stays NaN.
  positions.block<6, 3>(0, 9).setConstant(std::nan(""));
  const Eigen::Matrix3Xd three = referenceHead(positions, head, -1, "take t");
  EXPECT_LT((three.leftCols(3) - markerColumns(complete, 0, {0, 1, 2})).cwiseAbs().maxCoeff(),
            1e-12);
  EXPECT_FALSE(three.col(3).allFinite());
  // No frame with 3: an error naming the take.
  positions.block<6, 3>(0, 6).setConstant(std::nan(""));
  try {
    referenceHead(positions, head, -1, "take t.c3d");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("take t.c3d: no frame has 3 valid head markers"),
              std::string::npos)
        << e.what();
  }
}

using markerlab::test::sameBits;

namespace {

// 8 markers moving rigidly with noise over 1000 frames (several blocks of frames), with gaps
// in every 7th and 13th frame and 20 frames without enough head markers.
FrameMatrix movingMarkers() {
  Random random(11);
  Eigen::Matrix3Xd rest(3, 8);
  for (int m = 0; m < 8; ++m)
    rest.col(m) << 100 * random.uniform(), 100 * random.uniform(), 100 * random.uniform();
  const int frames = 1000;  // several blocks of frames
  FrameMatrix positions(frames, 24);
  for (int f = 0; f < frames; ++f) {
    const Eigen::Matrix3d r = rotationAbout({1.0, 0.01 * f, -0.5}, 0.001 * f);
    const Eigen::Vector3d t(0.3 * f, -0.2 * f, 700.0);
    for (int m = 0; m < 8; ++m) {
      const Eigen::Vector3d noise(random.uniform(), random.uniform(), random.uniform());
      positions.block<1, 3>(f, 3 * m) = (r * rest.col(m) + t + 0.1 * noise).transpose();
    }
    if (f % 7 == 0) positions.block<1, 3>(f, 3 * (f % 4)).setConstant(std::nan(""));
    if (f % 13 == 0) positions.block<1, 3>(f, 3 * 6).setConstant(std::nan(""));
    if (f >= 300 && f < 320) positions.block<1, 9>(f, 0).setConstant(std::nan(""));  // skipped
  }
  return positions;
}

}  // namespace

// Chosen output markers and frames fitted on several threads give the numbers of the plain
// stabilisation of every marker, bit for bit: the same columns, the same skipped frames, the
// same residual sums (added in frame order whatever the split of the frames).
TEST(Stabilizer, OutputMarkersAndThreadsDoNotChangeABit) {
  const FrameMatrix positions = movingMarkers();
  const std::vector<int> head = {3, 0, 2, 1};
  const Eigen::Matrix3Xd reference = markerColumns(positions, 1, head);
  const StabilisedTake all = stabilise(positions, head, reference);
  ASSERT_EQ(all.framesSkipped, 20);
  const std::vector<int> output = {6, 4, 7, 1};
  for (int threads : {1, 2, 3, 8}) {
    const StabilisedTake s = stabilise(positions, head, reference, output, threads);
    EXPECT_TRUE(sameBits(s.positionsMm, markerBlocks(all.positionsMm, output))) << threads;
    EXPECT_EQ(s.frameValid, all.frameValid) << threads;
    EXPECT_EQ(s.framesSkipped, all.framesSkipped) << threads;
    EXPECT_TRUE(sameBits(s.headResidualRmsMm, all.headResidualRmsMm)) << threads;
    EXPECT_TRUE(sameBits(s.headResidualMaxMm, all.headResidualMaxMm)) << threads;
  }
}

// Written over the take's own samples, the stabilised markers are those of the copying fit, bit
// for bit, whichever markers are kept and in whatever order: output marker i lands in columns
// that other output or head markers are read from (marker 1 is both), and all of them are
// read before any is written. The take's buffer is handed on, so it comes back empty.
TEST(Stabilizer, InPlaceOverTheTakesSamplesGivesTheCopysNumbers) {
  const FrameMatrix positions = movingMarkers();
  const std::vector<int> head = {3, 0, 2, 1};
  const Eigen::Matrix3Xd reference = markerColumns(positions, 1, head);
  for (const std::vector<int>& output :
       {std::vector<int>{6, 4, 7, 1}, std::vector<int>{7, 6, 5, 4, 3, 2, 1, 0},
        std::vector<int>{1, 0}, std::vector<int>{}}) {
    for (int threads : {1, 2}) {
      const StabilisedTake copied = stabilise(positions, head, reference, output, threads);
      FrameMatrix taken = positions;
      const StabilisedTake inPlace = stabiliseInPlace(taken, head, reference, output, threads);
      EXPECT_EQ(taken.size(), 0);
      EXPECT_EQ(inPlace.positionsMm.rows(), positions.rows());
      EXPECT_EQ(inPlace.positionsMm.cols(), 3 * static_cast<Eigen::Index>(output.size()));
      EXPECT_TRUE(sameBits(inPlace.positionsMm, copied.positionsMm)) << output.size();
      EXPECT_EQ(inPlace.frameValid, copied.frameValid);
      EXPECT_EQ(inPlace.framesSkipped, 20);
      EXPECT_TRUE(sameBits(inPlace.headResidualRmsMm, copied.headResidualRmsMm));
      EXPECT_TRUE(sameBits(inPlace.headResidualMaxMm, copied.headResidualMaxMm));
    }
  }
  FrameMatrix none(0, 24);
  EXPECT_EQ(stabiliseInPlace(none, head, reference, {6, 4}, 2).positionsMm.rows(), 0);
  FrameMatrix narrow = positions.leftCols(3);
  EXPECT_THROW(stabiliseInPlace(narrow, {0}, reference.leftCols(1), {0, 0}, 1), Error);
}
