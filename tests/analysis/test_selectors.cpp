// The selectors beside PFA on the virtual actors (issue 11's targets), with the tool's
// default settings but 40 PFA restarts: greedy below PFA and below the random band's 10th
// percentile, its error at 35 markers in sample and held out, and the per-shape errors that
// make up each set's MSE.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "core/study/analysis.h"
#include "core/study/consensus.h"
#include "io/study_io.h"
#include "test_data.h"

using namespace markerlab;

namespace {

const Study& virtualStudy(const std::filesystem::path& data) {
  static const Study study = readStudy(data / "virtual-actors" / "virtual.study.json");
  return study;
}

const StudyAnalysis& selectorAnalysis(const std::filesystem::path& data) {
  static const StudyAnalysis analysis = [&] {
    AnalysisParameters p = AnalysisParameters::toolDefaults();
    p.pfa.restarts = 40;
    return analyzeStudy(virtualStudy(data), p);
  }();
  return analysis;
}

// The set of a selector with exactly `count` face markers, if it has one.
const SelectedSet* withCount(const ActorAnalysis& a, const std::string& selector, int count) {
  const std::vector<SelectedSet>* sets = a.selection(selector);
  if (!sets) return nullptr;
  const SelectedSet* best = nullptr;
  for (const SelectedSet& s : *sets)
    if (static_cast<int>(s.faceMarkers.size()) == count && (!best || s.error < best->error))
      best = &s;
  return best;
}

void greedyAt35MeetsTheTarget(const StudyAnalysis& analysis);
void squaredShapeErrorsAverageToTheMse(const StudyAnalysis& analysis);
void bestSetIsTheFewestMarkersUnderTheLimit(const StudyAnalysis& analysis);
void consensusAt35IsNearEachActorsOwnGreedy(const StudyAnalysis& analysis);

}  // namespace

// One test for everything judged on the shared analysis: each test is its own process under
// ctest, and the analysis of the three actors takes a minute.
TEST(Selectors, OnTheVirtualActorsWithTheToolsDefaults) {
  MARKERLAB_REQUIRE_DATA(data);
  SCOPED_TRACE("greedy below PFA and the random band at every count");
  for (const ActorAnalysis& a : selectorAnalysis(data).actors) {
    const std::vector<SelectedSet>* greedy = a.selection("greedy");
    ASSERT_NE(greedy, nullptr) << a.name;
    int compared = 0;
    for (const SelectedSet& g : *greedy) {
      const int count = static_cast<int>(g.faceMarkers.size());
      if (const SelectedSet* pfa = withCount(a, "pfa", count)) {
        EXPECT_LE(g.error, pfa->error * 1.02) << a.name << " at " << count << " markers";
        ++compared;
      }
      // The band is estimated on every n-th frame (AnalysisParameters::randomFrames), greedy's
      // error on all of them: where the 10th percentile is below 1e-4 (an RMSE of a hundredth
      // of an expression, near the complete set) that sampling difference exceeds 2 %.
      for (const RandomBandPoint& r : a.randomBand)
        if (r.count == count && r.p10 >= 1e-4) {
          EXPECT_LE(g.error, r.p10 * 1.02) << a.name << " at " << count << " markers";
          EXPECT_LE(r.p10, r.median);
          EXPECT_LE(r.median, r.p90);
          EXPECT_EQ(r.draws, 100);
          ++compared;
        }
    }
    EXPECT_GT(compared, 30) << a.name;
  }
  greedyAt35MeetsTheTarget(selectorAnalysis(data));
  squaredShapeErrorsAverageToTheMse(selectorAnalysis(data));
  bestSetIsTheFewestMarkersUnderTheLimit(selectorAnalysis(data));
  {
    // The consensus in sample only: its folds re-run the common search, which is what the
    // core test of two copies of one actor checks at a fraction of the cost.
    StudyAnalysis withConsensus = selectorAnalysis(data);
    AnalysisParameters p = selectorAnalysis(data).parameters;
    p.folds = 1;
    addConsensus(virtualStudy(data), withConsensus, p);
    consensusAt35IsNearEachActorsOwnGreedy(withConsensus);
  }
}

namespace {

void greedyAt35MeetsTheTarget(const StudyAnalysis& analysis) {
  SCOPED_TRACE("greedy at 35 markers in sample and held out");
  for (const ActorAnalysis& a : analysis.actors) {
    // 35 markers, or the nearest count the greedy path has (it removes 1 or 2 at a time).
    const SelectedSet* at35 = withCount(a, "greedy", 35);
    if (!at35) at35 = withCount(a, "greedy", 36);
    ASSERT_NE(at35, nullptr) << a.name;
    EXPECT_LE(at35->error, 0.002) << a.name;
    ASSERT_TRUE(at35->errorHeldout) << a.name;
    EXPECT_LE(*at35->errorHeldout, 0.003) << a.name;
  }
}

void squaredShapeErrorsAverageToTheMse(const StudyAnalysis& analysis) {
  SCOPED_TRACE("the squares of shape_rmse average to the MSE");
  for (const ActorAnalysis& a : analysis.actors)
    for (const auto& [selector, sets] : a.selections)
      for (const SelectedSet& s : sets) {
        ASSERT_EQ(s.shapeRmse.size(), a.basis->shapeNames.size());
        double mean = 0.0;
        for (double r : s.shapeRmse) mean += r * r;
        mean /= static_cast<double>(s.shapeRmse.size());
        EXPECT_NEAR(mean, s.error, 1e-12 + 1e-9 * s.error) << a.name << " " << selector;
      }
}

void bestSetIsTheFewestMarkersUnderTheLimit(const StudyAnalysis& analysis) {
  SCOPED_TRACE("the best set: the fewest markers under the held-out RMSE limit");
  for (const ActorAnalysis& a : analysis.actors) {
    ASSERT_TRUE(a.recommended) << a.name;
    const Recommendation& r = *a.recommended;
    EXPECT_EQ(r.rule, "rmse");
    ASSERT_TRUE(r.thresholdMet) << a.name;
    ASSERT_TRUE(r.set.errorHeldout);
    EXPECT_LE(std::sqrt(*r.set.errorHeldout), 0.05);
    // No set of any selector with fewer markers meets the limit held out.
    for (const auto& [selector, sets] : a.selections)
      for (const SelectedSet& s : sets)
        if (s.errorHeldout && std::sqrt(*s.errorHeldout) <= 0.05) {
          EXPECT_GE(s.faceMarkers.size(), r.set.faceMarkers.size()) << a.name << " " << selector;
        }
  }
}

// The actor's own greedy error at `count` markers; where its path steps over the count (pairs
// go two at a time), the geometric mean of its neighbours' (the curve is near exponential).
double ownGreedyAt(const ActorAnalysis& a, int count) {
  if (const SelectedSet* s = withCount(a, "greedy", count)) return s->error;
  const SelectedSet* below = withCount(a, "greedy", count - 1);
  const SelectedSet* above = withCount(a, "greedy", count + 1);
  if (!below || !above) return std::nan("");
  return std::sqrt(below->error * above->error);
}

void consensusAt35IsNearEachActorsOwnGreedy(const StudyAnalysis& analysis) {
  SCOPED_TRACE("one layout for every actor: the same markers, within 1.5x each actor's own");
  const ActorAnalysis& first = analysis.actors.front();
  const std::vector<SelectedSet>* common = first.selection("consensus");
  ASSERT_NE(common, nullptr);
  for (const ActorAnalysis& a : analysis.actors) {
    const std::vector<SelectedSet>* mine = a.selection("consensus");
    ASSERT_NE(mine, nullptr) << a.name;
    ASSERT_EQ(mine->size(), common->size()) << a.name;
    for (std::size_t c = 0; c < mine->size(); ++c) {
      std::vector<std::string> names, firstNames;
      for (int m : (*mine)[c].faceMarkers) names.push_back(a.faceMarkerNames[m]);
      for (int m : (*common)[c].faceMarkers) firstNames.push_back(first.faceMarkerNames[m]);
      std::sort(names.begin(), names.end());
      std::sort(firstNames.begin(), firstNames.end());
      EXPECT_EQ(names, firstNames) << a.name << " set " << c;
    }
    const SelectedSet* at35 = withCount(a, "consensus", 35);
    if (!at35) at35 = withCount(a, "consensus", 36);
    ASSERT_NE(at35, nullptr) << a.name;
    const double own = ownGreedyAt(a, static_cast<int>(at35->faceMarkers.size()));
    ASSERT_TRUE(std::isfinite(own)) << a.name;
    EXPECT_LE(at35->error, 1.5 * own) << a.name;
  }
}

}  // namespace

TEST(Selectors, OutputDoesNotDependOnTheThreadCount) {
  MARKERLAB_REQUIRE_DATA(data);
  AnalysisParameters p = AnalysisParameters::toolDefaults();
  p.pfa.restarts = 10;
  p.pfa.kMax = 12;
  p.randomDraws = 10;
  p.screenFrames = 60;
  p.pfa.threads = 1;
  const ActorAnalysis one = analyzeActor(virtualStudy(data).actors.at(1), p);
  p.pfa.threads = 3;
  const ActorAnalysis three = analyzeActor(virtualStudy(data).actors.at(1), p);
  ASSERT_EQ(one.selections.size(), three.selections.size());
  for (std::size_t i = 0; i < one.selections.size(); ++i) {
    const auto& x = one.selections[i].second;
    const auto& y = three.selections[i].second;
    ASSERT_EQ(x.size(), y.size());
    for (std::size_t s = 0; s < x.size(); ++s) {
      EXPECT_EQ(x[s].faceMarkers, y[s].faceMarkers);
      EXPECT_EQ(x[s].error, y[s].error);
      EXPECT_EQ(x[s].errorHeldout, y[s].errorHeldout);
    }
  }
  ASSERT_EQ(one.randomBand.size(), three.randomBand.size());
  for (std::size_t i = 0; i < one.randomBand.size(); ++i)
    EXPECT_EQ(one.randomBand[i].median, three.randomBand[i].median);
}
