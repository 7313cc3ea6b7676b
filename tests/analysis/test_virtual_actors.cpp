// The whole analysis on the virtual actors, whose ground-truth weights are known.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/study/analysis.h"
#include "core/capture/marker_data.h"
#include "core/util/simd.h"
#include "core/capture/stabilizer.h"
#include "io/results_io.h"
#include "io/study_io.h"
#include "same_bits.h"
#include "test_data.h"
#include "tests/reference/box_qp_reference.h"

using namespace markerlab;

namespace {

const Study& virtualStudy(const std::filesystem::path& data) {
  static const Study study = readStudy(data / "virtual-actors" / "virtual.study.json");
  return study;
}

// The default analysis of one virtual actor, with a short sweep.
ActorAnalysis shortSweep(const std::filesystem::path& data, int actor, int restarts, int kMax) {
  AnalysisParameters p;
  p.pfa.restarts = restarts;
  p.pfa.kMax = kMax;
  return analyzeActor(virtualStudy(data).actors.at(actor), p);
}

}  // namespace

TEST(VirtualActors, CompleteSetRecoversTheGroundTruthWeights) {
  MARKERLAB_REQUIRE_DATA(data);
  const Study& study = virtualStudy(data);
  ASSERT_EQ(study.actors.size(), 3u);
  AnalysisParameters p;
  p.pfa.restarts = 2;
  p.pfa.kMax = 2;  // the truth check needs the complete set only
  for (const Actor& actor : study.actors) {
    const ActorAnalysis a = analyzeActor(actor, p);
    ASSERT_TRUE(a.truthRmse.has_value()) << actor.name;
    // The data README's simple solver gets 0.19 with a +-2 window and 0.09 with +-25: the hold
    // must do at least as well as the wide window.
    EXPECT_LE(*a.truthRmse, 0.12) << actor.name;
    std::printf("actor %s: truth RMSE %.4f (hold basis, bounded solver)\n", actor.name.c_str(),
                *a.truthRmse);
    EXPECT_EQ(a.takes.at(0).framesSkipped, 0);
    EXPECT_EQ(a.solverNotConverged, 0);
  }
}

TEST(VirtualActors, FixedWindowsReproduceTheIndependentReferenceFigures) {
  // The data README lists an independent solver's truth RMSE for windows +-2 and +-25.
  MARKERLAB_REQUIRE_DATA(data);
  const Study& study = virtualStudy(data);
  const double reference[2][3] = {{0.193, 0.179, 0.206}, {0.096, 0.085, 0.087}};
  const int windows[2] = {2, 25};
  for (int w = 0; w < 2; ++w)
    for (int i = 0; i < 3; ++i) {
      AnalysisParameters p;
      p.pfa.restarts = 1;
      p.pfa.kMax = 2;
      p.basisWindow.fixed = true;
      p.basisWindow.fixedHalfWidth = windows[w];
      const ActorAnalysis a = analyzeActor(study.actors[i], p);
      EXPECT_NEAR(*a.truthRmse, reference[w][i], 0.0015)
          << "actor " << i << " window " << windows[w];
    }
}

TEST(VirtualActors, AnalysisGivesThePostersCurveAndIsIndependentOfThreads) {
  MARKERLAB_REQUIRE_DATA(data);
  const Study& study = virtualStudy(data);
  AnalysisParameters p;
  p.pfa.restarts = 40;
  p.pfa.threads = 1;
  const StudyAnalysis one = analyzeStudy(study, p);
  p.pfa.threads = 2;
  const StudyAnalysis two = analyzeStudy(study, p);
  const std::string a = resultsToJson(one, "test"), b = resultsToJson(two, "test");
  EXPECT_EQ(a, b);  // byte-identical
  EXPECT_EQ(curveToCsv(one), curveToCsv(two));
  ASSERT_EQ(one.actors.size(), 3u);
  for (const ActorAnalysis& actor : one.actors) {
    ASSERT_GE(actor.sweep.size(), 2u) << actor.name;
    const int complete = static_cast<int>(actor.faceMarkerNames.size());
    EXPECT_TRUE(actor.sweepComplete) << actor.name;
    // The sweep ends with the complete set, whose weights are the reference: MSE exactly 0.
    EXPECT_EQ(static_cast<int>(actor.sweep.back().faceMarkers.size()), complete);
    EXPECT_EQ(actor.sweep.back().error, 0.0) << actor.name;
    // The smallest set is worse than the largest incomplete one (the curve need not be
    // monotone in between: the poster's is not).
    const SweepPoint* smallest = &actor.sweep.front();
    const SweepPoint* largestIncomplete = nullptr;
    for (const auto& s : actor.sweep) {
      if (s.faceMarkers.size() < smallest->faceMarkers.size()) smallest = &s;
      if (static_cast<int>(s.faceMarkers.size()) < complete &&
          (!largestIncomplete || s.faceMarkers.size() > largestIncomplete->faceMarkers.size()))
        largestIncomplete = &s;
    }
    ASSERT_NE(largestIncomplete, nullptr);
    EXPECT_GT(smallest->error, largestIncomplete->error) << actor.name;
    // Frequencies are fractions of the restarts, and a pair shares one frequency.
    for (const auto& s : actor.sweep)
      for (double f : s.frequency) {
        EXPECT_GE(f, 0.0);
        EXPECT_LE(f, 1.0);
      }
    ASSERT_GE(actor.best, 0);
    EXPECT_LT(static_cast<int>(actor.sweep[actor.best].faceMarkers.size()), complete);
    std::printf("actor %s: q %d, %zu k values, best k %d with %zu markers, MSE %.5f\n",
                actor.name.c_str(), actor.q, actor.sweep.size(), actor.sweep[actor.best].k,
                actor.sweep[actor.best].faceMarkers.size(), actor.sweep[actor.best].error);
  }
}

// The SSE2, AVX2 and AVX-512 kernels give the same results.json, byte for byte: the output
// does not depend on the CPU it was computed on. Skipped where the CPU has no AVX2.
TEST(VirtualActors, AnalysisIsTheSameOnEverySimdPath) {
  MARKERLAB_REQUIRE_DATA(data);
  if (!avx2Supported()) GTEST_SKIP() << "this CPU has no AVX2: only the SSE2 path runs";
  const Study& study = virtualStudy(data);
  AnalysisParameters p;
  p.pfa.restarts = 20;
  p.pfa.kMax = 24;
  std::string sse2;
  for (SimdPath path : supportedSimdPaths()) {
    const ScopedSimdPath scoped(path);
    const std::string json = resultsToJson(analyzeStudy(study, p), "test");
    if (path == SimdPath::Sse2)
      sse2 = json;
    else
      EXPECT_EQ(json, sse2) << toString(path);
  }
}

// The evaluation's set solver (cached free-set factors, gap Grams kept across frames) against a
// fresh straightforward solve of every frame of the virtual actors: the same weights, bit for
// bit, for the stable sets of a short sweep.
TEST(VirtualActors, SetSolverEqualsFreshSolvesOnTheActorsFrames) {
  MARKERLAB_REQUIRE_DATA(data);
  const ActorAnalysis a = shortSweep(data, 0, 5, 12);
  const WeightSolver solver(a.basis->shapesMm, AnalysisParameters{}.solver);
  const int shapes = solver.shapeCount();
  int frames = 0;
  for (std::size_t k = 0; k < a.sweep.size(); k += 3) {
    const std::vector<int>& set = a.sweep[k].faceMarkers;
    SetWeightSolver sequence(solver, set);
    Eigen::MatrixXd gram = Eigen::MatrixXd::Identity(shapes, shapes) * solver.ridge();
    for (int m : set) gram += solver.markerGram(m);
    for (std::size_t t = 0; t < a.displacementsMm.size(); ++t) {
      Eigen::VectorXd wRef = Eigen::VectorXd::Zero(shapes), w(shapes);
      std::vector<signed char> stateRef(shapes, -1);
      sequence.resetWarmStart();
      const FrameMatrix& d = a.displacementsMm[t];
      for (int f = 0; f < d.rows(); ++f) {
        if (!a.frameUsed[t][f]) continue;
        sequence.solve(d.row(f).data(), w.data());
        Eigen::MatrixXd h = gram;
        Eigen::VectorXd c = Eigen::VectorXd::Zero(shapes);
        for (int m : set) {
          if (!d.block<1, 3>(f, 3 * m).allFinite()) {
            h -= solver.markerGram(m);
            continue;
          }
          for (int ax = 0; ax < 3; ++ax)
            c.noalias() += solver.basis().row(3 * m + ax).transpose() * d(f, 3 * m + ax);
        }
        reference::StraightforwardBoxQp fresh(shapes);
        fresh.solve(h, c, solver.lowerBound(), solver.upperBound(), wRef, stateRef);
        for (int s = 0; s < shapes; ++s)
          ASSERT_EQ(w[s], wRef[s]) << "k " << a.sweep[k].k << " frame " << f << " shape " << s;
        ++frames;
      }
    }
  }
  EXPECT_GT(frames, 1000);
}

// The evaluation takes the complete set's error as 0 without solving it again: its solve is
// the reference's own. Checked here: the same weights bit for bit, NaN where the reference is.
TEST(VirtualActors, CompleteSetSolvesToTheReferenceWeightsBitForBit) {
  MARKERLAB_REQUIRE_DATA(data);
  const ActorAnalysis a = shortSweep(data, 1, 2, 2);
  const WeightSolver solver(a.basis->shapesMm, AnalysisParameters{}.solver);
  std::vector<int> all(a.faceMarkerNames.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  for (std::size_t t = 0; t < a.displacementsMm.size(); ++t) {
    const Eigen::MatrixXd w = solveTakeWeights(solver, a.displacementsMm[t], a.frameUsed[t], all);
    ASSERT_EQ(w.rows(), a.referenceWeights[t].rows());
    for (Eigen::Index i = 0; i < w.size(); ++i) {
      const double x = w.data()[i], y = a.referenceWeights[t].data()[i];
      ASSERT_TRUE(std::isnan(x) ? std::isnan(y) : x == y) << "take " << t << " entry " << i;
    }
  }
}

using markerlab::test::sameBits;

// The preparation stabilises straight from the take's columns, fits frames and solves takes
// in parallel: its output is the layout-ordered route's (every marker re-ordered, stabilised,
// the face picked), bit for bit, for any thread count.
TEST(VirtualActors, PreparationIsTheLayoutOrderedRouteBitForBitOnAnyThreadCount) {
  MARKERLAB_REQUIRE_DATA(data);
  const Actor& actor = virtualStudy(data).actors.at(2);
  AnalysisParameters p;
  p.pfa.threads = 1;
  const ActorAnalysis one = prepareActor(actor, p);

  const std::vector<int> head = actor.layout.headMarkers(), face = actor.layout.faceMarkers();
  const Eigen::Matrix3Xd reference =
      referenceHead(inLayoutOrder(*actor.basisTake, actor.layout), head, actor.basis->neutralFrame,
                    "basis take " + actor.basisTake->source);
  ASSERT_EQ(one.displacementsMm.size(), actor.takes.size());
  for (std::size_t t = 0; t < actor.takes.size(); ++t) {
    const FrameMatrix ordered = inLayoutOrder(actor.takes[t], actor.layout);
    const StabilisedTake s = stabilise(ordered, head, reference);
    const FrameMatrix d =
        markerBlocks(s.positionsMm, face).rowwise() - one.basis->neutralMm.transpose();
    EXPECT_TRUE(sameBits(d, one.displacementsMm[t])) << t;
    EXPECT_TRUE(sameBits(s.headResidualRmsMm, one.takes[t].headResidualRmsMm));
    const std::vector<GapReport> gaps = gapReport(ordered);
    ASSERT_EQ(gaps.size(), one.takes[t].gaps.size());
    for (std::size_t m = 0; m < gaps.size(); ++m) {
      EXPECT_EQ(gaps[m].invalidFrames, one.takes[t].gaps[m].invalidFrames);
      EXPECT_EQ(gaps[m].runs, one.takes[t].gaps[m].runs);
      EXPECT_EQ(gaps[m].longestRun, one.takes[t].gaps[m].longestRun);
    }
  }

  for (int threads : {2, 3}) {
    p.pfa.threads = threads;
    const ActorAnalysis many = prepareActor(actor, p);
    ASSERT_EQ(many.referenceWeights.size(), one.referenceWeights.size());
    for (std::size_t t = 0; t < one.referenceWeights.size(); ++t) {
      EXPECT_TRUE(sameBits(many.referenceWeights[t], one.referenceWeights[t])) << threads;
      EXPECT_TRUE(sameBits(many.displacementsMm[t], one.displacementsMm[t])) << threads;
      EXPECT_EQ(many.frameUsed[t], one.frameUsed[t]) << threads;
    }
    EXPECT_TRUE(sameBits(many.basis->shapesMm, one.basis->shapesMm)) << threads;
    EXPECT_TRUE(sameBits(many.basis->neutralMm, one.basis->neutralMm)) << threads;
    EXPECT_EQ(many.solverNotConverged, one.solverNotConverged);
    EXPECT_EQ(many.truthRmse, one.truthRmse);
    StudyAnalysis a, b;
    a.actors = {one};
    b.actors = {many};
    EXPECT_EQ(resultsToJson(a, "test"), resultsToJson(b, "test")) << threads;
  }
}
