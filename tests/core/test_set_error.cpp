// The error of a marker set over chosen frames (core/evaluation/set_error): against weights
// solved here frame by frame with the textbook active-set method (tests/plain_weight_solve.h),
// and, where only a few frames are chosen (the evaluator then solves copies of their rows
// alone), bit for bit against the whole take solved with those frames marked, which is what it
// computed before.
#include <gtest/gtest.h>

#include <cmath>

#include "core/animation/take_weights.h"
#include "core/evaluation/set_error.h"
#include "core/util/random.h"
#include "plain_weight_solve.h"
#include "same_bits.h"

using namespace markerlab;

namespace {

struct Actor {
  Eigen::MatrixXd basis;
  std::vector<FrameMatrix> takes;
  std::vector<std::vector<char>> used;
};

// 12 face markers, 20 correlated shapes, takes of 300 and 170 frames (or as given) with gap
// runs and isolated gaps, weights in and beyond the box so that bounds bind; frame 5 of every
// 11 unused.
Actor syntheticActor(const std::vector<int>& takeFrames = {300, 170}) {
  Random random(7, 3, 1);
  Actor a;
  const int markers = 12, shapes = 20;
  a.basis.resize(3 * markers, shapes);
  for (int i = 0; i < a.basis.rows(); ++i)
    for (int j = 0; j < shapes; ++j) a.basis(i, j) = random.normal() * (1.0 + j % 4);
  for (int frames : takeFrames) {
    FrameMatrix take(frames, 3 * markers);
    std::vector<char> used(frames, 1);
    for (int f = 0; f < frames; ++f) {
      Eigen::VectorXd w(shapes);
      for (int j = 0; j < shapes; ++j) w[j] = 0.6 * std::sin(0.05 * f * (j + 1) + j) + 0.2;
      Eigen::VectorXd d = a.basis * w;
      for (int i = 0; i < d.size(); ++i) d[i] += 0.05 * random.normal();
      take.row(f) = d.transpose();
      if ((f / 9) % 4 == 1) take.block<1, 3>(f, 3 * 2).setConstant(std::nan(""));  // a gap run
      if (f % 13 == 0) take.block<1, 3>(f, 3 * 7).setConstant(std::nan(""));
      if (f % 11 == 5) used[f] = 0;
    }
    a.takes.push_back(std::move(take));
    a.used.push_back(std::move(used));
  }
  return a;
}

// A take's weights from one SetWeightSolver::solveFrames call on the whole take: what
// solveTakeWeights gave before it solved blocks of frames (rows of frames not used NaN).
Eigen::MatrixXd wholeTakeWeights(const WeightSolver& solver, const FrameMatrix& take,
                                 const std::vector<char>& used, const std::vector<int>& set,
                                 int* notConverged = nullptr,
                                 const FrameActiveSets* startFrom = nullptr,
                                 FrameActiveSets* endedOn = nullptr) {
  SetWeightSolver solve(solver, set);
  RowMajorMatrix weights;
  solve.solveFrames(take, used, weights, startFrom, endedOn);
  if (notConverged) *notConverged += solve.nonConverged();
  return weights;
}

// The error as it was first computed: the whole take solved with the frames `used` marks, its
// difference from the complete set's summed in storage order (shape by shape, frames in
// order), takes in order; each take's frames started from its active sets in `startFrom` and
// their final ones written to `endedOn`, when given.
SetError storageOrderError(const WeightSolver& solver, const Actor& a,
                           const std::vector<Eigen::MatrixXd>& complete,
                           const std::vector<int>& set, const FrameSelection& used,
                           const TakeActiveSets* startFrom = nullptr,
                           TakeActiveSets* endedOn = nullptr) {
  SetError e;
  e.shapeSquaredSum = Eigen::VectorXd::Zero(solver.shapeCount());
  e.shapeCount = Eigen::VectorXi::Zero(solver.shapeCount());
  if (endedOn) endedOn->resize(a.takes.size());
  for (std::size_t t = 0; t < a.takes.size(); ++t) {
    const Eigen::MatrixXd diff = wholeTakeWeights(solver, a.takes[t], used[t], set, &e.notConverged,
                                                  startFrom ? &(*startFrom)[t] : nullptr,
                                                  endedOn ? &(*endedOn)[t] : nullptr) -
                                 complete[t];
    for (Eigen::Index i = 0; i < diff.size(); ++i) {
      const double d = diff.data()[i];
      if (!std::isfinite(d)) continue;
      e.squaredSum += d * d;
      ++e.count;
      e.shapeSquaredSum[i / diff.rows()] += d * d;
      ++e.shapeCount[i / diff.rows()];
    }
  }
  return e;
}

}  // namespace

TEST(SetError, FewChosenFramesGiveTheTextbookErrorAndTheWholeTakesBits) {
  const Actor a = syntheticActor();
  for (SolverMode mode :
       {SolverMode::Bounded, SolverMode::NonNegative, SolverMode::Unconstrained}) {
    const WeightSolver solver(a.basis, mode);
    const std::vector<Eigen::MatrixXd> complete = completeSetWeights(solver, a.takes, a.used);
    const SetErrorEvaluator evaluator(solver, a.takes, a.used, complete);
    for (int stride : {1, 3, 17}) {
      const FrameSelection frames = everyNthFrame(a.used, stride);
      for (const std::vector<int>& set :
           {std::vector<int>{0, 2, 5}, std::vector<int>{1, 2, 3, 7, 9},
            std::vector<int>{0, 2, 4, 6, 7, 8, 10, 11},
            std::vector<int>{0, 1, 2, 3, 4, 6, 7, 8, 10, 11}}) {
        const SetError e = evaluator.evaluate(set, &frames);
        // The textbook weights of every chosen frame, cold, against the complete set's, the
        // complete set's also solved the textbook way.
        double squared = 0.0;
        long count = 0;
        std::vector<int> all(12);
        for (int m = 0; m < 12; ++m) all[m] = m;
        const double ridge = test::documentedRidge(a.basis);
        for (std::size_t t = 0; t < a.takes.size(); ++t)
          for (Eigen::Index f = 0; f < a.takes[t].rows(); ++f) {
            if (!frames[t][f]) continue;
            const Eigen::VectorXd mine = test::plainWeights(
                test::normalEquations(a.basis, a.takes[t].row(f).data(), set, ridge),
                solver.lowerBound(), solver.upperBound());
            const Eigen::VectorXd reference = test::plainWeights(
                test::normalEquations(a.basis, a.takes[t].row(f).data(), all, ridge),
                solver.lowerBound(), solver.upperBound());
            squared += (mine - reference).squaredNorm();
            count += mine.size();
          }
        ASSERT_EQ(e.count, count) << toString(mode) << " stride " << stride;
        // Where the gaps leave fewer equations than shapes, mode none is up to the ridge
        // alone: too ill-conditioned for two factorisations to agree closely (1e-6 here).
        const bool wellPosed = mode != SolverMode::Unconstrained || 3 * (set.size() - 2) >= 20;
        // Two factorisations of nearly flat systems (frames whose gaps leave fewer equations
        // than shapes) agree to about 1e-8 here; a frame too many or too few moves the mean by
        // about 1 / count, far more.
        if (wellPosed) {
          EXPECT_NEAR(e.mse(), squared / count, 1e-6 * (squared / count))
              << toString(mode) << " stride " << stride << ", " << set.size() << " markers";
        }

        // What the evaluator computed before it solved copies of the chosen rows: the whole
        // take with only those frames marked, summed in storage order.
        FrameSelection marked = a.used;
        for (std::size_t t = 0; t < marked.size(); ++t)
          for (std::size_t f = 0; f < marked[t].size(); ++f)
            marked[t][f] = marked[t][f] && frames[t][f];
        TakeActiveSets endedWhole, ended;
        const SetError whole =
            storageOrderError(solver, a, complete, set, marked, nullptr, &endedWhole);
        const SetError recorded = evaluator.evaluate(set, &frames, nullptr, &ended);
        EXPECT_TRUE(test::sameBits(e.squaredSum, whole.squaredSum))
            << toString(mode) << " stride " << stride;
        EXPECT_TRUE(test::sameBits(e.shapeSquaredSum, whole.shapeSquaredSum));
        EXPECT_TRUE(test::sameBits(recorded.squaredSum, whole.squaredSum));
        // The active sets the frames ended on, at the take's frames (0 where not solved), and
        // started from, as the whole take's are.
        ASSERT_EQ(ended.size(), a.takes.size());
        for (std::size_t t = 0; t < a.takes.size(); ++t) EXPECT_TRUE(ended[t] == endedWhole[t]);
        const SetError started = evaluator.evaluate(set, &frames, &ended, nullptr);
        const SetError startedWhole =
            storageOrderError(solver, a, complete, set, marked, &endedWhole);
        EXPECT_TRUE(test::sameBits(started.squaredSum, startedWhole.squaredSum));
      }
    }
  }
}

// The blocked solve behind the evaluation and the reference weights: one SetWeightSolver
// through blocks of 256 solved frames, against one solveFrames call on the whole take.
TEST(SetError, WeightsSolvedInBlocksAreTheWholeTakesBitForBit) {
  const Actor a = syntheticActor({700, 170});
  for (SolverMode mode :
       {SolverMode::Bounded, SolverMode::NonNegative, SolverMode::Unconstrained}) {
    const WeightSolver solver(a.basis, mode);
    for (const std::vector<int>& set :
         {std::vector<int>{0, 2, 5}, std::vector<int>{0, 1, 2, 3, 4, 6, 7, 8, 10, 11}}) {
      for (std::size_t t = 0; t < a.takes.size(); ++t) {
        int wholeNotConverged = 0, blockedNotConverged = 0;
        FrameActiveSets endedWhole, endedBlocked, endedStarted, endedStartedWhole;
        const Eigen::MatrixXd whole = wholeTakeWeights(solver, a.takes[t], a.used[t], set,
                                                       &wholeNotConverged, nullptr, &endedWhole);
        Eigen::MatrixXd blocked = Eigen::MatrixXd::Constant(a.takes[t].rows(), 20, std::nan(""));
        int blocks = 0;
        solveUsedFrames(
            solver, a.takes[t], a.used[t], set, 256,
            [&](const std::vector<Eigen::Index>& frames, const RowMajorMatrix& w) {
              ASSERT_EQ(w.rows(), static_cast<Eigen::Index>(frames.size()));
              for (std::size_t i = 0; i < frames.size(); ++i)
                blocked.row(frames[i]) = w.row(static_cast<Eigen::Index>(i));
              ++blocks;
            },
            &blockedNotConverged, nullptr, &endedBlocked);
        EXPECT_EQ(blocks, t == 0 ? 3 : 1);  // 636 solved frames of the first take
        EXPECT_TRUE(test::sameBits(blocked, whole)) << toString(mode) << " take " << t;
        EXPECT_EQ(blockedNotConverged, wholeNotConverged);
        EXPECT_TRUE(endedBlocked == endedWhole);
        EXPECT_TRUE(test::sameBits(solveTakeWeights(solver, a.takes[t], a.used[t], set), whole));
        // Started from the active sets just recorded, as the greedy search starts a set's
        // frames from a neighbour's.
        const Eigen::MatrixXd startedWhole = wholeTakeWeights(
            solver, a.takes[t], a.used[t], set, nullptr, &endedWhole, &endedStartedWhole);
        Eigen::MatrixXd started = Eigen::MatrixXd::Constant(a.takes[t].rows(), 20, std::nan(""));
        solveUsedFrames(
            solver, a.takes[t], a.used[t], set, 256,
            [&](const std::vector<Eigen::Index>& frames, const RowMajorMatrix& w) {
              for (std::size_t i = 0; i < frames.size(); ++i)
                started.row(frames[i]) = w.row(static_cast<Eigen::Index>(i));
            },
            nullptr, &endedWhole, &endedStarted);
        EXPECT_TRUE(test::sameBits(started, startedWhole)) << toString(mode) << " take " << t;
        EXPECT_TRUE(endedStarted == endedStartedWhole);
      }
    }
  }
}

// Takes of more solved frames than one block of the evaluation's solve: the error is the
// storage order's of the whole take's solve, bit for bit.
TEST(SetError, TakesSolvedInSeveralBlocksKeepTheStorageOrdersBits) {
  const Actor a = syntheticActor({9000, 5000});
  const WeightSolver solver(a.basis, SolverMode::Bounded);
  const std::vector<Eigen::MatrixXd> complete = completeSetWeights(solver, a.takes, a.used);
  const SetErrorEvaluator evaluator(solver, a.takes, a.used, complete);
  for (const std::vector<int>& set :
       {std::vector<int>{0, 2, 5}, std::vector<int>{1, 2, 3, 7, 9, 11}}) {
    const SetError storage = storageOrderError(solver, a, complete, set, a.used);
    const SetError e = evaluator.evaluate(set);
    EXPECT_TRUE(test::sameBits(e.squaredSum, storage.squaredSum));
    EXPECT_TRUE(test::sameBits(e.shapeSquaredSum, storage.shapeSquaredSum));
    EXPECT_TRUE(e.shapeCount == storage.shapeCount);
    EXPECT_EQ(e.count, storage.count);
    EXPECT_EQ(e.notConverged, storage.notConverged);
  }
}

// Beyond kExactSumMaxValues (forced down here) every shape's sum and count keep their bits,
// and the total is the sum of the same terms in the documented block order, within a few units
// in the last place of the storage order's; at the limit itself nothing changes.
TEST(SetError, BeyondTheExactSizeTheErrorIsSummedBlockByBlock) {
  const Actor a = syntheticActor({9000, 5000});
  const WeightSolver solver(a.basis, SolverMode::Bounded);
  const std::vector<Eigen::MatrixXd> complete = completeSetWeights(solver, a.takes, a.used);
  long largest = 0;  // the first take's solved frames x shapes
  for (char u : a.used[0]) largest += u != 0;
  largest *= solver.shapeCount();
  SetErrorEvaluator atLimit(solver, a.takes, a.used, complete);
  atLimit.setExactSumMaxValues(largest);
  SetErrorEvaluator blocked(solver, a.takes, a.used, complete);
  blocked.setExactSumMaxValues(largest - 1);  // the first take blocked, the second not
  for (const std::vector<int>& set :
       {std::vector<int>{0, 2, 5}, std::vector<int>{1, 2, 3, 7, 9, 11}}) {
    const SetError storage = storageOrderError(solver, a, complete, set, a.used);
    EXPECT_TRUE(test::sameBits(atLimit.evaluate(set).squaredSum, storage.squaredSum));

    const SetError b = blocked.evaluate(set);
    EXPECT_TRUE(test::sameBits(b.shapeSquaredSum, storage.shapeSquaredSum));
    EXPECT_TRUE(b.shapeCount == storage.shapeCount);
    EXPECT_EQ(b.count, storage.count);
    EXPECT_EQ(b.notConverged, storage.notConverged);
    EXPECT_NEAR(b.mse(), storage.mse(), 1e-13 * storage.mse());
    // The documented order: the first take by blocks of kSolveBlockFrames solved frames,
    // within a block shape by shape, frames in order; then the second as always.
    double inOrder = 0.0;
    for (std::size_t t = 0; t < a.takes.size(); ++t) {
      const Eigen::MatrixXd diff =
          wholeTakeWeights(solver, a.takes[t], a.used[t], set) - complete[t];
      std::vector<Eigen::Index> solved;
      for (Eigen::Index f = 0; f < diff.rows(); ++f)
        if (a.used[t][f]) solved.push_back(f);
      const std::size_t block = t == 0 ? kSolveBlockFrames : solved.size();
      for (std::size_t first = 0; first < solved.size(); first += block) {
        const std::size_t last = std::min(solved.size(), first + block);
        for (Eigen::Index s = 0; s < diff.cols(); ++s)
          for (std::size_t i = first; i < last; ++i)
            if (std::isfinite(diff(solved[i], s)))
              inOrder += diff(solved[i], s) * diff(solved[i], s);
      }
    }
    EXPECT_TRUE(test::sameBits(b.squaredSum, inOrder));
    // The orders do differ on these takes, so the blocked sum is the one taken.
    EXPECT_FALSE(test::sameBits(b.squaredSum, storage.squaredSum));
  }
}
