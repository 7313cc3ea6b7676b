// An actor handed over to the analysis (analyzeActor(Actor&&), analyzeStudy(Study&&)): its
// takes' positions are released once stabilised, and the analysis is the const& one's, field
// by field and bit for bit; the actor keeps its layout and basis take.
#include <gtest/gtest.h>

#include <cmath>

#include "core/capture/marker_data.h"
#include "core/capture/stabilizer.h"
#include "core/study/analysis.h"
#include "demo/demo_study.h"
#include "same_bits.h"

using namespace markerlab;
using markerlab::test::sameBits;

namespace {

void expectSameBits(const std::optional<double>& a, const std::optional<double>& b) {
  ASSERT_EQ(a.has_value(), b.has_value());
  if (a) {
    EXPECT_TRUE(sameBits(*a, *b));
  }
}

void expectSameBits(const std::vector<double>& a, const std::vector<double>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(sameBits(a[i], b[i])) << i;
}

void expectSameTake(const TakeSummary& a, const TakeSummary& b) {
  EXPECT_EQ(a.source, b.source);
  EXPECT_EQ(a.frames, b.frames);
  EXPECT_TRUE(sameBits(a.rateHz, b.rateHz));
  EXPECT_EQ(a.framesSkipped, b.framesSkipped);
  EXPECT_TRUE(sameBits(a.headResidualRmsMm, b.headResidualRmsMm));
  EXPECT_TRUE(sameBits(a.headResidualMaxMm, b.headResidualMaxMm));
  ASSERT_EQ(a.gaps.size(), b.gaps.size());
  for (std::size_t m = 0; m < a.gaps.size(); ++m) {
    EXPECT_EQ(a.gaps[m].invalidFrames, b.gaps[m].invalidFrames);
    EXPECT_EQ(a.gaps[m].runs, b.gaps[m].runs);
    EXPECT_EQ(a.gaps[m].longestRun, b.gaps[m].longestRun);
  }
  EXPECT_EQ(a.ignoredMarkers, b.ignoredMarkers);
  expectSameBits(a.truthRmse, b.truthRmse);
}

void expectSameSet(const SelectedSet& a, const SelectedSet& b) {
  EXPECT_EQ(a.k, b.k);
  EXPECT_EQ(a.faceMarkers, b.faceMarkers);
  EXPECT_TRUE(sameBits(a.error, b.error));
  expectSameBits(a.errorHeldout, b.errorHeldout);
  expectSameBits(a.shapeRmse, b.shapeRmse);
}

void expectSameAnalysis(const ActorAnalysis& a, const ActorAnalysis& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.faceMarkerNames, b.faceMarkerNames);
  EXPECT_EQ(a.faceMarkerLayoutIndex, b.faceMarkerLayoutIndex);
  EXPECT_EQ(a.headMarkerNames, b.headMarkerNames);
  EXPECT_EQ(a.metric, b.metric);
  EXPECT_EQ(a.framesUsed, b.framesUsed);
  EXPECT_EQ(a.framesIncomplete, b.framesIncomplete);
  EXPECT_EQ(a.samplesFilled, b.samplesFilled);
  EXPECT_EQ(a.q, b.q);
  EXPECT_TRUE(sameBits(a.explainedVariance, b.explainedVariance));
  expectSameBits(a.truthRmse, b.truthRmse);
  ASSERT_EQ(a.takes.size(), b.takes.size());
  for (std::size_t t = 0; t < a.takes.size(); ++t) expectSameTake(a.takes[t], b.takes[t]);
  ASSERT_EQ(a.basisTake.has_value(), b.basisTake.has_value());
  if (a.basisTake) expectSameTake(*a.basisTake, *b.basisTake);
  ASSERT_EQ(a.sweep.size(), b.sweep.size());
  for (std::size_t i = 0; i < a.sweep.size(); ++i) {
    EXPECT_EQ(a.sweep[i].k, b.sweep[i].k);
    EXPECT_EQ(a.sweep[i].faceMarkers, b.sweep[i].faceMarkers);
    EXPECT_TRUE(sameBits(a.sweep[i].error, b.sweep[i].error));
    expectSameBits(a.sweep[i].frequency, b.sweep[i].frequency);
    EXPECT_EQ(a.sweep[i].stableRestart, b.sweep[i].stableRestart);
    EXPECT_EQ(a.sweep[i].kMeansNotConverged, b.sweep[i].kMeansNotConverged);
  }
  EXPECT_EQ(a.sweepComplete, b.sweepComplete);
  EXPECT_EQ(a.best, b.best);
  EXPECT_EQ(a.bestRule, b.bestRule);
  EXPECT_EQ(a.bestThresholdMet, b.bestThresholdMet);
  EXPECT_EQ(a.solverNotConverged, b.solverNotConverged);
  ASSERT_EQ(a.selections.size(), b.selections.size());
  for (std::size_t s = 0; s < a.selections.size(); ++s) {
    EXPECT_EQ(a.selections[s].first, b.selections[s].first);
    ASSERT_EQ(a.selections[s].second.size(), b.selections[s].second.size());
    for (std::size_t i = 0; i < a.selections[s].second.size(); ++i)
      expectSameSet(a.selections[s].second[i], b.selections[s].second[i]);
  }
  ASSERT_EQ(a.randomBand.size(), b.randomBand.size());
  for (std::size_t i = 0; i < a.randomBand.size(); ++i) {
    EXPECT_EQ(a.randomBand[i].count, b.randomBand[i].count);
    EXPECT_EQ(a.randomBand[i].draws, b.randomBand[i].draws);
    EXPECT_TRUE(sameBits(a.randomBand[i].median, b.randomBand[i].median));
    EXPECT_TRUE(sameBits(a.randomBand[i].p10, b.randomBand[i].p10));
    EXPECT_TRUE(sameBits(a.randomBand[i].p90, b.randomBand[i].p90));
  }
  EXPECT_EQ(a.randomFrameStride, b.randomFrameStride);
  EXPECT_EQ(a.screenFrameStride, b.screenFrameStride);
  EXPECT_EQ(a.folds, b.folds);
  ASSERT_EQ(a.recommended.has_value(), b.recommended.has_value());
  if (a.recommended) {
    EXPECT_EQ(a.recommended->selector, b.recommended->selector);
    expectSameSet(a.recommended->set, b.recommended->set);
    EXPECT_EQ(a.recommended->rule, b.recommended->rule);
  }
  ASSERT_EQ(a.greedyFoldSets.size(), b.greedyFoldSets.size());
  for (std::size_t f = 0; f < a.greedyFoldSets.size(); ++f) {
    ASSERT_EQ(a.greedyFoldSets[f].size(), b.greedyFoldSets[f].size());
    for (std::size_t i = 0; i < a.greedyFoldSets[f].size(); ++i)
      expectSameSet(a.greedyFoldSets[f][i], b.greedyFoldSets[f][i]);
  }
  ASSERT_EQ(a.basis.has_value(), b.basis.has_value());
  if (a.basis) {
    EXPECT_TRUE(sameBits(a.basis->shapesMm, b.basis->shapesMm));
    EXPECT_TRUE(sameBits(a.basis->neutralMm, b.basis->neutralMm));
    EXPECT_EQ(a.basis->shapeNames, b.basis->shapeNames);
  }
  ASSERT_EQ(a.referenceWeights.size(), b.referenceWeights.size());
  for (std::size_t t = 0; t < a.referenceWeights.size(); ++t)
    EXPECT_TRUE(sameBits(a.referenceWeights[t], b.referenceWeights[t]));
  ASSERT_EQ(a.displacementsMm.size(), b.displacementsMm.size());
  for (std::size_t t = 0; t < a.displacementsMm.size(); ++t)
    EXPECT_TRUE(sameBits(a.displacementsMm[t], b.displacementsMm[t]));
  EXPECT_EQ(a.frameUsed, b.frameUsed);
}

// PFA, greedy (forward steps only), the random band and 2 folds, small, so that every stage
// runs in well under a second.
AnalysisParameters everyStage() {
  AnalysisParameters p;
  p.pfa.restarts = 5;
  p.pfa.kMax = 4;
  p.greedy = true;
  p.greedyOptions.exchange = false;
  p.greedyOptions.forwardUnits = 3;
  p.randomDraws = 5;
  p.folds = 2;
  p.screenFrames = 20;
  p.randomFrames = 20;
  return p;
}

}  // namespace

TEST(ActorHandedOver, GivesTheSameAnalysisAndLeavesTakesWithoutFrames) {
  const Study demo = makeDemoStudy();
  // Every stage with 2 folds (the PCA samples kept for the folds), and the poster's analysis
  // alone (the samples released before the evaluation).
  AnalysisParameters posterOnly;
  posterOnly.pfa.restarts = 5;
  posterOnly.pfa.kMax = 4;
  for (const AnalysisParameters& p : {everyStage(), posterOnly}) {
    const Actor& kept = demo.actors.front();
    const ActorAnalysis fromKept = analyzeActor(kept, p);
    Actor handed = kept;
    const ActorAnalysis fromHanded = analyzeActor(std::move(handed), p);
    expectSameAnalysis(fromKept, fromHanded);
    ASSERT_GT(fromKept.takes.front().frames, 100);  // the summary counts the take's frames
    ASSERT_FALSE(fromKept.sweep.empty());
    if (p.greedy) {  // every stage ran and was compared
      ASSERT_NE(fromKept.selection("greedy"), nullptr);
      EXPECT_FALSE(fromKept.selection("greedy")->empty());
      EXPECT_FALSE(fromKept.randomBand.empty());
      EXPECT_TRUE(fromKept.selection("pfa")->front().errorHeldout.has_value());
    }
    for (const Take& t : handed.takes) {
      EXPECT_EQ(t.frameCount(), 0);
      EXPECT_EQ(t.positionsMm.cols(), 3 * t.markerCount());
    }
    EXPECT_EQ(handed.layout.markers.size(), kept.layout.markers.size());
    ASSERT_TRUE(handed.basisTake);
    EXPECT_TRUE(sameBits(handed.basisTake->positionsMm, kept.basisTake->positionsMm));
  }
}

TEST(ActorHandedOver, PlainCaptureKeepsItsReconstructionErrors) {
  // A plain capture is judged by reconstruction from the PCA samples, which stay to the end.
  Actor plain = makeDemoStudy().actors.front();
  plain.scans.reset();
  plain.basis.reset();
  plain.basisTake.reset();
  plain.truth.clear();
  AnalysisParameters p;
  p.pfa.restarts = 5;
  p.pfa.kMax = 6;
  const ActorAnalysis fromKept = analyzeActor(plain, p);
  const ActorAnalysis fromHanded = analyzeActor(Actor(plain), p);
  EXPECT_EQ(fromKept.metric, ErrorMetric::ReconstructionMm);
  expectSameAnalysis(fromKept, fromHanded);
  ASSERT_FALSE(fromKept.sweep.empty());
  EXPECT_GT(fromKept.sweep.front().error, 0.0);
}

TEST(ActorHandedOver, StudyHandedOverGivesEveryActorsAnalysis) {
  Study demo = makeDemoStudy();
  demo.actors.resize(2);
  AnalysisParameters p = everyStage();
  p.randomDraws = 0;
  p.folds = 1;
  p.consensus = true;  // reads the actors' layouts after their takes are gone
  const StudyAnalysis fromKept = analyzeStudy(demo, p);
  const StudyAnalysis fromHanded = analyzeStudy(Study(demo), p);
  ASSERT_EQ(fromKept.actors.size(), 2u);
  ASSERT_EQ(fromHanded.actors.size(), 2u);
  for (std::size_t a = 0; a < 2; ++a) {
    expectSameAnalysis(fromKept.actors[a], fromHanded.actors[a]);
    const std::vector<SelectedSet>* common = fromHanded.actors[a].selection("consensus");
    ASSERT_NE(common, nullptr);
    EXPECT_FALSE(common->empty());
  }
}

// The actors loaded one at a time (analyzeActorsInTurn, what `analyze` runs): each is loaded
// at its place on the progress bar, in the study's order, and analysed as the study whole
// analyses it, without the per-frame data that only views read.
TEST(ActorHandedOver, ActorsInTurnGiveTheStudysAnalysesWithoutTheirFrames) {
  const Study demo = makeDemoStudy();
  ASSERT_EQ(demo.actors.size(), 3u);
  const AnalysisParameters p = everyStage();
  const StudyAnalysis whole = analyzeStudy(demo, p);
  std::vector<std::size_t> loaded;
  std::vector<double> loadedAt;
  double lastFraction = -1.0;
  const Progress progress([&](const ProgressStep& s) { lastFraction = s.fraction; });
  const StudyAnalysis inTurn = analyzeActorsInTurn(
      demo.actors.size(),
      [&](std::size_t a, const Progress* loading) {
        loaded.push_back(a);
        EXPECT_NE(loading, nullptr);
        if (loading) loading->report("loading", 0.5);
        loadedAt.push_back(lastFraction);
        return demo.actors[a];
      },
      p, &progress);
  EXPECT_EQ(loaded, (std::vector<std::size_t>{0, 1, 2}));
  ASSERT_EQ(loadedAt.size(), 3u);
  for (std::size_t a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(loadedAt[a], a / 3.0) << a;
  ASSERT_EQ(inTurn.actors.size(), 3u);
  for (std::size_t a = 0; a < 3; ++a) {
    ActorAnalysis expected = whole.actors[a];
    ASSERT_FALSE(expected.displacementsMm.empty());
    ASSERT_FALSE(expected.referenceWeights.empty());
    expected.displacementsMm.clear();
    expected.referenceWeights.clear();
    expected.frameUsed.clear();
    expectSameAnalysis(expected, inTurn.actors[a]);
  }
  AnalysisParameters consensus = p;
  consensus.consensus = true;
  EXPECT_THROW(analyzeActorsInTurn(
                   1, [&](std::size_t, const Progress*) { return demo.actors.front(); }, consensus),
               InputError);
}

namespace {

// The demo's first actor with a second take, and gaps of every kind in both: short ones (filled
// for PCA), long ones (their frames left out of PCA but judged), and frames without head
// markers (not stabilised).
Actor gappyActor() {
  Actor actor = makeDemoStudy().actors.front();
  actor.takes.push_back(actor.takes.front());
  actor.takes.back().source += " (again)";
  if (!actor.truth.empty()) actor.truth.push_back(actor.truth.front());
  const std::vector<int> columns = layoutMarkersInTake(actor.takes.front(), actor.layout);
  const std::vector<int> face = actor.layout.faceMarkers(), head = actor.layout.headMarkers();
  for (std::size_t t = 0; t < actor.takes.size(); ++t) {
    FrameMatrix& p = actor.takes[t].positionsMm;
    const double nan = std::nan("");
    for (int f = 0; f < p.rows(); ++f) {
      if (f % 50 == 10 + static_cast<int>(t) && f + 1 < p.rows())
        p.block<2, 3>(f, 3 * columns[face[3]]).setConstant(nan);
      if (f >= 100 && f < 160) p.block<1, 3>(f, 3 * columns[face[5 + t]]).setConstant(nan);
      if (f % 97 == 5)
        for (int h : head) p.block<1, 3>(f, 3 * columns[h]).setConstant(nan);
    }
  }
  return actor;
}

std::vector<int> inTake(const Take& take, const Layout& layout, const std::vector<int>& markers) {
  const std::vector<int> columns = layoutMarkersInTake(take, layout);
  std::vector<int> out;
  for (int m : markers) out.push_back(columns[m]);
  return out;
}

}  // namespace

// With every kind of gap, the analysis of an actor kept and of one handed over are the same, and
// its displacements are those of the copying stabilisation minus the basis's neutral, NaN
// gaps and all, bit for bit: the face blocks the PCA samples were read from in place are the
// ones that became the displacements.
TEST(ActorHandedOver, GapsOfEveryKindGiveTheSameAnalysisAndTheCopysDisplacements) {
  const Actor kept = gappyActor();
  const AnalysisParameters p = everyStage();
  const ActorAnalysis fromKept = analyzeActor(kept, p);
  const ActorAnalysis fromHanded = analyzeActor(Actor(kept), p);
  expectSameAnalysis(fromKept, fromHanded);
  EXPECT_GT(fromKept.samplesFilled, 0);
  EXPECT_GT(fromKept.framesIncomplete, 0);
  ASSERT_EQ(fromKept.takes.size(), 2u);
  EXPECT_GT(fromKept.takes[0].framesSkipped, 0);

  const Layout& layout = kept.layout;
  const Eigen::Matrix3Xd reference = referenceHead(
      kept.basisTake->positionsMm, inTake(*kept.basisTake, layout, layout.headMarkers()),
      kept.basis->neutralFrame, "basis take");
  ASSERT_TRUE(fromKept.basis.has_value());
  ASSERT_EQ(fromKept.displacementsMm.size(), 2u);
  const ActorAnalysis prepared = prepareActor(kept, p);
  for (std::size_t t = 0; t < kept.takes.size(); ++t) {
    const Take& take = kept.takes[t];
    const StabilisedTake s = stabilise(take.positionsMm, inTake(take, layout, layout.headMarkers()),
                                       reference, inTake(take, layout, layout.faceMarkers()), 1);
    const FrameMatrix expected = s.positionsMm.rowwise() - fromKept.basis->neutralMm.transpose();
    EXPECT_TRUE(sameBits(fromKept.displacementsMm[t], expected)) << t;
    EXPECT_TRUE(sameBits(prepared.displacementsMm[t], expected)) << t;
    EXPECT_TRUE(std::isnan(expected(100, 3 * 5 + 3 * static_cast<int>(t))));
  }
}
