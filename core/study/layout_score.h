#pragma once
// Any layout scored as the selectors' sets are: its weight error against the complete set on
// every frame and per fold, per shape, and where it stands in the random band of its size.
#include <vector>

#include "core/study/analysis.h"

namespace markerlab {

struct LayoutScore {
  SelectedSet set;                 // error, errorHeldout (mean over the folds), shapeRmse
  double randomPercentile = 0.0;   // % of random layouts of its size with a lower error
  int randomDraws = 0;
  int randomFrameStride = 1;       // the percentile compares errors on every n-th frame
};

// The layout's face markers as ascending indices into the actor's face markers. Throws
// InputError naming the layout's file and the marker when the actor does not have one.
std::vector<int> layoutFaceMarkers(const ActorAnalysis& actor, const LayoutToCompare& layout);

// `prepared`: prepareActor's result for `actor` under `parameters` (basis, displacements,
// the complete set's weights). `faceMarkers`: ascending indices into its face markers.
// Throws InputError for an actor without scans (a plain capture has no weights to compare).
LayoutScore scoreLayout(const Actor& actor, const ActorAnalysis& prepared,
                        const std::vector<int>& faceMarkers, const AnalysisParameters& parameters,
                        const Progress* progress = nullptr);

}  // namespace markerlab
