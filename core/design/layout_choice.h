#pragma once
// The choice of a designed layout: which candidate sites, in mirror pairs and midline sites,
// recover a simulated performance's weights best with at most N face markers. The same greedy
// search as `analyze` (core/selection/greedy), on the simulated capture with the scan basis,
// judged against the weights that made it.
#include <vector>

#include "core/design/simulated_judge.h"
#include "core/selection/greedy.h"
#include "core/util/progress.h"

namespace markerlab {

struct DesignChoiceOptions {
  int maxFaceMarkers = 36;
  // Frames the greedy search judges its candidates on (every n-th frame, about this many);
  // the chosen set's error is reported over every frame.
  int screenFrames = 300;
  // Above this many times maxFaceMarkers, candidates are first thinned by the closed form of
  // the unconstrained solve alone (core/design/layout_choice.cpp); the greedy search starts
  // from what is left.
  double thinToFactor = 3.0;
  int threads = 0;  // 0: all cores; the result does not depend on it
};

struct DesignChoice {
  std::vector<int> sites;  // ascending site indices: the kept sites and the chosen units
  SetError error;          // over every frame of the capture it was chosen on
  int unitsAfterThinning = 0;
  // Greedy's sequence: the kept sites and the set of each number of units up to the choice
  // (ascending site indices, fewest first), the last one `sites`.
  std::vector<std::vector<int>> sequence;
  long evaluations = 0, screenEvaluations = 0;
};

// `units`: per unit its sites (ascending); `keptSites`: sites every set holds (a layout being
// extended), in no unit. Throws InputError when the kept sites alone fill maxFaceMarkers or
// there is no unit to choose.
DesignChoice chooseSites(const SimulatedJudge& judge, const std::vector<std::vector<int>>& units,
                         const std::vector<int>& keptSites, const DesignChoiceOptions& options,
                         const Progress* progress = nullptr);

// Backward elimination by the unconstrained closed form alone (A-optimal design: each step
// drops the unit whose loss raises sigma^2 trace((B_S^T B_S + ridge I)^-1) least, by a
// Woodbury downdate of the inverse) until the units hold at most `markers` markers. Returns
// the indices of the units left, ascending.
std::vector<int> thinUnitsByClosedForm(const WeightSolver& solver,
                                       const std::vector<std::vector<int>>& units,
                                       const std::vector<int>& keptSites, int markers,
                                       int threads);

}  // namespace markerlab
