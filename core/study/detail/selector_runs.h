#pragma once
// The selectors of one actor's analysis beside PFA: greedy, the random band, the folds for the
// held-out error, and the recommendation over all of them. Internal to core/study/analysis.
#include <functional>
#include <memory>
#include <vector>

#include "core/evaluation/set_error.h"
#include "core/evaluation/unconstrained_screen.h"
#include "core/study/analysis.h"

namespace markerlab::detail {

// How any set of face markers is judged over chosen frames (nullptr: every used frame).
struct SetJudge {
  std::function<SetError(const std::vector<int>& faceMarkers, const FrameSelection* frames)> judge;
  bool weights = true;  // weight MSE with per-shape RMSE, else reconstruction mm
  int shapes = 0;       // weights per frame (0 for reconstruction)
  // `judge` with every frame's bounded solve started from the active sets of a nearby set and
  // its own recorded (SetErrorEvaluator::evaluate); empty where there are no active sets.
  std::function<SetError(const std::vector<int>& faceMarkers, const FrameSelection* frames,
                         const TakeActiveSets* startFrom, TakeActiveSets* endedOn)>
      judgeFrom;
  // The cheaper error that ranks the greedy search's candidates on given frames, made for its
  // units (empty: `judge` ranks them): the unconstrained solve against the complete set's
  // unconstrained weights.
  std::function<std::unique_ptr<UnconstrainedScreen>(
      const FrameSelection& frames, const std::vector<std::vector<int>>& unitMarkers)>
      screenOn;
};

// The selection units (pairs and midline markers) as face-marker indices.
struct SelectionUnits {
  std::vector<std::vector<int>> markers;  // per unit, ascending
  std::vector<int> sizes;
  std::vector<int> faceMarkersOf(const std::vector<int>& units) const;  // ascending
};

// The layout's face markers in units, in the order of Layout::faceGroups.
SelectionUnits selectionUnits(const Layout& layout);

// Greedy sets at every unit count below the complete one, each chosen on `training` (nullptr:
// every frame) with the search screened on `screen`; `error` and `shapeRmse` over `training`.
std::vector<SelectedSet> runGreedy(const SetJudge& judge, const SelectionUnits& units,
                                   const FrameSelection* training, const FrameSelection* screen,
                                   const AnalysisParameters& parameters, const Progress* progress);

// The chance band at each of `counts` (face markers), errors over `frames`.
std::vector<RandomBandPoint> runRandomBand(const SetJudge& judge, const SelectionUnits& units,
                                           const std::vector<int>& counts,
                                           const FrameSelection* frames,
                                           const AnalysisParameters& parameters,
                                           const Progress* progress);

// Judges every set on `frames` in parallel (the mean over `frames`).
std::vector<SetError> judgeSets(const SetJudge& judge, const std::vector<std::vector<int>>& sets,
                                const FrameSelection* frames, int threads,
                                const Progress* progress);

// Blocked folds over time within every take: fold f holds out the f-th of `folds` equal runs
// of each take's frames.
FrameSelection heldOutFrames(const std::vector<std::vector<char>>& frameUsed, int fold, int folds);
FrameSelection trainingFrames(const std::vector<std::vector<char>>& frameUsed, int fold, int folds);

// The best set over every selector's sets by the parameters' rule (held-out errors where the
// analysis has them); nullopt when no selector has a set below the complete one.
std::optional<Recommendation> recommend(const ActorAnalysis& actor,
                                        const AnalysisParameters& parameters);

}  // namespace markerlab::detail
