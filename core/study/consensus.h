#pragma once
// One layout for every actor. A lab captures all its actors with one layout, so the question
// is which markers to drop for all of them: one greedy sequence over the units the actors
// share, chosen on the mean of their weight MSEs, each actor judged with its own basis and
// solve (docs/algorithm.md, "One layout for every actor").
#include <optional>
#include <vector>

#include "core/study/analysis.h"
#include "core/study/study.h"

namespace markerlab {

// Adds the selector "consensus" to every actor of `analysis`: per unit count the one set for
// all actors, each actor's error with it over every frame and, with folds, held out (the
// search re-run on every actor's training frames). The actors must come from analyzeActor
// under `parameters` (they keep their basis, displacements and weights); every actor's
// recommendation is chosen again over all its selectors. Throws InputError naming the actor
// and the marker when the actors do not share their face markers, or an actor has no scans.
void addConsensus(const Study& study, StudyAnalysis& analysis,
                  const AnalysisParameters& parameters, const Progress* progress = nullptr);

// The consensus set for the whole study by the parameters' rule, applied to the worst actor's
// error at each count (held out where there is one): with the rmse rule the fewest markers at
// which every actor is within the limit. An index into the actors' "consensus" sets; nullopt
// without them.
std::optional<int> consensusBest(const StudyAnalysis& analysis,
                                 const AnalysisParameters& parameters, bool* thresholdMet = nullptr);

}  // namespace markerlab
