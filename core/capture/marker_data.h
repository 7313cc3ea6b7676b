#pragma once
// Marker data in the order of the actor's layout, and the gap filling that PCA needs.
#include <string>
#include <vector>

#include "core/capture/layout.h"
#include "core/capture/take.h"

namespace markerlab {

// The take's samples re-ordered to the layout: column block m is layout marker m. Markers the
// take has but the layout does not name are dropped and their names returned in `ignored`.
// A layout marker missing from the take is an InputError naming marker and take.
FrameMatrix inLayoutOrder(const Take& take, const Layout& layout,
                          std::vector<std::string>* ignored = nullptr);

// Where each layout marker is in the take (marker m of the layout is marker result[m] of
// take.positionsMm), with `ignored` and the InputError of inLayoutOrder.
std::vector<int> layoutMarkersInTake(const Take& take, const Layout& layout,
                                     std::vector<std::string>* ignored = nullptr);

// The x y z columns of the given markers (indices into `positions`' marker blocks), in that
// order: column block i of the result is marker markers[i]. Copied frame by frame (one pass
// over the rows of both row-major matrices, not one strided pass per marker).
FrameMatrix markerBlocks(const FrameMatrix& positions, const std::vector<int>& markers);

// Per marker: number of invalid frames, number of gap runs and the longest run.
struct GapReport {
  int invalidFrames = 0;
  int runs = 0;
  int longestRun = 0;
};
std::vector<GapReport> gapReport(const FrameMatrix& positions);

// One interpolated sample of a short gap: marker `marker` in frame `frame`.
struct GapFill {
  int frame = 0;
  int marker = 0;
  double positionMm[3] = {0, 0, 0};
};

// The samples fillShortGaps writes, marker by marker and frames in order, without writing
// them: the interpolation reads only valid samples, so the values are the same bits.
std::vector<GapFill> shortGapFills(const FrameMatrix& positions, int maxGapFrames);

// Fills gaps of at most maxGapFrames frames by linear interpolation between the valid samples
// on either side, marker by marker. Longer gaps and gaps at the start or end of the take stay
// NaN: interpolating them would invent motion. Returns the number of samples filled.
int fillShortGaps(FrameMatrix& positions, int maxGapFrames);

inline bool sampleValid(const FrameMatrix& positions, int frame, int marker) {
  return std::isfinite(positions(frame, 3 * marker)) &&
         std::isfinite(positions(frame, 3 * marker + 1)) &&
         std::isfinite(positions(frame, 3 * marker + 2));
}

}  // namespace markerlab
