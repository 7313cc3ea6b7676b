// The set solver (precomputed Gram of the set, gap markers subtracted, warm start) against the
// straightforward solve of each frame: the same weights, bit for bit, frame by frame and in
// blocks of frames (solveFrames). Every test runs on the SSE2 kernels and, where the CPU has
// them, on the AVX2 and AVX-512 ones: the straightforward solve uses none of them, so every
// path gives the same bits.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>

#include "core/animation/detail/box_qp.h"
#include "core/animation/detail/cholesky_rows.h"
#include "core/util/random.h"
#include "core/util/simd.h"
#include "core/animation/weight_solver.h"
#include "plain_weight_solve.h"
#include "same_bits.h"
#include "tests/reference/box_qp_reference.h"

using namespace markerlab;

namespace {

// The kernel paths this CPU runs.
std::vector<SimdPath> paths() {
  return supportedSimdPaths();
}

Eigen::MatrixXd randomBasis(int markers, int shapes, Random& random) {
  Eigen::MatrixXd basis(3 * markers, shapes);
  for (int i = 0; i < basis.rows(); ++i)
    for (int j = 0; j < shapes; ++j) basis(i, j) = random.normal() * (j % 5 + 1);
  return basis;
}

// The frame's system the straightforward way: B^T d by Eigen's row products over the valid
// markers of the set, and the gap markers' Gram subtracted from h (the set's Gram on entry).
Eigen::VectorXd straightforwardSystem(const WeightSolver& solver, const std::vector<int>& set,
                                      const Eigen::VectorXd& d, Eigen::MatrixXd& h) {
  Eigen::VectorXd c = Eigen::VectorXd::Zero(solver.shapeCount());
  for (int m : set) {
    if (!d.segment<3>(3 * m).allFinite()) {
      h -= solver.markerGram(m);
      continue;
    }
    for (int a = 0; a < 3; ++a)
      c.noalias() += solver.basis().row(3 * m + a).transpose() * d[3 * m + a];
  }
  return c;
}

// The frame's weights the straightforward way, in `mode`: the set's Gram rebuilt, the system
// of straightforwardSystem, a fresh factorisation (none) or a fresh
// reference::StraightforwardBoxQp carrying the warm start wRef, stateRef (bounded, nonneg).
// False if the solve hit its iteration cap.
bool straightforwardWeights(const WeightSolver& solver, const std::vector<int>& set,
                            const Eigen::VectorXd& d, Eigen::VectorXd& wRef,
                            std::vector<signed char>& stateRef) {
  const int shapes = solver.shapeCount();
  Eigen::MatrixXd h = Eigen::MatrixXd::Identity(shapes, shapes) * solver.ridge();
  for (int m : set) h += solver.markerGram(m);
  const Eigen::VectorXd c = straightforwardSystem(solver, set, d, h);
  if (solver.mode() == SolverMode::Unconstrained) {
    if (!reference::choleskyInPlace(h, shapes)) return false;
    wRef = c;
    reference::choleskySolveInPlace(h, shapes, wRef.data());
    return true;
  }
  reference::StraightforwardBoxQp fresh(shapes);
  return fresh.solve(h, c, solver.lowerBound(), solver.upperBound(), wRef, stateRef) > 0;
}

// `frames` frames of displacements(f) through one SetWeightSolver frame by frame (the warm
// start carried) and straightforwardWeights, compared bit for bit; adds the set solver's
// iterations. Then the same take through SetWeightSolver::solveFrames (blocks of frames), with
// every frame f % 17 == 9 marked not valid (skipped by both), against the frame-by-frame
// weights, bit for bit, and NaN for the frames left out.
void expectStraightforwardWeights(const WeightSolver& solver, const std::vector<int>& set,
                                  int frames,
                                  const std::function<Eigen::VectorXd(int)>& displacements,
                                  long long* iterations = nullptr) {
  const int shapes = solver.shapeCount();
  SetWeightSolver sequence(solver, set);
  Eigen::VectorXd wRef = Eigen::VectorXd::Zero(shapes), w(shapes);
  std::vector<signed char> stateRef(shapes, solver.mode() == SolverMode::Unconstrained ? 0 : -1);
  RowMajorMatrix take(frames, solver.basis().rows()), byFrame(frames, shapes);
  std::vector<char> valid(frames, 1);
  for (int f = 0; f < frames; ++f) {
    const Eigen::VectorXd d = displacements(f);
    take.row(f) = d.transpose();
    if (f % 17 == 9) {
      valid[f] = 0;
      continue;
    }
    sequence.solve(d.data(), w.data());
    byFrame.row(f) = w.transpose();
    ASSERT_TRUE(straightforwardWeights(solver, set, d, wRef, stateRef));
    for (int s = 0; s < shapes; ++s)
      ASSERT_EQ(w[s], wRef[s]) << toString(solver.mode()) << ", " << set.size()
                               << " markers, frame " << f << " shape " << s;
  }
  EXPECT_EQ(sequence.nonConverged(), 0);
  if (iterations) *iterations += sequence.iterations();
  SetWeightSolver blocks(solver, set);
  RowMajorMatrix byBlock;
  blocks.solveFrames(take, valid, byBlock);
  ASSERT_EQ(byBlock.rows(), frames);
  ASSERT_EQ(byBlock.cols(), shapes);
  for (int f = 0; f < frames; ++f)
    for (int s = 0; s < shapes; ++s) {
      if (!valid[f]) {
        ASSERT_TRUE(std::isnan(byBlock(f, s))) << "frame " << f;
        continue;
      }
      ASSERT_TRUE(test::sameBits(byBlock(f, s), byFrame(f, s)))
          << toString(solver.mode()) << ", " << set.size() << " markers, frame " << f << " shape "
          << s << ": " << byBlock(f, s) << " in blocks, " << byFrame(f, s) << " frame by frame";
    }
  EXPECT_EQ(blocks.iterations(), sequence.iterations());
  EXPECT_EQ(blocks.nonConverged(), sequence.nonConverged());
}

}  // namespace

TEST(SolverFast, SetSolverMatchesTheStraightforwardSolvePerFrameWithGaps) {
  for (SimdPath path : paths()) {
    const ScopedSimdPath scoped(path);
    SCOPED_TRACE(toString(path));
    Random random(12);
    const int markers = 20, shapes = 25;
    const WeightSolver solver(randomBasis(markers, shapes, random), SolverMode::Bounded);
    const std::vector<int> set = {0, 2, 3, 7, 11, 12, 19};
    SetWeightSolver sequence(solver, set);
    // The straightforward version: B^T d by Eigen's row products, the Gram matrix rebuilt per
    // frame, a fresh factorisation every time (matrix version 0), the same warm start carried.
    Eigen::MatrixXd gram = Eigen::MatrixXd::Identity(shapes, shapes) * solver.ridge();
    for (int m : set) gram += solver.markerGram(m);
    Eigen::VectorXd wRef = Eigen::VectorXd::Zero(shapes);
    std::vector<signed char> stateRef(shapes, -1);
    Eigen::VectorXd w(shapes);
    for (int f = 0; f < 200; ++f) {
      Eigen::VectorXd truth(shapes);
      for (int s = 0; s < shapes; ++s) truth[s] = 0.5 + 0.5 * std::sin(0.05 * f + s);
      Eigen::VectorXd d = solver.basis() * truth;
      for (int i = 0; i < d.size(); ++i) d[i] += 0.2 * random.normal();
      if (f % 7 == 3) d.segment<3>(3 * 7).setConstant(std::numeric_limits<double>::quiet_NaN());
      sequence.solve(d.data(), w.data());
      Eigen::MatrixXd h = gram;
      const Eigen::VectorXd c = straightforwardSystem(solver, set, d, h);
      reference::StraightforwardBoxQp fresh(shapes);
      fresh.solve(h, c, 0.0, 1.0, wRef, stateRef);
      for (int s = 0; s < shapes; ++s) ASSERT_EQ(w[s], wRef[s]) << "frame " << f << " shape " << s;
    }
  }
}

namespace {

// A random symmetric positive definite n x n matrix, as a Gram matrix with a ridge.
Eigen::MatrixXd randomGram(int n, int rows, Random& random) {
  Eigen::MatrixXd b(rows, n);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < n; ++j) b(i, j) = random.normal() * (j % 5 + 1);
  Eigen::MatrixXd h = b.transpose() * b;
  h += Eigen::MatrixXd::Identity(n, n) * (1e-10 * h.trace() / n);
  return h;
}

}  // namespace

TEST(SolverFast, RowFactorAndSolveEqualTheStraightforwardOnesBitForBit) {
  for (SimdPath path : paths()) {
    const ScopedSimdPath scoped(path);
    SCOPED_TRACE(toString(path));
    Random random(31);
    for (int n : {1, 2, 3, 7, 16, 33, 50, 64}) {
      const Eigen::MatrixXd h = randomGram(n, n + 5, random);
      // A submatrix too: every other variable.
      for (int stride : {1, 2}) {
        std::vector<int> indices;
        for (int i = 0; i < n; i += stride) indices.push_back(i);
        const int nf = static_cast<int>(indices.size());
        Eigen::MatrixXd sub(nf, nf);
        for (int a = 0; a < nf; ++a)
          for (int b = 0; b < nf; ++b) sub(a, b) = h(indices[a], indices[b]);
        Eigen::MatrixXd plain = sub;
        ASSERT_TRUE(reference::choleskyInPlace(plain, nf));
        std::vector<double> rows(static_cast<std::size_t>(nf) * nf);
        ASSERT_TRUE(choleskyRowsOf(h, indices.data(), nf, rows.data()));
        for (int k = 0; k < nf; ++k)
          for (int i = k; i < nf; ++i)
            ASSERT_EQ(rows[static_cast<std::size_t>(k) * nf + i], plain(k, i))
                << n << " " << k << " " << i;
        Eigen::VectorXd b(nf);
        for (int a = 0; a < nf; ++a) b[a] = random.normal();
        Eigen::VectorXd x = b, y = b;
        reference::choleskySolveInPlace(plain, nf, x.data());
        choleskySolveRows(rows.data(), nf, y.data());
        for (int a = 0; a < nf; ++a) ASSERT_EQ(x[a], y[a]) << n << " " << a;
      }
    }
    Eigen::MatrixXd notDefinite = Eigen::MatrixXd::Identity(3, 3);
    notDefinite(2, 2) = -1.0;
    std::vector<double> rows(9);
    const int all[] = {0, 1, 2};
    EXPECT_FALSE(choleskyRowsOf(notDefinite, all, 3, rows.data()));
  }
}

// A free set that begins as an earlier one (the active-set steps bind or release a variable or
// two) is factored from the earlier factor's rows: the same factor and the same solve, bit for
// bit, as the straightforward factorisation of its own block.
TEST(SolverFast, FactorStartedFromAnEarlierSetsRowsEqualsTheStraightforwardOne) {
  for (SimdPath path : paths()) {
    const ScopedSimdPath scoped(path);
    SCOPED_TRACE(toString(path));
    Random random(53);
    const int n = 47;
    const Eigen::MatrixXd h = randomGram(n, 20, random);
    int checked = 0, sharedPrefixes = 0;
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<int> earlier, later;
      for (int i = 0; i < n; ++i)
        if (random.uniform() < 0.55) earlier.push_back(i);
      // The later set: the earlier one with one to three variables dropped or added, at any
      // place (the prefix is what comes before the first change).
      std::vector<char> in(n, 0);
      for (int i : earlier) in[i] = 1;
      const int changes = 1 + trial % 3;
      for (int c = 0; c < changes; ++c) {
        const int v = static_cast<int>(random.uniform() * n) % n;
        in[v] = !in[v];
      }
      for (int i = 0; i < n; ++i)
        if (in[i]) later.push_back(i);
      const int ne = static_cast<int>(earlier.size()), nl = static_cast<int>(later.size());
      if (ne == 0 || nl == 0) continue;
      int prefix = 0;
      while (prefix < ne && prefix < nl && earlier[prefix] == later[prefix]) ++prefix;
      sharedPrefixes += prefix >= 4;
      std::vector<double> earlierRows(static_cast<std::size_t>(ne) * ne);
      ASSERT_TRUE(choleskyRowsOf(h, earlier.data(), ne, earlierRows.data()));
      std::vector<double> laterRows(static_cast<std::size_t>(nl) * nl);
      Eigen::VectorXd b(nl);
      for (int a = 0; a < nl; ++a) b[a] = random.normal();
      Eigen::VectorXd y = b;
      ASSERT_TRUE(detail::choleskyRowsForwardFrom(h, later.data(), nl, laterRows.data(), y.data(),
                                                  {earlier.data(), ne, earlierRows.data()}));
      detail::backwardSolveRows(laterRows.data(), nl, y.data());
      Eigen::MatrixXd plain(nl, nl);
      for (int a = 0; a < nl; ++a)
        for (int c = 0; c < nl; ++c) plain(a, c) = h(later[a], later[c]);
      ASSERT_TRUE(reference::choleskyInPlace(plain, nl));
      for (int k = 0; k < nl; ++k)
        for (int i = k; i < nl; ++i)
          ASSERT_EQ(laterRows[static_cast<std::size_t>(k) * nl + i], plain(k, i))
              << "trial " << trial << " row " << k << " column " << i;
      Eigen::VectorXd x = b;
      reference::choleskySolveInPlace(plain, nl, x.data());
      for (int a = 0; a < nl; ++a) ASSERT_EQ(x[a], y[a]) << "trial " << trial << " " << a;
      ++checked;
    }
    EXPECT_GT(checked, 150);
    EXPECT_GT(sharedPrefixes, 100);  // most factors were made from earlier rows
  }
}

TEST(SolverFast, CachedBoxQpMatchesTheStraightforwardOneOnRandomSequences) {
  for (SimdPath path : paths()) {
    const ScopedSimdPath scoped(path);
    SCOPED_TRACE(toString(path));
    Random random(77);
    const double inf = std::numeric_limits<double>::infinity();
    long long hits = 0;
    for (int n : {1, 4, 12, 30, 50, 64}) {
      for (int rows : {n / 3 + 1, 3 * n}) {  // under- and overdetermined
        const Eigen::MatrixXd h = randomGram(n, rows, random);
        for (double upper : {1.0, inf}) {
          for (bool useCache : {true, false}) {
            FreeSetFactorCache cache(useCache ? 512 : 1);
            BoxQpSolver fast(n);
            reference::StraightforwardBoxQp plain(n);
            Eigen::VectorXd wFast = Eigen::VectorXd::Zero(n), wPlain = wFast;
            std::vector<signed char> sFast(n, -1), sPlain(n, -1);
            Eigen::VectorXd truth(n);
            for (int frame = 0; frame < 60; ++frame) {
              // A smooth sequence of answers with a few weights at or beyond the bounds.
              for (int s = 0; s < n; ++s) truth[s] = 0.6 * std::sin(0.1 * frame + s) + 0.3;
              Eigen::VectorXd c = h * truth;
              for (int s = 0; s < n; ++s) c[s] += 0.05 * random.normal() * std::sqrt(h(s, s));
              const int a = fast.solve(h, &cache, c, 0.0, upper, wFast, sFast);
              const int b = plain.solve(h, c, 0.0, upper, wPlain, sPlain);
              ASSERT_EQ(a, b) << "n " << n << " frame " << frame;
              ASSERT_EQ(sFast, sPlain) << "n " << n << " frame " << frame;
              for (int s = 0; s < n; ++s)
                ASSERT_EQ(wFast[s], wPlain[s]) << "n " << n << " frame " << frame << " shape " << s;
            }
            hits += cache.hits();
          }
        }
      }
    }
    EXPECT_GT(hits, 0);  // the cache was used, not only filled
  }
}

// Every mode, runs of frames sharing their gaps (the gap Gram and its cache are kept from frame
// to frame) and runs with changing gaps, against a fresh solve per frame; with 50 shapes, and
// with 70, more than the factor cache takes (64): the set solver without a cache.
TEST(SolverFast, SetSolverMatchesFreshSolvesInEveryModeWithGapRuns) {
  for (SimdPath path : paths())
    for (int shapes : {50, 70}) {
      const ScopedSimdPath scoped(path);
      SCOPED_TRACE(toString(path) + ", " + std::to_string(shapes) + " shapes");
      Random random(5);
      const int markers = 30;
      const Eigen::MatrixXd basis = randomBasis(markers, shapes, random);
      for (SolverMode mode :
           {SolverMode::Bounded, SolverMode::NonNegative, SolverMode::Unconstrained}) {
        const WeightSolver solver(basis, mode);
        std::vector<int> set;
        for (int m = 0; m < markers; m += 2) set.push_back(m);
        expectStraightforwardWeights(solver, set, 240, [&](int f) {
          Eigen::VectorXd truth = Eigen::VectorXd::Zero(shapes);
          for (int s = 0; s < shapes; s += 3) truth[s] = 0.5 + 0.6 * std::sin(0.04 * f + s);
          Eigen::VectorXd d = solver.basis() * truth;
          for (int i = 0; i < d.size(); ++i) d[i] += 0.1 * random.normal();
          const double nan = std::numeric_limits<double>::quiet_NaN();
          if (f >= 40 && f < 90) d.segment<3>(3 * 4).setConstant(nan);        // a long gap
          if (f >= 60 && f < 70) d.segment<3>(3 * 10).setConstant(nan);       // overlapping it
          if (f % 11 == 5) d.segment<3>(3 * (f % markers)).setConstant(nan);  // isolated gaps
          return d;
        });
      }
    }
}

// The small, nearly flat sets of the evaluation (4 to 7 markers: 12 to 21 equations against
// 50 shapes, curvature the ridge alone in most directions), where block pivoting cycles and
// the active-set method finishes (about one frame in seven here, as on the virtual study):
// the set solver against a fresh straightforward solve per frame in every mode, with a run
// of gaps, isolated gaps (together they leave 2 of 4 markers), and a jump in the performance
// that changes many weights at once.
TEST(SolverFast, SetSolverMatchesFreshSolvesOnNearlyFlatSmallSets) {
  for (SimdPath path : paths()) {
    const ScopedSimdPath scoped(path);
    SCOPED_TRACE(toString(path));
    Random random(23);
    const int markers = 40, shapes = 50;
    // Shapes in groups of close relatives (as left/right and neighbouring blendshapes are):
    // few well-determined directions, many flat ones.
    const Eigen::MatrixXd common = randomBasis(markers, 6, random);
    Eigen::MatrixXd basis = 0.05 * randomBasis(markers, shapes, random);
    for (int s = 0; s < shapes; ++s) basis.col(s) += common.col(s % 6);
    const std::vector<std::vector<int>> sets = {
        {3, 17, 29, 38}, {0, 9, 14, 22, 31}, {1, 5, 8, 19, 26, 33, 39}};
    for (SolverMode mode :
         {SolverMode::Bounded, SolverMode::NonNegative, SolverMode::Unconstrained}) {
      const WeightSolver solver(basis, mode);
      long long iterations = 0, frames = 0;
      for (const std::vector<int>& set : sets) {
        expectStraightforwardWeights(
            solver, set, 120,
            [&](int f) {
              Eigen::VectorXd truth = Eigen::VectorXd::Zero(shapes);
              for (int s = 0; s < shapes; s += 2) truth[s] = 0.1 + 0.3 * std::sin(0.07 * f + s);
              if (f >= 60 && f < 64) truth = truth.reverse().eval();  // a jump
              Eigen::VectorXd d = solver.basis() * truth;
              for (int i = 0; i < d.size(); ++i) d[i] += 0.1 * random.normal();
              const double nan = std::numeric_limits<double>::quiet_NaN();
              if (f >= 20 && f < 35) d.segment<3>(3 * set.front()).setConstant(nan);  // a run
              if (f % 13 == 6) d.segment<3>(3 * set.back()).setConstant(nan);  // isolated gaps
              return d;
            },
            &iterations);
        frames += 120;
      }
      // Many steps per frame (pivoting alone ends most frames of a take in one or two).
      if (mode != SolverMode::Unconstrained) {
        EXPECT_GT(iterations, 3 * frames) << toString(mode);  // 9.8 bounded, 3.7 nonneg
      }
    }
  }
}

// Frames started from another set's active sets (what the greedy search does with a set one
// unit away) end on the same minimiser as a plain solve: checked against the textbook
// active-set method started cold every frame (tests/plain_weight_solve.h), in both bounded
// modes, with gap runs, and with the start from a set that differs by two markers and from
// one that shares nothing. The recorded active sets are those of the weights.
TEST(SolverFast, FramesStartedFromAnotherSetsActiveSetsEndOnThePlainMinimiser) {
  Random random(31);
  const int markers = 24, shapes = 30, frames = 90;
  const Eigen::MatrixXd basis = randomBasis(markers, shapes, random);
  RowMajorMatrix take(frames, 3 * markers);
  for (int f = 0; f < frames; ++f) {
    Eigen::VectorXd truth(shapes);
    for (int s = 0; s < shapes; ++s) truth[s] = 0.5 + 0.7 * std::sin(0.05 * f + 1.3 * s);
    Eigen::VectorXd d = basis * truth;
    for (int i = 0; i < d.size(); ++i) d[i] += 0.3 * random.normal();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (f >= 10 && f < 30) d.segment<3>(3 * 4).setConstant(nan);
    if (f % 7 == 3) d.segment<3>(3 * (f % markers)).setConstant(nan);
    take.row(f) = d.transpose();
  }
  std::vector<char> valid(frames, 1);
  valid[17] = 0;
  const std::vector<int> set = {0, 2, 4, 5, 8, 11, 13, 16, 20, 22};
  const std::vector<int> near = {0, 2, 3, 4, 5, 8, 11, 13, 16, 19, 20, 22};
  const std::vector<int> apart = {1, 6, 7, 9, 10, 12, 14, 15, 17, 18, 21, 23};
  for (SolverMode mode : {SolverMode::Bounded, SolverMode::NonNegative}) {
    const WeightSolver solver(basis, mode);
    const double ridge = test::documentedRidge(basis);
    for (const std::vector<int>* start : {&near, &apart}) {
      FrameActiveSets startSets, ended;
      RowMajorMatrix startWeights, w;
      SetWeightSolver(solver, *start).solveFrames(take, valid, startWeights, nullptr, &startSets);
      SetWeightSolver fromStart(solver, set);
      fromStart.solveFrames(take, valid, w, &startSets, &ended);
      EXPECT_EQ(fromStart.nonConverged(), 0);
      for (int f = 0; f < frames; ++f) {
        if (!valid[f]) {
          EXPECT_TRUE(std::isnan(w(f, 0)));
          EXPECT_EQ(ended.row(f).cwiseAbs().sum(), 0) << "a frame not solved has no active set";
          continue;
        }
        const Eigen::VectorXd plain = test::plainWeights(
            test::normalEquations(basis, take.row(f).data(), set, ridge), solver.lowerBound(),
            solver.upperBound());
        for (int s = 0; s < shapes; ++s) {
          EXPECT_NEAR(w(f, s), plain[s], 1e-10 * std::max(1.0, std::abs(plain[s])))
              << toString(mode) << ", frame " << f << " shape " << s;
          if (ended(f, s) < 0) {
            EXPECT_EQ(w(f, s), solver.lowerBound());
          } else if (ended(f, s) > 0) {
            EXPECT_EQ(w(f, s), solver.upperBound());
          }
        }
      }
    }
  }
}

// The factor cache keeps what was put in it, under its free set, until it starts over when
// full; the storage it hands out after starting over holds no old entry.
TEST(SolverFast, FactorCacheFindsWhatWasInsertedAndStartsOverWhenFull) {
  FreeSetFactorCache cache(8);
  auto fill = [](double* factor, int nf, std::uint64_t set) {
    for (int i = 0; i < nf * nf; ++i) factor[i] = static_cast<double>(set) + 0.001 * i;
  };
  // Free sets that differ in one bit, in high bits and in all bits; sizes up to 64 variables.
  const std::vector<std::uint64_t> sets = {0x1,    0x3,    0x8000000000000000ULL, ~0ULL,
                                           0x5555, 0x5554, 0xF0F0F0F0F0F0F0F0ULL, 0x2};
  for (std::size_t s = 0; s < sets.size(); ++s) {
    const int nf = 1 + static_cast<int>(s * 9 % 64);
    ASSERT_EQ(cache.find(sets[s]), nullptr);
    fill(cache.insert(sets[s], nf), nf, sets[s]);
  }
  EXPECT_EQ(cache.size(), 8u);
  for (std::size_t s = 0; s < sets.size(); ++s) {
    const int nf = 1 + static_cast<int>(s * 9 % 64);
    const double* factor = cache.find(sets[s]);
    ASSERT_NE(factor, nullptr) << s;
    for (int i = 0; i < nf * nf; ++i)
      ASSERT_EQ(factor[i], static_cast<double>(sets[s]) + 0.001 * i) << s << ", " << i;
  }
  EXPECT_EQ(cache.find(0x4), nullptr);
  EXPECT_EQ(cache.hits(), 8);
  EXPECT_EQ(cache.misses(), 8);
  // The ninth set starts the cache over: only it is found afterwards.
  fill(cache.insert(0x4, 64), 64, 0x4);
  EXPECT_EQ(cache.size(), 1u);
  EXPECT_NE(cache.find(0x4), nullptr);
  for (std::uint64_t set : sets) EXPECT_EQ(cache.find(set), nullptr);
  cache.clear();
  EXPECT_EQ(cache.size(), 0u);
  EXPECT_EQ(cache.find(0x4), nullptr);
}

// It also starts over when its memory is used up (2 MB: 64 factors of 64 variables), however
// few factors that is.
TEST(SolverFast, FactorCacheStartsOverWhenItsMemoryIsUsedUp) {
  FreeSetFactorCache cache(512);
  for (std::uint64_t set = 1; set <= 64; ++set) {
    double* factor = cache.insert(set, 64);
    factor[0] = static_cast<double>(set), factor[64 * 64 - 1] = -static_cast<double>(set);
  }
  EXPECT_EQ(cache.size(), 64u);
  for (std::uint64_t set = 1; set <= 64; ++set) {
    const double* factor = cache.find(set);
    ASSERT_NE(factor, nullptr) << set;
    EXPECT_EQ(factor[0], static_cast<double>(set));
    EXPECT_EQ(factor[64 * 64 - 1], -static_cast<double>(set));
  }
  cache.insert(65, 64);
  EXPECT_EQ(cache.size(), 1u);
  EXPECT_EQ(cache.find(1), nullptr);
  EXPECT_NE(cache.find(65), nullptr);
}
