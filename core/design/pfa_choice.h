#pragma once
// PFA as a designer (the poster's selector, core/selection/pfa, unchanged): PCA of the
// simulated capture at every candidate site (98 % of the variance), k-means on the rows of the
// eigenvector matrix with many restarts, pairs together, the most stable restart per k; the
// design takes the stable set of the largest k that fits the marker budget.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/design/simulated_judge.h"
#include "core/util/progress.h"

namespace markerlab {

struct PfaDesignOptions {
  int maxFaceMarkers = 36;
  double variance = 0.98;  // the poster's
  int restarts = 1000;     // the poster's k-means runs per k
  std::uint64_t seed = 1;
  int threads = 0;  // 0: all cores; the result does not depend on it
};

struct PfaDesignChoice {
  std::vector<int> sites;  // ascending site indices: the kept sites and the stable set's units
  SetError error;          // over every frame of the judge's capture
  int k = 0;               // the k whose stable set it is
  int q = 0;               // principal components kept
  double explainedVariance = 0.0;
  std::vector<int> kTried;  // every k run, in order
};

// `captureMm`: the simulated capture at the face candidate sites (frames x 3 per site, the
// sites `units` index; kept sites, which PFA does not see, come after them in the judge).
// k runs up from (budget / 2), where no stable set can exceed the budget, while the stable
// set fits; the first k whose set does not fit ends the search, and the last that fitted is
// the choice. Throws InputError when the kept sites fill the budget; Cancelled from progress.
PfaDesignChoice choosePfaSites(const SimulatedJudge& judge, const Eigen::MatrixXd& captureMm,
                               const std::vector<std::vector<int>>& units,
                               const std::vector<int>& keptSites, const PfaDesignOptions& options,
                               const Progress* progress = nullptr);

}  // namespace markerlab
