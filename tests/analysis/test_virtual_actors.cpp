// The whole analysis on the virtual actors, whose ground-truth weights are known.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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
#include "plain_weight_solve.h"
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

// The analysis the poster's claims are checked on: all three actors, 40 restarts, one thread.
const StudyAnalysis& posterAnalysis(const std::filesystem::path& data) {
  static const StudyAnalysis analysis = [&] {
    AnalysisParameters p;
    p.pfa.restarts = 40;
    p.pfa.threads = 1;
    return analyzeStudy(virtualStudy(data), p);
  }();
  return analysis;
}

// The weights of a set on every take, solved in the test (plain_weight_solve.h), bounded as
// in the analysis's default mode.
std::vector<Eigen::MatrixXd> plainSetWeights(const ActorAnalysis& a, const std::vector<int>& set) {
  std::vector<Eigen::MatrixXd> weights;
  for (std::size_t t = 0; t < a.displacementsMm.size(); ++t)
    weights.push_back(test::plainTakeWeights(a.basis->shapesMm, a.displacementsMm[t],
                                             a.frameUsed[t], set, 0.0, 1.0));
  return weights;
}

// The poster's weight MSE of a set, from weights solved in the test: over all takes' finite
// entries, against the complete set's weights solved in the test as well.
double plainSetMse(const std::vector<Eigen::MatrixXd>& set,
                   const std::vector<Eigen::MatrixXd>& complete) {
  double sum = 0.0;
  long count = 0;
  for (std::size_t t = 0; t < set.size(); ++t) {
    long n = 0;
    sum += test::meanSquaredDifference(set[t], complete[t], &n) * n;
    count += n;
  }
  return sum / count;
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

TEST(VirtualActors, AnalysisIsIndependentOfThreads) {
  MARKERLAB_REQUIRE_DATA(data);
  AnalysisParameters p;
  p.pfa.restarts = 40;
  p.pfa.threads = 2;
  const StudyAnalysis& one = posterAnalysis(data);
  const StudyAnalysis two = analyzeStudy(virtualStudy(data), p);
  EXPECT_EQ(resultsToJson(one, "test"), resultsToJson(two, "test"));  // byte-identical
  EXPECT_EQ(curveToCsv(one), curveToCsv(two));
}

// The poster claims that half the markers keep the animation quality ("we can reduce the
// number of facial motion capture markers by 50%, while retaining the overall animation
// quality"), and its Figure 2 shows an error that falls, not monotonically, towards the
// complete set. Checked on the virtual actors, with every asserted value recomputed from
// weights solved in the test.
TEST(VirtualActors, AnalysisBearsOutThePostersClaims) {
  MARKERLAB_REQUIRE_DATA(data);
  const StudyAnalysis& analysis = posterAnalysis(data);
  ASSERT_EQ(analysis.actors.size(), 3u);
  for (const ActorAnalysis& actor : analysis.actors) {
    SCOPED_TRACE(actor.name);
    ASSERT_TRUE(actor.sweepComplete);
    ASSERT_GE(actor.sweep.size(), 2u);
    const std::size_t complete = actor.faceMarkerNames.size();
    ASSERT_EQ(complete, 66u);  // the data README's layout

    // The complete set ends the sweep. The analysis takes its error as 0 without solving it
    // again (its weights are the reference): solved again here, it is the reference.
    ASSERT_EQ(actor.sweep.back().faceMarkers.size(), complete);
    const std::vector<Eigen::MatrixXd> all = plainSetWeights(actor, actor.sweep.back().faceMarkers);
    double largest = 0.0;
    for (std::size_t t = 0; t < all.size(); ++t) {
      ASSERT_TRUE((all[t].array().isNaN() == actor.referenceWeights[t].array().isNaN()).all());
      largest = std::max(largest, (all[t] - actor.referenceWeights[t])
                                      .unaryExpr([](double d) { return std::isnan(d) ? 0.0 : d; })
                                      .cwiseAbs()
                                      .maxCoeff());
    }
    EXPECT_LT(largest, 1e-7) << "the reference weights are not the bounded least-squares answer";
    EXPECT_NEAR(actor.sweep.back().error, plainSetMse(actor.referenceWeights, all), 1e-14);

    // Half the markers or fewer: the largest such set of the sweep.
    const SweepPoint* half = nullptr;
    for (const SweepPoint& s : actor.sweep)
      if (2 * s.faceMarkers.size() <= complete &&
          (!half || s.faceMarkers.size() > half->faceMarkers.size()))
        half = &s;
    ASSERT_NE(half, nullptr);
    const double halfMse = plainSetMse(plainSetWeights(actor, half->faceMarkers), all);
    EXPECT_NEAR(half->error, halfMse, 1e-9 + 1e-6 * halfMse);
    // The error falls overall with more markers (not monotonically: the poster's curve is
    // not either): the smallest set is worse than the half set, which is worse than the
    // largest incomplete set.
    const SweepPoint* smallest = &actor.sweep.front();
    const SweepPoint* largestIncomplete = nullptr;
    for (const SweepPoint& s : actor.sweep) {
      if (s.faceMarkers.size() < smallest->faceMarkers.size()) smallest = &s;
      if (s.faceMarkers.size() < complete &&
          (!largestIncomplete || s.faceMarkers.size() > largestIncomplete->faceMarkers.size()))
        largestIncomplete = &s;
    }
    ASSERT_NE(largestIncomplete, nullptr);
    const double smallestMse = plainSetMse(plainSetWeights(actor, smallest->faceMarkers), all);
    const double largestMse =
        plainSetMse(plainSetWeights(actor, largestIncomplete->faceMarkers), all);
    EXPECT_NEAR(smallest->error, smallestMse, 1e-9 + 1e-6 * smallestMse);
    EXPECT_NEAR(largestIncomplete->error, largestMse, 1e-9 + 1e-6 * largestMse);
    EXPECT_GT(smallestMse, halfMse);
    EXPECT_GT(halfMse, largestMse);

    // "About half the markers give a small error", as the numbers measured here (40 restarts,
    // seed and options the defaults; the largest set of at most 33 of the 66 markers) make it:
    // MSE 0.0158 (A, 33 markers), 0.0184 (B, 32), 0.0251 (C, 33), from 4 markers' 0.067,
    // 0.076, 0.091. Asserted: under 0.03, and under a third of the smallest set's error
    // (measured 0.24-0.28 of it). The poster's stronger words, "retaining the overall
    // animation quality", do not hold here: the half set's RMS weight error against the
    // complete set (0.13-0.16) is about twice the complete set's own against the truth
    // (0.063-0.084, CompleteSetRecoversTheGroundTruthWeights).
    EXPECT_LT(halfMse, 0.03) << half->faceMarkers.size() << " markers";
    EXPECT_LT(halfMse, smallestMse / 3) << half->faceMarkers.size() << " markers";

    // Frequencies are fractions of the restarts.
    for (const auto& s : actor.sweep)
      for (double f : s.frequency) {
        EXPECT_GE(f, 0.0);
        EXPECT_LE(f, 1.0);
      }
    ASSERT_GE(actor.best, 0);
    EXPECT_LT(actor.sweep[actor.best].faceMarkers.size(), complete);
    ASSERT_TRUE(actor.truthRmse.has_value());
    std::printf(
        "actor %s: q %d, %zu k values; %zu markers MSE %.3g, half set %zu markers MSE %.3g "
        "(RMSE %.3g, truth RMSE %.3g), %zu markers MSE %.3g; best %zu markers MSE %.3g; "
        "complete set max |w - reference| %.2g\n",
        actor.name.c_str(), actor.q, actor.sweep.size(), smallest->faceMarkers.size(),
        smallestMse, half->faceMarkers.size(), halfMse, std::sqrt(halfMse), *actor.truthRmse,
        largestIncomplete->faceMarkers.size(), largestMse,
        actor.sweep[actor.best].faceMarkers.size(), actor.sweep[actor.best].error, largest);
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
