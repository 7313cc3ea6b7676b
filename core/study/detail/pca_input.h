#pragma once
// The PCA input of one actor: its stabilised face markers with short gaps filled, complete
// frames only. Internal to core/study/analysis.
#include <utility>
#include <vector>

#include "core/capture/take.h"

namespace markerlab::detail {

struct PcaInput {
  FrameMatrix samples;                      // complete frames, takes in order, frames in order
  std::vector<std::pair<int, int>> origin;  // per row of samples: (take, frame)
  int framesIncomplete = 0;                 // valid frames left out for gaps longer than the fill
  int samplesFilled = 0;                    // gap samples interpolated
};

// Takes over every take's stabilised face block (frames x 3 * face markers, NaN gaps; rows of
// `frameValid` 0 are left out): each is gap-filled and compacted in place, its complete rows
// moved up and the rest of it given back, and appended to the samples before the next take's
// is touched. So the samples never coexist with a second copy of themselves: at 1M frames one
// copy is 1.5 GiB. The rows are those a copy of every filled block's complete rows would hold,
// bit for bit and in the same order.
PcaInput pcaInputOf(std::vector<FrameMatrix> faces,
                    const std::vector<std::vector<char>>& frameValid, int maxGapFrames);

}  // namespace markerlab::detail
