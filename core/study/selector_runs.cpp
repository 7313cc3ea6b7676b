#include "core/study/detail/selector_runs.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <mutex>

#include "core/selection/greedy.h"
#include "core/selection/random_layouts.h"
#include "core/util/parallel.h"

namespace markerlab::detail {

std::vector<int> SelectionUnits::faceMarkersOf(const std::vector<int>& units) const {
  std::vector<int> out;
  for (int u : units) out.insert(out.end(), markers[u].begin(), markers[u].end());
  std::sort(out.begin(), out.end());
  return out;
}

SelectionUnits selectionUnits(const Layout& layout) {
  const std::vector<int> face = layout.faceMarkers();
  std::vector<int> facePosition(layout.markers.size(), -1);
  for (std::size_t i = 0; i < face.size(); ++i) facePosition[face[i]] = static_cast<int>(i);
  SelectionUnits units;
  for (const MarkerGroup& g : layout.faceGroups()) {
    std::vector<int> markers;
    for (int m : g.markers) markers.push_back(facePosition[m]);
    std::sort(markers.begin(), markers.end());
    units.sizes.push_back(static_cast<int>(markers.size()));
    units.markers.push_back(std::move(markers));
  }
  return units;
}

std::vector<SetError> judgeSets(const SetJudge& judge, const std::vector<std::vector<int>>& sets,
                                const FrameSelection* frames, int threads,
                                const Progress* progress) {
  // A set that comes again (a random layout drawn twice, a greedy count whose exchanges left
  // the elimination's set) is judged once: the same numbers.
  std::map<std::vector<int>, std::size_t> distinctAt;
  std::vector<std::size_t> distinct, judged(sets.size());
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const auto [it, isNew] = distinctAt.emplace(sets[i], i);
    if (isNew) distinct.push_back(i);
    judged[i] = it->second;
  }
  std::vector<SetError> out(sets.size());
  parallelFor(0, static_cast<int>(distinct.size()), threads, [&](int d) {
    if (progress) progress->throwIfCancelled();
    out[distinct[d]] = judge.judge(sets[distinct[d]], frames);
  });
  for (std::size_t i = 0; i < sets.size(); ++i)
    if (judged[i] != i) out[i] = out[judged[i]];
  return out;
}

namespace {

SelectedSet selectedSet(const SetJudge& judge, std::vector<int> faceMarkers, const SetError& e) {
  SelectedSet s;
  s.faceMarkers = std::move(faceMarkers);
  s.error = e.mse();
  if (judge.weights) s.shapeRmse = e.shapeRmse();
  return s;
}

}  // namespace

namespace {

// The active sets, on the screen's frames, of the sets whose neighbours the greedy search
// judges: their neighbours' bounded solves start from them frame by frame (one unit apart,
// most weights stay on the same bound). Those of every set judged on the screen's frames are
// kept, so the next centre (the step's winner) is usually there already; a centre that is
// not is solved when first asked for. Shared by the search's threads: a batch of candidates
// reads only its centre and writes only its candidates, and a set's entry, once made, stays,
// so what a solve starts from does not depend on the threads.
class NeighbourhoodStarts {
 public:
  NeighbourhoodStarts(const SetJudge& judge, const SelectionUnits& units,
                      const FrameSelection* frames)
      : judge_(judge), units_(units), frames_(frames) {}

  const TakeActiveSets* of(const std::vector<int>& near) {
    if (near.empty() || !judge_.judgeFrom) return nullptr;
    const std::lock_guard<std::mutex> lock(mutex_);
    std::unique_ptr<TakeActiveSets>& states = solved_[near];
    if (!states) {
      states = std::make_unique<TakeActiveSets>();
      judge_.judgeFrom(units_.faceMarkersOf(near), frames_, nullptr, states.get());
    }
    return states.get();
  }

  void record(const std::vector<int>& set, TakeActiveSets states) {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::unique_ptr<TakeActiveSets>& entry = solved_[set];
    if (!entry) entry = std::make_unique<TakeActiveSets>(std::move(states));
  }

 private:
  const SetJudge& judge_;
  const SelectionUnits& units_;
  const FrameSelection* frames_;
  std::mutex mutex_;
  std::map<std::vector<int>, std::unique_ptr<TakeActiveSets>> solved_;
};

}  // namespace

std::vector<SelectedSet> runGreedy(const SetJudge& judge, const SelectionUnits& units,
                                   const FrameSelection* training, const FrameSelection* screen,
                                   const AnalysisParameters& parameters, const Progress* progress) {
  GreedyOptions options = parameters.greedyOptions;
  options.threads = parameters.pfa.threads;
  NeighbourhoodStarts starts(judge, units, screen);
  auto judgeNear = [&](const std::vector<int>& faceMarkers, const FrameSelection* frames,
                       const std::vector<int>& near) {
    if (!judge.judgeFrom) return judge.judge(faceMarkers, frames);
    return judge.judgeFrom(faceMarkers, frames, starts.of(near), nullptr);
  };
  const UnitSetError error = [&](const std::vector<int>& set, const std::vector<int>& near) {
    if (!judge.judgeFrom) return judge.judge(units.faceMarkersOf(set), screen).mse();
    TakeActiveSets ended;
    const SetError e = judge.judgeFrom(units.faceMarkersOf(set), screen, starts.of(near), &ended);
    starts.record(set, std::move(ended));
    return e.mse();
  };
  // Below a third as many markers as shapes the unconstrained solve is underdetermined and
  // ranks badly: those sets are screened by the bounded solve itself on every
  // `smallSetScreenStride`-th frame of the screen.
  const int boundedScreenBelow = (judge.shapes + 2) / 3;
  const std::unique_ptr<UnconstrainedScreen> unconstrained =
      judge.screenOn && screen ? judge.screenOn(*screen, units.markers) : nullptr;
  const FrameSelection smallSetFrames =
      screen ? everyNthFrame(*screen, parameters.smallSetScreenStride) : FrameSelection();
  // The unconstrained error does not depend on `near`: each set is screened once (an
  // exchange pass asks about many sets the elimination screened from another centre).
  std::mutex screenedMutex;
  std::map<std::vector<int>, double> screened;
  const UnitSetError screening = [&](const std::vector<int>& set, const std::vector<int>& near) {
    const std::vector<int> faceMarkers = units.faceMarkersOf(set);
    if (static_cast<int>(faceMarkers.size()) < boundedScreenBelow)
      return judgeNear(faceMarkers, screen ? &smallSetFrames : nullptr, near).mse();
    {
      const std::lock_guard<std::mutex> lock(screenedMutex);
      const auto it = screened.find(set);
      if (it != screened.end()) return it->second;
    }
    const double e = unconstrained->error(set).mse();
    const std::lock_guard<std::mutex> lock(screenedMutex);
    screened.emplace(set, e);
    return e;
  };
  const GreedyPath path = greedySelection(units.sizes, error, options, progress, 0.0, 1.0,
                                          unconstrained ? &screening : nullptr);
  // The search saw a subsample: both its elimination and its exchanged set are judged on every
  // training frame, and the better is kept, so no count is worse than the plain elimination.
  // (Where the exchanges left the elimination's set as it was, it is judged once.)
  const int count = static_cast<int>(units.sizes.size());
  std::vector<std::vector<int>> sets;  // per count: the elimination's set, then the chosen one
  for (int c = 1; c < count; ++c) {
    sets.push_back(units.faceMarkersOf(path.eliminated[c]));
    sets.push_back(units.faceMarkersOf(path.chosen[c]));
  }
  const std::vector<SetError> e = judgeSets(judge, sets, training, parameters.pfa.threads, progress);
  std::vector<SelectedSet> out;
  for (std::size_t eliminated = 0; eliminated < sets.size(); eliminated += 2) {
    const std::size_t chosen = eliminated + 1;
    const std::size_t keep = e[chosen].mse() < e[eliminated].mse() ? chosen : eliminated;
    out.push_back(selectedSet(judge, sets[keep], e[keep]));
  }
  return out;
}

std::vector<RandomBandPoint> runRandomBand(const SetJudge& judge, const SelectionUnits& units,
                                           const std::vector<int>& counts,
                                           const FrameSelection* frames,
                                           const AnalysisParameters& parameters,
                                           const Progress* progress) {
  std::vector<std::vector<int>> sets;
  std::vector<std::size_t> first;  // where each count's draws start in `sets`
  for (int m : counts) {
    first.push_back(sets.size());
    for (const auto& layout : randomUnitLayouts(units.sizes, m, parameters.randomDraws,
                                                parameters.pfa.seed))
      sets.push_back(units.faceMarkersOf(layout));
  }
  first.push_back(sets.size());
  // Draws are with replacement: at the smallest and largest counts few layouts exist (about
  // 30 of one pair), and judgeSets judges a layout drawn again once.
  const std::vector<SetError> e = judgeSets(judge, sets, frames, parameters.pfa.threads, progress);
  std::vector<RandomBandPoint> band;
  for (std::size_t c = 0; c < counts.size(); ++c) {
    std::vector<double> errors;
    for (std::size_t i = first[c]; i < first[c + 1]; ++i)
      if (std::isfinite(e[i].mse())) errors.push_back(e[i].mse());
    if (errors.empty()) continue;
    RandomBandPoint p;
    p.count = counts[c];
    p.draws = static_cast<int>(errors.size());
    p.median = quantile(errors, 0.5);
    p.p10 = quantile(errors, 0.1);
    p.p90 = quantile(errors, 0.9);
    band.push_back(p);
  }
  return band;
}

namespace {

bool inFold(std::size_t frame, std::size_t frames, int fold, int folds) {
  const std::size_t begin = frames * static_cast<std::size_t>(fold) / folds;
  const std::size_t end = frames * static_cast<std::size_t>(fold + 1) / folds;
  return frame >= begin && frame < end;
}

}  // namespace

FrameSelection heldOutFrames(const std::vector<std::vector<char>>& frameUsed, int fold, int folds) {
  FrameSelection out(frameUsed.size());
  for (std::size_t t = 0; t < frameUsed.size(); ++t) {
    const std::size_t n = frameUsed[t].size();
    out[t].assign(n, 0);
    for (std::size_t f = 0; f < n; ++f) out[t][f] = frameUsed[t][f] && inFold(f, n, fold, folds);
  }
  return out;
}

FrameSelection trainingFrames(const std::vector<std::vector<char>>& frameUsed, int fold, int folds) {
  FrameSelection out(frameUsed.size());
  for (std::size_t t = 0; t < frameUsed.size(); ++t) {
    const std::size_t n = frameUsed[t].size();
    out[t].assign(n, 0);
    for (std::size_t f = 0; f < n; ++f) out[t][f] = frameUsed[t][f] && !inFold(f, n, fold, folds);
  }
  return out;
}

std::optional<Recommendation> recommend(const ActorAnalysis& actor,
                                        const AnalysisParameters& parameters) {
  const int complete = static_cast<int>(actor.faceMarkerNames.size());
  std::vector<CurvePoint> curve;
  std::vector<std::pair<std::string, const SelectedSet*>> origin;
  for (const auto& [selector, sets] : actor.selections)
    for (const SelectedSet& s : sets) {
      const int markers = static_cast<int>(s.faceMarkers.size());
      if (markers >= complete) continue;
      curve.push_back({markers, s.errorHeldout ? *s.errorHeldout : s.error});
      origin.emplace_back(selector, &s);
    }
  if (curve.empty()) return std::nullopt;
  BestSetRule rule = parameters.bestRule;
  // An error in mm has no "twentieth of an expression": a plain capture takes the knee.
  if (rule.kind == BestSetRuleKind::Rmse && actor.metric != ErrorMetric::WeightMse)
    rule.kind = BestSetRuleKind::Knee;
  Recommendation r;
  const int best = chooseBestSet(curve, complete, rule, &r.thresholdMet);
  if (best < 0 || best >= static_cast<int>(curve.size())) return std::nullopt;
  r.selector = origin[best].first;
  r.set = *origin[best].second;
  r.rule = toString(rule.kind);
  r.threshold = rule.kind == BestSetRuleKind::Rmse ? rule.rmse : rule.threshold;
  return r;
}

}  // namespace markerlab::detail
