#pragma once
// Any layout scored as the selectors' sets are: its weight error against the complete set on
// every frame and per fold, per shape, and where it stands in the random band of its size.
#include <map>
#include <memory>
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

// scoreLayout for many layouts of one actor, e.g. one edited a marker at a time: the errors of
// the random layouts of a size do not depend on the layout, so they are judged once per size
// and kept. The same numbers as scoreLayout. Borrows the actor and `prepared`; not for two
// threads at once.
class LayoutScorer {
 public:
  LayoutScorer(const Actor& actor, const ActorAnalysis& prepared,
               const AnalysisParameters& parameters);
  ~LayoutScorer();
  LayoutScorer(const LayoutScorer&) = delete;
  LayoutScorer& operator=(const LayoutScorer&) = delete;

  LayoutScore score(const std::vector<int>& faceMarkers, const Progress* progress = nullptr);
  // Judges the random layouts of `count` face markers now, if not yet (and if the parameters
  // draw any), so that a later score of that size costs its own evaluations only: work for
  // idle moments. Throws Cancelled when `progress` is cancelled; nothing is kept then.
  void judgeRandomLayouts(int count, const Progress* progress = nullptr);
  bool judgedRandomLayouts(int count) const { return randomErrors_.count(count) > 0; }

 private:
  struct Judged;  // the solver and the evaluator built from `prepared`
  const Actor& actor_;
  const ActorAnalysis& prepared_;
  AnalysisParameters parameters_;
  std::unique_ptr<Judged> judged_;
  std::map<int, std::vector<double>> randomErrors_;  // per face-marker count
};

}  // namespace markerlab
