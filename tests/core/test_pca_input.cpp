// The PCA input (core/study/detail/pca_input): the face blocks gap-filled and compacted in
// place give the rows that a separate copy of every filled block's complete frames held, as
// the analysis built them before, bit for bit and with the same origin; a short gap is filled
// by hand's interpolation, and the counts are the hand-counted ones.
#include <gtest/gtest.h>

#include <cmath>

#include "core/capture/marker_data.h"
#include "core/study/detail/pca_input.h"
#include "core/util/random.h"
#include "same_bits.h"

using namespace markerlab;

namespace {

struct Faces {
  std::vector<FrameMatrix> blocks;
  std::vector<std::vector<char>> valid;
};

// 4 face markers; per take a gap of 2 frames of marker 1 (filled), a gap of 40 frames of
// marker 2 (left: longer than the fill's 30), and every 7th frame not stabilised.
Faces syntheticFaces(const std::vector<int>& frames) {
  Random random(3, 1, 4);
  Faces out;
  for (int n : frames) {
    FrameMatrix f(n, 12);
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < 12; ++c) f(r, c) = 10.0 * c + 0.01 * r + random.normal();
    std::vector<char> valid(n, 1);
    for (int r = 0; r < n; ++r) valid[r] = r % 7 != 3;
    if (n > 20) f.block(10, 3, 2, 3).setConstant(std::nan(""));
    if (n > 100) f.block(50, 6, 40, 3).setConstant(std::nan(""));
    out.blocks.push_back(std::move(f));
    out.valid.push_back(std::move(valid));
  }
  return out;
}

// The PCA input as the analysis built it before: every block filled in place, then a second
// matrix with a copy of every complete valid row.
detail::PcaInput copiedInput(Faces faces, int maxGap) {
  detail::PcaInput in;
  long complete = 0;
  for (std::size_t t = 0; t < faces.blocks.size(); ++t) {
    in.samplesFilled += fillShortGaps(faces.blocks[t], maxGap);
    for (int r = 0; r < faces.blocks[t].rows(); ++r)
      if (faces.valid[t][r]) {
        if (faces.blocks[t].row(r).allFinite())
          ++complete;
        else
          ++in.framesIncomplete;
      }
  }
  in.samples.resize(complete, faces.blocks.empty() ? 0 : faces.blocks.front().cols());
  long row = 0;
  for (std::size_t t = 0; t < faces.blocks.size(); ++t)
    for (int r = 0; r < faces.blocks[t].rows(); ++r)
      if (faces.valid[t][r] && faces.blocks[t].row(r).allFinite()) {
        in.samples.row(row++) = faces.blocks[t].row(r);
        in.origin.emplace_back(static_cast<int>(t), r);
      }
  return in;
}

void expectSameInput(const detail::PcaInput& a, const detail::PcaInput& b) {
  EXPECT_EQ(a.samples.rows(), b.samples.rows());
  EXPECT_EQ(a.samples.cols(), b.samples.cols());
  EXPECT_TRUE(test::sameBits(a.samples, b.samples));
  EXPECT_EQ(a.origin, b.origin);
  EXPECT_EQ(a.framesIncomplete, b.framesIncomplete);
  EXPECT_EQ(a.samplesFilled, b.samplesFilled);
}

}  // namespace

TEST(PcaInput, OneTakeCompactedInPlaceHoldsTheCopysRows) {
  const Faces faces = syntheticFaces({300});
  const detail::PcaInput in = detail::pcaInputOf(faces.blocks, faces.valid, 30);
  expectSameInput(in, copiedInput(faces, 30));
  // By hand: 300 frames, 43 of them (r % 7 == 3) not stabilised; of the rest those in frames
  // 50..89 lack marker 2 for good: 40 frames, 6 of them (52, 59, ..., 87) already out.
  EXPECT_EQ(in.framesIncomplete, 40 - 6);
  EXPECT_EQ(in.samples.rows(), 300 - 43 - 34);
  EXPECT_EQ(in.samplesFilled, 2);  // marker 1 in frames 10 and 11
  // Frame 11 (row 9 of the samples: frames 3 and 10 are out) has marker 1 interpolated
  // between frames 9 and 12 at 2/3 of the way.
  ASSERT_EQ(in.origin[9], std::make_pair(0, 11));
  for (int a = 0; a < 3; ++a) {
    const double before = faces.blocks[0](9, 3 + a), after = faces.blocks[0](12, 3 + a);
    EXPECT_NEAR(in.samples(9, 3 + a), before + (after - before) * 2.0 / 3.0, 1e-12);
  }
}

TEST(PcaInput, SeveralTakesAppendedOneAfterTheOtherHoldTheCopysRows) {
  // An empty take, one of a few frames without gaps, and one whose every frame is out.
  Faces faces = syntheticFaces({250, 0, 17, 120, 9});
  for (char& v : faces.valid[4]) v = 0;
  for (int maxGap : {0, 1, 30}) {
    const detail::PcaInput in = detail::pcaInputOf(faces.blocks, faces.valid, maxGap);
    expectSameInput(in, copiedInput(faces, maxGap));
    EXPECT_EQ(in.origin.front(), std::make_pair(0, 0));
    EXPECT_EQ(in.origin.back().first, 3);
  }
  // The first take's rows are all left out: the samples start with the next one's.
  Faces firstOut = faces;
  for (char& v : firstOut.valid[0]) v = 0;
  const detail::PcaInput in = detail::pcaInputOf(firstOut.blocks, firstOut.valid, 30);
  expectSameInput(in, copiedInput(firstOut, 30));
  EXPECT_EQ(in.origin.front(), std::make_pair(2, 0));
}

TEST(PcaInput, NoTakeGivesNoSamples) {
  const detail::PcaInput in = detail::pcaInputOf({}, {}, 30);
  EXPECT_EQ(in.samples.rows(), 0);
  EXPECT_TRUE(in.origin.empty());
}
