// The PCA input (core/study/detail/pca_input): the samples read in place from the face blocks,
// their fills laid over the frames, are the rows that a separate copy of every filled block's
// complete frames held, as the analysis built them before, bit for bit and with the same
// origin, and so is their PCA; a short gap is filled by hand's interpolation, and the counts
// are the hand-counted ones.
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
struct CopiedInput {
  FrameMatrix samples;
  std::vector<std::pair<int, int>> origin;
  int framesIncomplete = 0;
  int samplesFilled = 0;
};

CopiedInput copiedInput(Faces faces, int maxGap) {
  CopiedInput in;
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

std::vector<const FrameMatrix*> pointers(const Faces& faces) {
  std::vector<const FrameMatrix*> out;
  for (const FrameMatrix& f : faces.blocks) out.push_back(&f);
  return out;
}

// Every way the analysis reads the samples gives the copy's rows: all of them, a subset by
// rows, the matrix built in place (which takes the blocks over), and PCA of them, on both of
// its paths (one block, and blocks of 64 frames).
void expectSameInput(const Faces& faces, int maxGap) {
  const CopiedInput copied = copiedInput(faces, maxGap);
  const detail::PcaInput in = detail::pcaInputOf(pointers(faces), faces.valid, maxGap);
  EXPECT_EQ(in.sampleCount(), copied.samples.rows());
  EXPECT_EQ(in.origin, copied.origin);
  EXPECT_EQ(in.framesIncomplete, copied.framesIncomplete);
  EXPECT_EQ(in.samplesFilled, copied.samplesFilled);
  Eigen::MatrixXd block;
  in.copy(0, in.sampleCount(), nullptr, block);
  EXPECT_TRUE(test::sameBits(block, Eigen::MatrixXd(copied.samples)));
  std::vector<Eigen::Index> odd;
  for (Eigen::Index r = 1; r < in.sampleCount(); r += 2) odd.push_back(r);
  ASSERT_GE(odd.size(), 2u);
  in.copy(1, static_cast<Eigen::Index>(odd.size()) - 1, &odd, block);
  Eigen::MatrixXd expected(static_cast<Eigen::Index>(odd.size()) - 1, copied.samples.cols());
  for (std::size_t i = 1; i < odd.size(); ++i)
    expected.row(static_cast<Eigen::Index>(i) - 1) = copied.samples.row(odd[i]);
  EXPECT_TRUE(test::sameBits(block, expected));
  if (copied.samples.rows() >= 2)
    for (Eigen::Index blockFrames : {Eigen::Index{0}, Eigen::Index{64}}) {
      const PcaResult fromCopy = principalComponents(copied.samples, 0.98, blockFrames);
      const PcaResult inPlace = detail::principalComponentsOf(in, 0.98, nullptr, blockFrames);
      EXPECT_TRUE(test::sameBits(fromCopy.eigenvalues, inPlace.eigenvalues));
      EXPECT_TRUE(test::sameBits(fromCopy.components, inPlace.components));
      FrameMatrix oddRows(static_cast<Eigen::Index>(odd.size()), copied.samples.cols());
      for (std::size_t i = 0; i < odd.size(); ++i)
        oddRows.row(static_cast<Eigen::Index>(i)) = copied.samples.row(odd[i]);
      const PcaResult oddOfCopy = principalComponents(oddRows, 0.98, blockFrames);
      const PcaResult oddInPlace = detail::principalComponentsOf(in, 0.98, &odd, blockFrames);
      EXPECT_TRUE(test::sameBits(oddOfCopy.eigenvalues, oddInPlace.eigenvalues));
      EXPECT_TRUE(test::sameBits(oddOfCopy.components, oddInPlace.components));
    }
  const FrameMatrix matrix = detail::samplesMatrix(in, faces.blocks);
  EXPECT_TRUE(test::sameBits(matrix, copied.samples));
}

}  // namespace

TEST(PcaInput, OneTakeReadInPlaceHoldsTheCopysRows) {
  const Faces faces = syntheticFaces({300});
  const Faces unread = faces;
  expectSameInput(faces, 30);
  const detail::PcaInput in = detail::pcaInputOf(pointers(faces), faces.valid, 30);
  // The block is not filled: frame 10's marker 1 is still the NaN of its gap.
  EXPECT_TRUE(std::isnan(faces.blocks[0](10, 3)));
  EXPECT_TRUE(test::sameBits(faces.blocks[0], unread.blocks[0]));
  // By hand: 300 frames, 43 of them (r % 7 == 3) not stabilised; of the rest those in frames
  // 50..89 lack marker 2 for good: 40 frames, 6 of them (52, 59, ..., 87) already out.
  EXPECT_EQ(in.framesIncomplete, 40 - 6);
  EXPECT_EQ(in.sampleCount(), 300 - 43 - 34);
  EXPECT_EQ(in.samplesFilled, 2);  // marker 1 in frames 10 and 11
  // Frame 11 (sample 9: frames 3 and 10 are out) has marker 1 interpolated between frames 9
  // and 12 at 2/3 of the way; frame 10 is not stabilised, so only frame 11's fill is kept.
  ASSERT_EQ(in.origin[9], std::make_pair(0, 11));
  EXPECT_EQ(in.fills.size(), 1u);
  Eigen::MatrixXd sample;
  in.copy(9, 1, nullptr, sample);
  for (int a = 0; a < 3; ++a) {
    const double before = faces.blocks[0](9, 3 + a), after = faces.blocks[0](12, 3 + a);
    EXPECT_NEAR(sample(0, 3 + a), before + (after - before) * 2.0 / 3.0, 1e-12);
  }
}

TEST(PcaInput, SeveralTakesReadInPlaceHoldTheCopysRows) {
  // An empty take, one of a few frames without gaps, and one whose every frame is out.
  Faces faces = syntheticFaces({250, 0, 17, 120, 9});
  for (char& v : faces.valid[4]) v = 0;
  for (int maxGap : {0, 1, 30}) {
    expectSameInput(faces, maxGap);
    const detail::PcaInput in = detail::pcaInputOf(pointers(faces), faces.valid, maxGap);
    EXPECT_EQ(in.origin.front(), std::make_pair(0, 0));
    EXPECT_EQ(in.origin.back().first, 3);
  }
  // The first take's rows are all left out: the samples start with the next one's.
  Faces firstOut = faces;
  for (char& v : firstOut.valid[0]) v = 0;
  expectSameInput(firstOut, 30);
  const detail::PcaInput in = detail::pcaInputOf(pointers(firstOut), firstOut.valid, 30);
  EXPECT_EQ(in.origin.front(), std::make_pair(2, 0));
}

TEST(PcaInput, NoTakeGivesNoSamples) {
  const detail::PcaInput in = detail::pcaInputOf({}, {}, 30);
  EXPECT_EQ(in.sampleCount(), 0);
  EXPECT_TRUE(in.origin.empty());
  EXPECT_EQ(detail::samplesMatrix(in, {}).rows(), 0);
}
