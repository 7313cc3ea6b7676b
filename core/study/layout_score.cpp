#include "core/study/layout_score.h"

#include <algorithm>
#include <cmath>

#include "core/evaluation/set_error.h"
#include "core/selection/random_layouts.h"
#include "core/study/detail/selector_runs.h"
#include "core/util/error.h"
#include "core/util/parallel.h"

namespace markerlab {

std::vector<int> layoutFaceMarkers(const ActorAnalysis& actor, const LayoutToCompare& layout) {
  std::vector<int> set;
  for (const std::string& name : layout.faceMarkers) {
    const auto it = std::find(actor.faceMarkerNames.begin(), actor.faceMarkerNames.end(), name);
    if (it == actor.faceMarkerNames.end())
      throw InputError(layout.source + ": face marker '" + name +
                       "' is not a face marker of actor '" + actor.name + "'");
    set.push_back(static_cast<int>(it - actor.faceMarkerNames.begin()));
  }
  std::sort(set.begin(), set.end());
  set.erase(std::unique(set.begin(), set.end()), set.end());
  return set;
}

struct LayoutScorer::Judged {
  Judged(const ActorAnalysis& prepared, SolverMode mode)
      : solver(prepared.basis->shapesMm, mode),
        evaluator(solver, prepared.displacementsMm, prepared.frameUsed, prepared.referenceWeights) {
  }
  // The same solver the analysis builds from the same basis, so the same numbers.
  const WeightSolver solver;
  const SetErrorEvaluator evaluator;
};

LayoutScorer::LayoutScorer(const Actor& actor, const ActorAnalysis& prepared,
                           const AnalysisParameters& parameters)
    : actor_(actor), prepared_(prepared), parameters_(parameters) {
  if (prepared.metric != ErrorMetric::WeightMse || !prepared.basis)
    throw InputError("actor '" + actor.name +
                     "' has no scans and basis: a layout is scored by its blendshape weights");
  judged_ = std::make_unique<Judged>(prepared, parameters.solver);
}

LayoutScorer::~LayoutScorer() = default;

LayoutScore LayoutScorer::score(const std::vector<int>& faceMarkers, const Progress* progress) {
  const SetErrorEvaluator& evaluator = judged_->evaluator;
  // Every frame, and each fold's held-out frames: independent evaluations, run side by side
  // (each is the same arithmetic whichever thread runs it).
  const int folds = parameters_.folds >= 2 ? parameters_.folds : 0;
  std::vector<SetError> errors(static_cast<std::size_t>(1 + folds));
  parallelFor(0, 1 + folds, parameters_.pfa.threads, [&](int i) {
    if (i == 0) {
      errors[0] = evaluator.evaluate(faceMarkers);
      return;
    }
    const FrameSelection heldOut = detail::heldOutFrames(prepared_.frameUsed, i - 1, folds);
    errors[static_cast<std::size_t>(i)] = evaluator.evaluate(faceMarkers, &heldOut);
  });
  LayoutScore score;
  score.set.faceMarkers = faceMarkers;
  score.set.error = errors[0].mse();
  score.set.shapeRmse = errors[0].shapeRmse();
  // A layout chosen by hand saw no frames: its held-out error is its error on each fold's
  // frames, averaged as the selectors' are.
  if (folds > 0) {
    double sum = 0.0;
    for (int fold = 0; fold < folds; ++fold)
      sum += errors[static_cast<std::size_t>(1 + fold)].mse();
    score.set.errorHeldout = sum / folds;
  }
  // Where it stands among random layouts of its size, all judged on the same frames.
  if (parameters_.randomDraws > 0) {
    score.randomFrameStride = strideForFrames(prepared_.frameUsed, parameters_.randomFrames);
    const FrameSelection frames = everyNthFrame(prepared_.frameUsed, score.randomFrameStride);
    const int count = static_cast<int>(faceMarkers.size());
    judgeRandomLayouts(count, progress);
    const auto known = randomErrors_.find(count);
    const double mine = evaluator.evaluate(faceMarkers, &frames).mse();
    int below = 0;
    for (double e : known->second) below += e < mine;
    score.randomDraws = static_cast<int>(known->second.size());
    score.randomPercentile = known->second.empty()
                                 ? std::nan("")
                                 : 100.0 * below / static_cast<double>(score.randomDraws);
  }
  return score;
}

void LayoutScorer::judgeRandomLayouts(int count, const Progress* progress) {
  if (parameters_.randomDraws <= 0 || randomErrors_.count(count)) return;
  const SetErrorEvaluator& evaluator = judged_->evaluator;
  const FrameSelection frames = everyNthFrame(
      prepared_.frameUsed, strideForFrames(prepared_.frameUsed, parameters_.randomFrames));
  const detail::SelectionUnits units = detail::selectionUnits(actor_.layout);
  std::vector<std::vector<int>> sets;
  for (const auto& layout :
       randomUnitLayouts(units.sizes, count, parameters_.randomDraws, parameters_.pfa.seed))
    sets.push_back(units.faceMarkersOf(layout));
  detail::SetJudge judge;
  judge.shapes = evaluator.shapeCount();
  judge.judge = [&](const std::vector<int>& markers, const FrameSelection* f) {
    return evaluator.evaluate(markers, f);
  };
  std::vector<double> errors;
  for (const SetError& e :
       detail::judgeSets(judge, sets, &frames, parameters_.pfa.threads, progress))
    errors.push_back(e.mse());
  if (progress) progress->throwIfCancelled();  // a cancelled judge may have left sets out
  randomErrors_.emplace(count, std::move(errors));
}

LayoutScore scoreLayout(const Actor& actor, const ActorAnalysis& prepared,
                        const std::vector<int>& faceMarkers, const AnalysisParameters& parameters,
                        const Progress* progress) {
  return LayoutScorer(actor, prepared, parameters).score(faceMarkers, progress);
}

}  // namespace markerlab
