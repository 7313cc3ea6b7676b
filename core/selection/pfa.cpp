#include "core/selection/pfa.h"

#include <algorithm>
#include <string>

#include "core/util/error.h"
#include "core/selection/detail/kmeans_workspace.h"
#include "core/selection/kmeans.h"
#include "core/util/parallel.h"
#include "core/util/random.h"

namespace markerlab {

FeatureGroups featureGroupsOfMarkers(const std::vector<std::vector<int>>& markerGroups,
                                     int markerCount) {
  FeatureGroups groups;
  groups.groupCount = static_cast<int>(markerGroups.size());
  groups.groupOfFeature.assign(3 * static_cast<std::size_t>(markerCount), -1);
  for (std::size_t g = 0; g < markerGroups.size(); ++g)
    for (int m : markerGroups[g])
      for (int a = 0; a < 3; ++a)
        groups.groupOfFeature.at(3 * static_cast<std::size_t>(m) + a) = static_cast<int>(g);
  return groups;
}

std::vector<int> pfaRestart(const PointMatrix& points, const FeatureGroups& groups, int k,
                            std::uint64_t seed, int restart, int maxIterations, bool* converged) {
  // Each (seed, k, restart) has its own generator: any thread may run any restart.
  Random random(seed, static_cast<std::uint64_t>(k), static_cast<std::uint64_t>(restart));
  // The same draw and the same result as kMeans(points, k, random), from reused buffers.
  thread_local KMeansWorkspace workspace;
  thread_local KMeansResult km;
  drawDistinctInto(static_cast<int>(points.rows()), k, random, workspace.pool);
  kMeansFastFrom(points, workspace.pool.data(), k, {maxIterations}, workspace, km);
  if (converged) *converged = km.converged;
  return selectedGroups(km.representatives, groups);
}

std::vector<int> selectedGroups(const std::vector<int>& representatives,
                                const FeatureGroups& groups) {
  std::vector<char> hit(groups.groupCount, 0);
  for (int feature : representatives)
    if (feature >= 0) hit[groups.groupOfFeature[feature]] = 1;
  std::vector<int> selected;
  for (int g = 0; g < groups.groupCount; ++g)
    if (hit[g]) selected.push_back(g);
  return selected;
}

int mostStableRestart(const std::vector<std::vector<int>>& selections,
                      const std::vector<int>& groupCount, long long* score) {
  int best = 0;
  long long bestScore = -1;
  for (std::size_t r = 0; r < selections.size(); ++r) {
    // Integer counts, not fractions: the comparison is exact, so ties are real ties.
    long long s = 0;
    for (int g : selections[r]) s += groupCount[g];
    if (s > bestScore) bestScore = s, best = static_cast<int>(r);
  }
  if (score) *score = bestScore;
  return best;
}

PfaSweep runPfa(const Eigen::MatrixXd& components, const FeatureGroups& groups,
                const PfaOptions& options, const Progress* progress, double progressStart,
                double progressSpan) {
  const int n = static_cast<int>(components.rows());
  if (n != static_cast<int>(groups.groupOfFeature.size()))
    throw Error("PFA: feature groups do not match the PCA rows");
  if (options.restarts < 1) throw InputError("restarts must be at least 1");
  const int kMax = std::min(n, options.kMax > 0 ? options.kMax : n);
  const int kMin = std::max(1, options.kMin);
  if (kMin > kMax)
    throw InputError("k range " + std::to_string(kMin) + ".." + std::to_string(kMax) +
                     " is empty (there are " + std::to_string(n) + " face features)");
  PointMatrix points = components;
  if (options.absoluteRows) points = points.cwiseAbs();

  PfaSweep sweep;
  std::vector<std::vector<int>> selections(options.restarts);
  std::vector<char> converged(options.restarts);
  for (int k = kMin; k <= kMax; ++k) {
    if (progress) {
      progress->throwIfCancelled();
      progress->report("k-means k=" + std::to_string(k),
                       progressStart + progressSpan * (k - kMin) / (kMax - kMin + 1));
    }
    parallelFor(0, options.restarts, options.threads, [&](int r) {
      if (progress) progress->throwIfCancelled();
      bool ok = true;
      selections[r] = pfaRestart(points, groups, k, options.seed, r, options.maxIterations, &ok);
      converged[r] = ok;
    });
    PfaStep step;
    step.k = k;
    step.restarts = options.restarts;
    step.groupCount.assign(groups.groupCount, 0);
    for (const auto& selection : selections)
      for (int g : selection) ++step.groupCount[g];
    step.stableRestart = mostStableRestart(selections, step.groupCount, &step.stableScore);
    step.stableGroups = selections[step.stableRestart];
    step.kMeansNotConverged = static_cast<int>(std::count(converged.begin(), converged.end(), 0));
    const bool everything = static_cast<int>(step.stableGroups.size()) == groups.groupCount;
    sweep.steps.push_back(std::move(step));
    if (everything && options.stopWhenComplete) {
      sweep.complete = true;
      break;
    }
  }
  return sweep;
}

}  // namespace markerlab
