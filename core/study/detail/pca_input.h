#pragma once
// The PCA input of one actor: its stabilised face markers with short gaps filled, complete
// frames only, read in place from the takes' face blocks. Internal to core/study/analysis.
#include <utility>
#include <vector>

#include "core/capture/marker_data.h"
#include "core/capture/take.h"
#include "core/selection/pca.h"

namespace markerlab::detail {

// The samples are the complete frames of the face blocks with their short gaps filled, but
// neither filled nor copied into a matrix of their own: a sample is its frame's row with the
// fills of that frame laid over it. So the blocks stay as stabilised (NaN gaps), and become
// the displacements after PCA without a second copy of the face (1.5 GiB at 1M frames).
struct PcaInput {
  std::vector<const FrameMatrix*> faces;    // per take: its face block, not owned
  std::vector<std::pair<int, int>> origin;  // per sample: (take, frame); in take and frame order
  std::vector<GapFill> fills;               // the samples' filled gap samples, in sample order
  std::vector<std::size_t> firstFill;       // per sample its first fill; then fills.size()
  Eigen::Index features = 0;                // 3 per face marker
  int framesIncomplete = 0;                 // valid frames left out for gaps longer than the fill
  int samplesFilled = 0;                    // gap samples interpolated (in every valid frame)

  Eigen::Index sampleCount() const { return static_cast<Eigen::Index>(origin.size()); }
  // Samples first .. first + count - 1, or with `rows` the samples rows[first ..], as the rows
  // of `block` (resized): the values a matrix of the filled complete frames holds, bit for bit.
  void copy(Eigen::Index first, Eigen::Index count, const std::vector<Eigen::Index>* rows,
            Eigen::MatrixXd& block) const;
};

// The samples of the face blocks (frames x 3 * face markers, NaN gaps; rows of `frameValid`
// 0 are left out), gaps of at most maxGapFrames filled as fillShortGaps fills them. The
// blocks must outlive the input and are not changed.
PcaInput pcaInputOf(const std::vector<const FrameMatrix*>& faces,
                    const std::vector<std::vector<char>>& frameValid, int maxGapFrames);

// The samples as one matrix, rows in sample order (a plain capture's reconstruction reads
// them so). The blocks are taken over (the same blocks as `input`'s, whose pointers are not
// read): each is filled and compacted in place, its samples moved up and the rest of it given
// back, and appended before the next is touched, so that the samples never coexist with a
// second copy of themselves.
FrameMatrix samplesMatrix(const PcaInput& input, std::vector<FrameMatrix> faces);

// PCA of the samples, or of the samples `rows` (ascending: a fold's training frames).
PcaResult principalComponentsOf(const PcaInput& input, double variance,
                                const std::vector<Eigen::Index>* rows = nullptr,
                                Eigen::Index blockFrames = 0);

}  // namespace markerlab::detail
