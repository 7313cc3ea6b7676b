// One layout for every actor (core/study/consensus): checked where its answer is bounded without
// it. Two copies of one actor have equal errors for every set, and each count's candidates
// include the actor's own greedy set of that size, so the common set can be no worse than the
// actor's own at any count where it has one, in sample and held out.
#include <gtest/gtest.h>

#include <mutex>
#include <string>
#include <vector>

#include "core/study/analysis.h"
#include "core/study/consensus.h"
#include "core/util/error.h"
#include "demo/demo_study.h"

using namespace markerlab;

namespace {

AnalysisParameters smallGreedyAnalysis() {
  AnalysisParameters p;  // PFA only, the poster's; greedy added, nothing else
  p.pfa.restarts = 3;
  p.pfa.kMax = 4;
  p.greedy = true;
  // The plain elimination on a small subsample: what is checked holds for any search, and the
  // suite runs under the sanitizers too.
  p.screenFrames = 60;
  p.greedyOptions.exchange = false;
  p.greedyOptions.forwardUnits = 0;
  return p;
}

Study twinStudy() {
  const Study demo = makeDemoStudy();
  Study twins;
  twins.actors = {demo.actors.front(), demo.actors.front()};
  twins.actors[1].name = demo.actors.front().name + " again";
  return twins;
}

}  // namespace

TEST(Consensus, OfTwoCopiesOfOneActorIsNoWorseThanThatActorsOwnGreedy) {
  const Study twins = twinStudy();
  AnalysisParameters p = smallGreedyAnalysis();
  p.consensus = true;
  p.folds = 2;
  std::mutex mutex;
  std::vector<ProgressStep> steps;
  const Progress progress([&](const ProgressStep& step) {
    const std::lock_guard<std::mutex> lock(mutex);
    steps.push_back(step);
  });
  const StudyAnalysis analysis = analyzeStudy(twins, p, &progress);
  // Every stage stays within its part of the bar: each actor its 35 %, the common search the
  // last 30 %; greedy's steps, in sample and in the folds, within their actor's part.
  ASSERT_FALSE(steps.empty());
  int commonSteps = 0, greedySteps = 0;
  for (const ProgressStep& step : steps) {
    double from = 0.0, to = 1.0;
    if (step.stage.starts_with("actor " + twins.actors[1].name + ":"))
      from = 0.35, to = 0.7;
    else if (step.stage.starts_with("actor " + twins.actors[0].name + ":"))
      from = 0.0, to = 0.35;
    else if (step.stage.starts_with("every actor: "))
      from = 0.7, ++commonSteps;
    else
      ADD_FAILURE() << "a stage that names no part: " << step.stage;
    greedySteps += step.stage.find("greedy:") != std::string::npos;
    EXPECT_GE(step.fraction, from - 1e-12) << step.stage;
    EXPECT_LE(step.fraction, to + 1e-12) << step.stage;
  }
  EXPECT_GT(commonSteps, 0);
  EXPECT_GT(greedySteps, 0);
  ASSERT_EQ(analysis.actors.size(), 2u);
  const std::vector<SelectedSet>& first = *analysis.actors[0].selection("consensus");
  const std::vector<SelectedSet>& second = *analysis.actors[1].selection("consensus");
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t c = 0; c < first.size(); ++c) {
    // The same markers and, the actors being one, the same numbers.
    EXPECT_EQ(first[c].faceMarkers, second[c].faceMarkers) << "set " << c;
    EXPECT_EQ(first[c].error, second[c].error) << "set " << c;
    EXPECT_EQ(first[c].errorHeldout, second[c].errorHeldout) << "set " << c;
  }
  const std::vector<SelectedSet>& greedy = *analysis.actors[0].selection("greedy");
  int compared = 0;
  for (const SelectedSet& common : first)
    for (const SelectedSet& own : greedy)
      if (own.faceMarkers.size() == common.faceMarkers.size()) {
        EXPECT_LE(common.error, own.error) << common.faceMarkers.size() << " markers";
        ++compared;
      }
  EXPECT_GT(compared, static_cast<int>(first.size()) / 2);
  for (const SelectedSet& common : first) EXPECT_TRUE(common.errorHeldout);
  // The study's pick applies the rule (here the poster's knee) to the worse actor's error.
  bool met = false;
  const std::optional<int> best = consensusBest(analysis, p, &met);
  ASSERT_TRUE(best);
  ASSERT_LT(*best, static_cast<int>(first.size()));
  EXPECT_LT(first[*best].faceMarkers.size(), analysis.actors[0].faceMarkerNames.size());
}

TEST(Consensus, RefusesActorsThatDoNotShareTheirFaceMarkers) {
  const Study twins = twinStudy();
  AnalysisParameters pfaOnly = smallGreedyAnalysis();
  pfaOnly.greedy = false;  // only the actors' bases are needed: the refusal comes first
  StudyAnalysis analysis = analyzeStudy(twins, pfaOnly);
  const std::string renamed = analysis.actors[1].faceMarkerNames[3];
  analysis.actors[1].faceMarkerNames[3] = "NoseTipElsewhere";
  try {
    addConsensus(twins, analysis, smallGreedyAnalysis());
    FAIL() << "actors with different face markers were accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'" + renamed + "'"), std::string::npos) << what;
    EXPECT_NE(what.find(twins.actors[1].name), std::string::npos) << what;
  }
}
