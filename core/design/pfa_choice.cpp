#include "core/design/pfa_choice.h"

#include <algorithm>
#include <string>

#include "core/selection/pca.h"
#include "core/selection/pfa.h"
#include "core/util/error.h"

namespace markerlab {

PfaDesignChoice choosePfaSites(const SimulatedJudge& judge, const Eigen::MatrixXd& captureMm,
                               const std::vector<std::vector<int>>& units,
                               const std::vector<int>& keptSites, const PfaDesignOptions& options,
                               const Progress* progress) {
  const int kept = static_cast<int>(keptSites.size());
  const int budget = options.maxFaceMarkers - kept;
  if (budget < 1)
    throw InputError("the kept layout has " + std::to_string(kept) +
                     " face markers already: --markers " + std::to_string(options.maxFaceMarkers) +
                     " leaves none to add");
  if (units.empty()) throw InputError("no candidate sites to choose from");
  const FeatureGroups groups =
      featureGroupsOfMarkers(units, static_cast<int>(captureMm.cols() / 3));
  std::size_t largestUnit = 1;
  for (const std::vector<int>& unit : units) largestUnit = std::max(largestUnit, unit.size());
  if (std::find(groups.groupOfFeature.begin(), groups.groupOfFeature.end(), -1) !=
      groups.groupOfFeature.end())
    throw Error("PFA design: a capture column belongs to no unit");

  if (progress) progress->report("design: PCA of the simulated capture", 0.0);
  // Wider than tall (thousands of candidate coordinates, hundreds of frames): the covariance's
  // eigenvectors from the samples' SVD.
  const PcaResult pca = captureMm.rows() < captureMm.cols()
                            ? principalComponentsOfFewFrames(captureMm, options.variance)
                            : principalComponents(captureMm, options.variance);
  PfaDesignChoice out;
  out.q = pca.q;
  out.explainedVariance = pca.explainedVariance;

  const auto markers = [&](const std::vector<int>& set) {
    int n = 0;
    for (int u : set) n += static_cast<int>(units[u].size());
    return n;
  };
  PfaOptions pfa;
  pfa.restarts = options.restarts;
  pfa.seed = options.seed;
  pfa.threads = options.threads;
  pfa.stopWhenComplete = false;
  const int features = static_cast<int>(captureMm.cols());
  std::vector<int> best;
  for (int k = std::max(1, budget / static_cast<int>(largestUnit)); k <= std::min(budget, features);
       ++k) {
    pfa.kMin = pfa.kMax = k;
    const PfaSweep sweep = runPfa(pca.components, groups, pfa, progress);
    out.kTried.push_back(k);
    const std::vector<int>& stable = sweep.steps.front().stableGroups;
    if (markers(stable) > budget) break;
    best = stable;
    out.k = k;
  }
  if (best.empty())
    throw InputError("PFA: no stable set fits in " + std::to_string(budget) + " markers");
  out.sites = keptSites;
  for (int u : best) out.sites.insert(out.sites.end(), units[u].begin(), units[u].end());
  std::sort(out.sites.begin(), out.sites.end());
  out.error = judge.judge(out.sites);
  if (progress) progress->report("design: PFA chosen", 1.0);
  return out;
}

}  // namespace markerlab
