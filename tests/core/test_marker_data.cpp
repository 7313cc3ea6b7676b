// The gap report and the short-gap interpolation that feeds the PCA (marker_data.h).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/util/error.h"
#include "core/capture/marker_data.h"
#include "same_bits.h"

using namespace markerlab;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Two markers over 12 frames moving on straight lines: marker m in frame f is at
// (f, 10 m + 2 f, -f) mm, so a linear fill must give the true positions back exactly.
FrameMatrix lines() {
  FrameMatrix p(12, 6);
  for (int f = 0; f < 12; ++f)
    for (int m = 0; m < 2; ++m) p.block<1, 3>(f, 3 * m) << f, 10.0 * m + 2.0 * f, -f;
  return p;
}

void gap(FrameMatrix& p, int marker, int first, int last) {
  for (int f = first; f <= last; ++f) p.block<1, 3>(f, 3 * marker).setConstant(kNaN);
}

}  // namespace

TEST(GapReport, CountsInvalidFramesRunsAndTheLongestRun) {
  FrameMatrix p = lines();
  gap(p, 0, 0, 1);         // at the start
  gap(p, 0, 4, 6);         // inside
  gap(p, 0, 11, 11);       // at the end
  p(8, 3 * 1 + 2) = kNaN;  // one coordinate is enough to make a sample a gap
  const auto report = gapReport(p);
  ASSERT_EQ(report.size(), 2u);
  EXPECT_EQ(report[0].invalidFrames, 6);
  EXPECT_EQ(report[0].runs, 3);
  EXPECT_EQ(report[0].longestRun, 3);
  EXPECT_EQ(report[1].invalidFrames, 1);
  EXPECT_EQ(report[1].runs, 1);
  EXPECT_EQ(report[1].longestRun, 1);
}

// Picking marker blocks frame by frame gives what the column blocks hold, and a take in
// layout order is its markers picked at their layout positions.
TEST(MarkerBlocks, PicksTheColumnBlocksOfTheGivenMarkersInTheirOrder) {
  FrameMatrix p = lines();
  gap(p, 1, 3, 4);
  const FrameMatrix picked = markerBlocks(p, {1, 0, 1});
  ASSERT_EQ(picked.rows(), p.rows());
  ASSERT_EQ(picked.cols(), 9);
  for (int f = 0; f < p.rows(); ++f)
    for (int a = 0; a < 3; ++a) {
      EXPECT_TRUE(test::sameBits(picked(f, a), p(f, 3 + a)));  // NaN too
      EXPECT_EQ(picked(f, 3 + a), p(f, a));
      EXPECT_TRUE(test::sameBits(picked(f, 6 + a), p(f, 3 + a)));
    }
  EXPECT_EQ(markerBlocks(p, {}).cols(), 0);

  Take take;
  take.source = "t.c3d";
  take.markerNames = {"b", "extra", "a"};
  take.positionsMm = FrameMatrix(12, 9);
  take.positionsMm << p.middleCols(3, 3), FrameMatrix::Constant(12, 3, 5.0), p.leftCols(3);
  Layout layout;
  layout.markers.resize(2);
  layout.markers[0].name = "a";
  layout.markers[1].name = "b";
  std::vector<std::string> ignored;
  EXPECT_EQ(layoutMarkersInTake(take, layout, &ignored), (std::vector<int>{2, 0}));
  EXPECT_EQ(ignored, std::vector<std::string>{"extra"});
  const FrameMatrix ordered = inLayoutOrder(take, layout);
  ASSERT_EQ(ordered.cols(), 6);
  EXPECT_TRUE(test::sameBits(ordered, p));
  layout.markers[1].name = "c";
  EXPECT_THROW(layoutMarkersInTake(take, layout), InputError);
}

TEST(FillShortGaps, InterpolatesGapsUpToTheLimitAndNothingElse) {
  const FrameMatrix truth = lines();
  FrameMatrix p = truth;
  gap(p, 0, 0, 1);    // before the first valid sample: stays a gap
  gap(p, 0, 3, 5);    // 3 frames: filled with --max-gap 3
  gap(p, 1, 2, 5);    // 4 frames: longer than 3, stays a gap
  gap(p, 1, 8, 8);    // 1 frame: filled
  gap(p, 1, 10, 11);  // at the end: stays a gap
  const FrameMatrix damaged = p;
  const int filled = fillShortGaps(p, 3);
  EXPECT_EQ(filled, 4);
  for (int f = 3; f <= 5; ++f)
    EXPECT_LT((p.block<1, 3>(f, 0) - truth.block<1, 3>(f, 0)).cwiseAbs().maxCoeff(), 1e-12) << f;
  EXPECT_LT((p.block<1, 3>(8, 3) - truth.block<1, 3>(8, 3)).cwiseAbs().maxCoeff(), 1e-12);
  for (int f : {0, 1}) EXPECT_FALSE(sampleValid(p, f, 0)) << f;
  for (int f : {2, 3, 4, 5, 10, 11}) EXPECT_FALSE(sampleValid(p, f, 1)) << f;
  // Valid samples are never touched.
  for (int f = 0; f < 12; ++f)
    for (int m = 0; m < 2; ++m) {
      if (!sampleValid(damaged, f, m)) continue;
      EXPECT_TRUE((p.block<1, 3>(f, 3 * m) == truth.block<1, 3>(f, 3 * m))) << f << " " << m;
    }
}

TEST(FillShortGaps, ZeroLimitFillsNothing) {
  FrameMatrix p = lines();
  gap(p, 0, 5, 5);
  EXPECT_EQ(fillShortGaps(p, 0), 0);
  EXPECT_FALSE(sampleValid(p, 5, 0));
}
