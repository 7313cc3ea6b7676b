#include "core/study/consensus.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <string>

#include "core/animation/take_weights.h"
#include "core/evaluation/set_error.h"
#include "core/selection/greedy.h"
#include "core/study/detail/selector_runs.h"
#include "core/util/error.h"
#include "core/util/parallel.h"

namespace markerlab {

namespace {

// One actor's judge of the shared units: its own solver, its complete set's weights, and the
// shared units as indices into its own face markers. Not movable: the evaluators borrow.
struct ActorJudge {
  ActorJudge(const ActorAnalysis& a, const AnalysisParameters& parameters,
             detail::SelectionUnits shared)
      : analysis(a), units(std::move(shared)), solver(a.basis->shapesMm, parameters.solver) {
    evaluator.emplace(solver, a.displacementsMm, a.frameUsed, a.referenceWeights);
    // The search's screen, as in analyzeActor: unconstrained solves against the complete
    // set's unconstrained weights.
    if (parameters.solver != SolverMode::Unconstrained) {
      screenSolver.emplace(a.basis->shapesMm, SolverMode::Unconstrained);
      screenReference = completeSetWeights(*screenSolver, a.displacementsMm, a.frameUsed);
      screenEvaluator.emplace(*screenSolver, a.displacementsMm, a.frameUsed, screenReference);
    }
  }
  ActorJudge(const ActorJudge&) = delete;
  ActorJudge& operator=(const ActorJudge&) = delete;

  const ActorAnalysis& analysis;
  detail::SelectionUnits units;
  WeightSolver solver;
  std::optional<SetErrorEvaluator> evaluator;
  std::optional<WeightSolver> screenSolver;
  std::vector<Eigen::MatrixXd> screenReference;
  std::optional<SetErrorEvaluator> screenEvaluator;
};

using Judges = std::vector<std::unique_ptr<ActorJudge>>;
using PerActorFrames = std::vector<FrameSelection>;  // one selection per actor

// Refuses, before any work, actors that cannot share one layout.
void checkActorsShareTheirMarkers(const StudyAnalysis& analysis) {
  const ActorAnalysis& first = analysis.actors.front();
  const std::string why =
      "; one layout for every actor needs actors that share their face markers";
  for (const ActorAnalysis& a : analysis.actors) {
    if (a.metric != ErrorMetric::WeightMse || !a.basis)
      throw InputError("--consensus: actor '" + a.name +
                       "' has no scans and basis; one layout for every actor is chosen by the "
                       "blendshape weights of each");
    for (const std::string& name : first.faceMarkerNames)
      if (std::find(a.faceMarkerNames.begin(), a.faceMarkerNames.end(), name) ==
          a.faceMarkerNames.end())
        throw InputError("--consensus: actor '" + a.name + "' has no face marker '" + name +
                         "' of actor '" + first.name + "'" + why);
    for (const std::string& name : a.faceMarkerNames)
      if (std::find(first.faceMarkerNames.begin(), first.faceMarkerNames.end(), name) ==
          first.faceMarkerNames.end())
        throw InputError("--consensus: face marker '" + name + "' of actor '" + a.name +
                         "' is not a face marker of actor '" + first.name + "'" + why);
  }
}

// The first actor's units by name, as indices into every actor's face markers.
Judges judgesOf(const Study& study, const StudyAnalysis& analysis,
                const AnalysisParameters& parameters) {
  checkActorsShareTheirMarkers(analysis);
  const ActorAnalysis& first = analysis.actors.front();
  const detail::SelectionUnits firstUnits = detail::selectionUnits(study.actors.front().layout);
  Judges judges;
  for (const ActorAnalysis& a : analysis.actors) {
    std::map<std::string, int> index;
    for (std::size_t i = 0; i < a.faceMarkerNames.size(); ++i)
      index[a.faceMarkerNames[i]] = static_cast<int>(i);
    detail::SelectionUnits units;
    units.sizes = firstUnits.sizes;
    for (const std::vector<int>& unit : firstUnits.markers) {
      std::vector<int> markers;
      for (int m : unit) markers.push_back(index.at(first.faceMarkerNames[m]));
      std::sort(markers.begin(), markers.end());
      units.markers.push_back(std::move(markers));
    }
    judges.push_back(std::make_unique<ActorJudge>(a, parameters, std::move(units)));
  }
  return judges;
}

// An actor's own greedy curve: its error at any marker count, interpolated on a log scale
// between the counts its path has (pairs go two at a time), held flat beyond its ends.
class OwnCurve {
 public:
  explicit OwnCurve(const std::vector<SelectedSet>& own) {
    for (const SelectedSet& s : own)
      if (std::isfinite(s.error) && s.error > 0.0)
        points_.emplace_back(static_cast<int>(s.faceMarkers.size()), s.error);
    std::sort(points_.begin(), points_.end());
  }
  bool empty() const { return points_.empty(); }
  double at(int markers) const {
    if (points_.empty()) return 1.0;
    if (markers <= points_.front().first) return points_.front().second;
    if (markers >= points_.back().first) return points_.back().second;
    const auto hi = std::lower_bound(points_.begin(), points_.end(),
                                     std::make_pair(markers, -1.0));
    if (hi->first == markers) return hi->second;
    const auto lo = hi - 1;
    const double t = static_cast<double>(markers - lo->first) / (hi->first - lo->first);
    return std::exp((1.0 - t) * std::log(lo->second) + t * std::log(hi->second));
  }

 private:
  std::vector<std::pair<int, double>> points_;  // (markers, error), ascending
};

// Per actor, the sets its own greedy search chose and their errors (on the same frames).
using OwnSets = std::vector<std::vector<SelectedSet>>;

// How far the unit set leaves the actors from their own best: per actor its error with the set
// (on its own frames) over its own greedy error with as many markers, combined as the root mean
// square of these ratios, so that the worst-served actor weighs most. Not the plain mean of the
// errors, which follows the actor with the largest errors: on the virtual actors that left B at
// 2.2 times its own error at 35 markers (docs/algorithm.md). Without own curves, the root mean
// square of the plain errors.
double relativeError(const Judges& judges, const std::vector<OwnCurve>& own,
                 const std::vector<int>& unitSet, const PerActorFrames& frames, bool screening) {
  double sum = 0.0;
  for (std::size_t a = 0; a < judges.size(); ++a) {
    const ActorJudge& j = *judges[a];
    const std::vector<int> markers = j.units.faceMarkersOf(unitSet);
    // Below a third as many markers as shapes the unconstrained solve is underdetermined and
    // ranks badly: such sets are screened by the bounded solve itself.
    const bool unconstrained = screening && j.screenEvaluator &&
                               3 * static_cast<int>(markers.size()) >= j.evaluator->shapeCount();
    const SetErrorEvaluator& e = unconstrained ? *j.screenEvaluator : *j.evaluator;
    const double r = e.evaluate(markers, &frames[a]).mse() / own[a].at(static_cast<int>(markers.size()));
    sum += r * r;
  }
  return std::sqrt(sum / static_cast<double>(judges.size()));
}

// An actor's own set as the common units, if it is made of whole units.
std::optional<std::vector<int>> asUnits(const detail::SelectionUnits& units,
                                        const std::vector<int>& faceMarkers) {
  std::vector<int> unitOf;
  for (std::size_t u = 0; u < units.markers.size(); ++u)
    for (int m : units.markers[u]) {
      if (m >= static_cast<int>(unitOf.size())) unitOf.resize(m + 1, -1);
      unitOf[m] = static_cast<int>(u);
    }
  std::vector<int> set;
  for (int m : faceMarkers) {
    if (m >= static_cast<int>(unitOf.size()) || unitOf[m] < 0) return std::nullopt;
    set.push_back(unitOf[m]);
  }
  std::sort(set.begin(), set.end());
  set.erase(std::unique(set.begin(), set.end()), set.end());
  std::vector<int> sorted = faceMarkers;
  std::sort(sorted.begin(), sorted.end());
  if (units.faceMarkersOf(set) != sorted) return std::nullopt;  // a pair split by its own layout
  return set;
}

// Every actor's error (over `judged`) with the one set per unit count: among the common
// search's sets (found on `screen`: the plain elimination's and the exchanged one) and every
// actor's own greedy set with as many markers (`own`), the one with the lowest relativeError
// on `judged`. A greedy path for the combined error can miss a set that one actor's own search
// found and that serves the others well; offering those sets costs a few solves per count.
// Indexed [count - 1][actor]; `unitSets` gets the chosen sets.
std::vector<std::vector<SetError>> consensusSets(const Judges& judges,
                                                 const PerActorFrames& screen,
                                                 const PerActorFrames& judged, const OwnSets& own,
                                                 const AnalysisParameters& parameters,
                                                 const Progress* progress,
                                                 std::vector<std::vector<int>>& unitSets) {
  const std::vector<int>& sizes = judges.front()->units.sizes;
  GreedyOptions options = parameters.greedyOptions;
  options.threads = parameters.pfa.threads;
  std::vector<OwnCurve> curves;
  bool everyActorHasOne = true;
  for (const auto& sets : own) {
    curves.emplace_back(sets);
    everyActorHasOne = everyActorHasOne && !curves.back().empty();
  }
  if (!everyActorHasOne) curves.assign(judges.size(), OwnCurve({}));  // the plain errors
  // The common search starts every solve afresh: the actors' own searches keep the warm
  // starts from a neighbouring set (core/study/selector_runs), which would need one per actor.
  const UnitSetError error = [&](const std::vector<int>& set, const std::vector<int>&) {
    return relativeError(judges, curves, set, screen, false);
  };
  const UnitSetError screening = [&](const std::vector<int>& set, const std::vector<int>&) {
    return relativeError(judges, curves, set, screen, true);
  };
  const bool screened = judges.front()->screenEvaluator.has_value();
  const GreedyPath path = greedySelection(sizes, error, options, progress, 0.0, 1.0,
                                          screened ? &screening : nullptr);
  const int count = static_cast<int>(sizes.size());
  const int actors = static_cast<int>(judges.size());
  auto markersOf = [&](const std::vector<int>& set) {
    int n = 0;
    for (int u : set) n += sizes[u];
    return n;
  };
  // The candidates of every count, then all of them judged for every actor in parallel.
  std::vector<std::vector<int>> candidates;
  std::vector<std::size_t> first;  // where each count's candidates start
  for (int c = 1; c < count; ++c) {
    first.push_back(candidates.size());
    candidates.push_back(path.eliminated[c]);
    if (path.chosen[c] != path.eliminated[c]) candidates.push_back(path.chosen[c]);
    const int markers = markersOf(path.eliminated[c]);
    for (int a = 0; a < actors; ++a)
      for (const SelectedSet& set : own[a])
        if (static_cast<int>(set.faceMarkers.size()) == markers)
          if (const auto units = asUnits(judges[a]->units, set.faceMarkers))
            if (std::find(candidates.begin() + static_cast<long>(first.back()), candidates.end(),
                          *units) == candidates.end())
              candidates.push_back(*units);
  }
  first.push_back(candidates.size());
  std::vector<SetError> e(candidates.size() * actors);
  parallelFor(0, static_cast<int>(e.size()), parameters.pfa.threads, [&](int i) {
    if (progress) progress->throwIfCancelled();
    const ActorJudge& j = *judges[i % actors];
    e[i] = j.evaluator->evaluate(j.units.faceMarkersOf(candidates[i / actors]), &judged[i % actors]);
  });
  auto combined = [&](std::size_t candidate) {  // as relativeError
    double sum = 0.0;
    for (int a = 0; a < actors; ++a) {
      const double r = e[candidate * actors + a].mse() / curves[a].at(markersOf(candidates[candidate]));
      sum += r * r;
    }
    return std::sqrt(sum / actors);
  };
  std::vector<std::vector<SetError>> out;
  unitSets.clear();
  for (std::size_t c = 0; c + 1 < first.size(); ++c) {
    std::size_t keep = first[c];  // ties go to the plain elimination
    for (std::size_t i = first[c] + 1; i < first[c + 1]; ++i)
      if (combined(i) < combined(keep)) keep = i;
    unitSets.push_back(candidates[keep]);
    out.emplace_back(e.begin() + static_cast<long>(keep * actors),
                     e.begin() + static_cast<long>((keep + 1) * actors));
  }
  return out;
}

PerActorFrames everyActor(const Judges& judges,
                          const std::function<FrameSelection(const ActorAnalysis&)>& frames) {
  PerActorFrames out;
  for (const auto& j : judges) out.push_back(frames(j->analysis));
  return out;
}

}  // namespace

void addConsensus(const Study& study, StudyAnalysis& analysis,
                  const AnalysisParameters& parameters, const Progress* progress) {
  if (analysis.actors.empty()) return;
  if (analysis.actors.size() != study.actors.size())
    throw InputError("--consensus: the analysis does not hold every actor of the study");
  const Judges judges = judgesOf(study, analysis, parameters);
  if (progress) progress->report("one layout for every actor: greedy on the errors relative to their own", 0.0);
  const PerActorFrames all = everyActor(judges, [](const ActorAnalysis& a) { return a.frameUsed; });
  const PerActorFrames screen = everyActor(judges, [&](const ActorAnalysis& a) {
    return everyNthFrame(a.frameUsed, strideForFrames(a.frameUsed, parameters.screenFrames));
  });
  OwnSets own(judges.size());
  for (std::size_t a = 0; a < judges.size(); ++a)
    if (const std::vector<SelectedSet>* greedy = judges[a]->analysis.selection("greedy"))
      own[a] = *greedy;
  std::vector<std::vector<int>> unitSets;
  const std::vector<std::vector<SetError>> sets =
      consensusSets(judges, screen, all, own, parameters, progress, unitSets);

  const int actors = static_cast<int>(judges.size());
  std::vector<std::vector<SelectedSet>> selected(actors);
  for (std::size_t c = 0; c < sets.size(); ++c)
    for (int a = 0; a < actors; ++a) {
      SelectedSet s;
      s.faceMarkers = judges[a]->units.faceMarkersOf(unitSets[c]);
      s.error = sets[c][a].mse();
      s.shapeRmse = sets[c][a].shapeRmse();
      selected[a].push_back(std::move(s));
    }

  // Held out: the search again on every actor's training frames, its set of each count judged
  // on the frames it never saw, averaged over the folds.
  if (parameters.folds >= 2) {
    std::vector<std::vector<double>> sum(actors, std::vector<double>(sets.size(), 0.0));
    std::vector<std::vector<int>> counted(actors, std::vector<int>(sets.size(), 0));
    for (int fold = 0; fold < parameters.folds; ++fold) {
      if (progress)
        progress->report("one layout for every actor: fold " + std::to_string(fold + 1),
                         (fold + 1.0) / (parameters.folds + 1.0));
      const PerActorFrames training = everyActor(judges, [&](const ActorAnalysis& a) {
        return detail::trainingFrames(a.frameUsed, fold, parameters.folds);
      });
      const PerActorFrames heldOut = everyActor(judges, [&](const ActorAnalysis& a) {
        return detail::heldOutFrames(a.frameUsed, fold, parameters.folds);
      });
      PerActorFrames foldScreen;
      for (const FrameSelection& t : training)
        foldScreen.push_back(everyNthFrame(t, strideForFrames(t, parameters.screenFrames)));
      // Each actor's own greedy sets of this fold, chosen on the same training frames: the
      // whole-data sets would bring in the frames held out.
      OwnSets foldOwn(judges.size());
      for (std::size_t a = 0; a < judges.size(); ++a)
        if (fold < static_cast<int>(judges[a]->analysis.greedyFoldSets.size()))
          foldOwn[a] = judges[a]->analysis.greedyFoldSets[fold];
      std::vector<std::vector<int>> foldUnitSets;
      // The fold's sets are chosen on its training frames; each actor's errors with them are
      // then taken on its held-out frames.
      consensusSets(judges, foldScreen, training, foldOwn, parameters, progress, foldUnitSets);
      std::vector<SetError> e(foldUnitSets.size() * actors);
      parallelFor(0, static_cast<int>(e.size()), parameters.pfa.threads, [&](int i) {
        if (progress) progress->throwIfCancelled();
        const ActorJudge& j = *judges[i % actors];
        e[i] = j.evaluator->evaluate(j.units.faceMarkersOf(foldUnitSets[i / actors]),
                                     &heldOut[i % actors]);
      });
      for (std::size_t c = 0; c < foldUnitSets.size() && c < sets.size(); ++c)
        for (int a = 0; a < actors; ++a)
          if (const double m = e[c * actors + a].mse(); std::isfinite(m))
            sum[a][c] += m, ++counted[a][c];
    }
    for (int a = 0; a < actors; ++a)
      for (std::size_t c = 0; c < sets.size(); ++c)
        if (counted[a][c] == parameters.folds) selected[a][c].errorHeldout = sum[a][c] / parameters.folds;
  }

  for (int a = 0; a < actors; ++a) {
    ActorAnalysis& actor = analysis.actors[a];
    auto it = std::find_if(actor.selections.begin(), actor.selections.end(),
                           [](const auto& s) { return s.first == "consensus"; });
    if (it != actor.selections.end()) actor.selections.erase(it);
    actor.selections.emplace_back("consensus", std::move(selected[a]));
    actor.recommended = detail::recommend(actor, parameters);
  }
  if (progress) progress->report("one layout for every actor: done", 1.0);
}

std::optional<int> consensusBest(const StudyAnalysis& analysis,
                                 const AnalysisParameters& parameters, bool* thresholdMet) {
  if (analysis.actors.empty()) return std::nullopt;
  std::vector<const std::vector<SelectedSet>*> sets;
  for (const ActorAnalysis& a : analysis.actors) {
    const std::vector<SelectedSet>* s = a.selection("consensus");
    if (!s || (!sets.empty() && s->size() != sets.front()->size())) return std::nullopt;
    sets.push_back(s);
  }
  std::vector<CurvePoint> curve;
  for (std::size_t c = 0; c < sets.front()->size(); ++c) {
    double worst = 0.0;
    for (const auto* s : sets) {
      const SelectedSet& set = (*s)[c];
      worst = std::max(worst, set.errorHeldout ? *set.errorHeldout : set.error);
    }
    curve.push_back({static_cast<int>((*sets.front())[c].faceMarkers.size()), worst});
  }
  const int complete = static_cast<int>(analysis.actors.front().faceMarkerNames.size());
  const int best = chooseBestSet(curve, complete, parameters.bestRule, thresholdMet);
  if (best < 0 || best >= static_cast<int>(curve.size())) return std::nullopt;
  return best;
}

}  // namespace markerlab
