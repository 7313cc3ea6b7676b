#pragma once
// Principal Feature Analysis adapted to marker selection (Wellein, Curio & Bulthoff): k-means
// on the rows of the PCA eigenvector matrix, features -> markers with left/right pairs kept
// together, and per k the most stable selection over many random restarts.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/util/progress.h"

namespace markerlab {

struct PfaOptions {
  int restarts = 1000;  // the poster's 1000 k-means runs per k
  std::uint64_t seed = 1;
  int threads = 0;  // 0: all cores; the result does not depend on it
  int kMin = 2;
  int kMax = 0;                  // 0: the number of features
  bool absoluteRows = false;     // cluster |A| instead of A (sign-invariant variant)
  bool stopWhenComplete = true;  // end the sweep at the first k whose stable set is everything
  int maxIterations = 300;
};

// What PFA sees of the layout: which selection group (a left/right pair or a midline marker)
// each feature belongs to. Feature 3 i + a is axis a of face marker i.
struct FeatureGroups {
  std::vector<int> groupOfFeature;
  int groupCount = 0;
};

// Three features (x, y, z) per marker, one group per entry of `markerGroups` (a pair's two
// markers, or a midline marker alone). A feature of a marker in no group gets group -1.
FeatureGroups featureGroupsOfMarkers(const std::vector<std::vector<int>>& markerGroups,
                                     int markerCount);

struct PfaStep {
  int k = 0;
  std::vector<int> groupCount;    // per group: restarts whose selection contained it
  std::vector<int> stableGroups;  // groups of the most stable restart, ascending
  int stableRestart = 0;
  long long stableScore = 0;  // sum of groupCount over stableGroups
  int restarts = 0;
  int kMeansNotConverged = 0;  // restarts that hit the iteration cap
};

struct PfaSweep {
  std::vector<PfaStep> steps;
  bool complete = false;  // ended because a stable set held every group
};

// `components`: features x q (PCA eigenvectors, one row per feature).
// Progress is reported per k; cancel is honoured between k-means runs (throws Cancelled).
PfaSweep runPfa(const Eigen::MatrixXd& components, const FeatureGroups& groups,
                const PfaOptions& options, const Progress* progress = nullptr,
                double progressStart = 0.0, double progressSpan = 1.0);

// One restart: the groups selected by k-means run r of k (exposed for tests and benchmarks).
std::vector<int> pfaRestart(
    const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>& points,
    const FeatureGroups& groups, int k, std::uint64_t seed, int restart, int maxIterations,
    bool* converged = nullptr);

// Features -> groups: the groups of the representative features, ascending, each once. A
// feature stands for its marker and a marker for its pair, so either marker of a pair brings
// in both (the poster's symmetric selection). Entries < 0 are skipped.
std::vector<int> selectedGroups(const std::vector<int>& representatives,
                                const FeatureGroups& groups);

// The restart whose selected groups have the highest summed frequency; lowest index on ties.
// selections[r] lists the groups of restart r.
int mostStableRestart(const std::vector<std::vector<int>>& selections,
                      const std::vector<int>& groupCount, long long* score = nullptr);

}  // namespace markerlab
