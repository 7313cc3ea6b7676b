#include "core/study/layout_score.h"

#include <algorithm>
#include <cmath>

#include "core/evaluation/set_error.h"
#include "core/selection/random_layouts.h"
#include "core/study/detail/selector_runs.h"
#include "core/util/error.h"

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

LayoutScore scoreLayout(const Actor& actor, const ActorAnalysis& prepared,
                        const std::vector<int>& faceMarkers, const AnalysisParameters& parameters,
                        const Progress* progress) {
  if (prepared.metric != ErrorMetric::WeightMse || !prepared.basis)
    throw InputError("actor '" + actor.name +
                     "' has no scans and basis: a layout is scored by its blendshape weights");
  // The same solver the analysis builds from the same basis, so the same numbers.
  const WeightSolver solver(prepared.basis->shapesMm, parameters.solver);
  const SetErrorEvaluator evaluator(solver, prepared.displacementsMm, prepared.frameUsed,
                                    prepared.referenceWeights);
  detail::SetJudge judge;
  judge.shapes = evaluator.shapeCount();
  judge.judge = [&](const std::vector<int>& markers, const FrameSelection* frames) {
    return evaluator.evaluate(markers, frames);
  };
  LayoutScore score;
  const SetError all = evaluator.evaluate(faceMarkers);
  score.set.faceMarkers = faceMarkers;
  score.set.error = all.mse();
  score.set.shapeRmse = all.shapeRmse();
  // A layout chosen by hand saw no frames: its held-out error is its error on each fold's
  // frames, averaged as the selectors' are.
  if (parameters.folds >= 2) {
    double sum = 0.0;
    for (int fold = 0; fold < parameters.folds; ++fold) {
      const FrameSelection heldOut = detail::heldOutFrames(prepared.frameUsed, fold, parameters.folds);
      sum += evaluator.evaluate(faceMarkers, &heldOut).mse();
    }
    score.set.errorHeldout = sum / parameters.folds;
  }
  // Where it stands among random layouts of its size, all judged on the same frames.
  if (parameters.randomDraws > 0) {
    const detail::SelectionUnits units = detail::selectionUnits(actor.layout);
    score.randomFrameStride = strideForFrames(prepared.frameUsed, parameters.randomFrames);
    const FrameSelection frames = everyNthFrame(prepared.frameUsed, score.randomFrameStride);
    std::vector<std::vector<int>> sets;
    for (const auto& layout : randomUnitLayouts(units.sizes, static_cast<int>(faceMarkers.size()),
                                                parameters.randomDraws, parameters.pfa.seed))
      sets.push_back(units.faceMarkersOf(layout));
    const std::vector<SetError> e =
        detail::judgeSets(judge, sets, &frames, parameters.pfa.threads, progress);
    const double mine = evaluator.evaluate(faceMarkers, &frames).mse();
    int below = 0;
    for (const SetError& r : e) below += r.mse() < mine;
    score.randomDraws = static_cast<int>(e.size());
    score.randomPercentile = e.empty() ? std::nan("") : 100.0 * below / static_cast<double>(e.size());
  }
  return score;
}

}  // namespace markerlab
