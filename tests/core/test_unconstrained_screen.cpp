// The greedy search's unconstrained screen (per-unit Grams and right-hand sides, gaps by a
// Woodbury correction of the set's factor) against a fresh least-squares solve of every frame
// with the same markers: Eigen's Cholesky of the normal equations built here, gap markers
// left out.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "core/evaluation/unconstrained_screen.h"
#include "core/util/random.h"
#include "plain_weight_solve.h"

using namespace markerlab;

TEST(UnconstrainedScreen, MatchesAFreshLeastSquaresSolveOfEveryFrameWithGaps) {
  Random random(17);
  const int markers = 14, shapes = 6, frames = 60;
  Eigen::MatrixXd basis(3 * markers, shapes);
  for (int i = 0; i < basis.rows(); ++i)
    for (int s = 0; s < shapes; ++s) basis(i, s) = random.normal() * (s % 3 + 1);
  const WeightSolver solver(basis, SolverMode::Unconstrained);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<FrameMatrix> takes(2, FrameMatrix(frames, 3 * markers));
  std::vector<Eigen::MatrixXd> reference(2, Eigen::MatrixXd(frames, shapes));
  FrameSelection chosen(2, std::vector<char>(frames, 1));
  for (int t = 0; t < 2; ++t)
    for (int f = 0; f < frames; ++f) {
      for (int i = 0; i < 3 * markers; ++i) takes[t](f, i) = random.normal();
      for (int s = 0; s < shapes; ++s) reference[t](f, s) = random.uniform();
      // Gaps: runs of one marker, isolated ones, and frames with three at once.
      if (f >= 10 && f < 25) takes[t].block<1, 3>(f, 3 * 2).setConstant(nan);
      if (f % 7 == t) takes[t].block<1, 3>(f, 3 * (f % markers)).setConstant(nan);
      if (f % 11 == 4)
        for (int m : {0, 5, 9}) takes[t].block<1, 3>(f, 3 * m).setConstant(nan);
      if (f % 9 == 8) chosen[t][f] = 0;
    }
  reference[1](3, 4) = nan;  // an entry the reference has not
  // Units of one, two and three markers.
  const std::vector<std::vector<int>> units = {{0, 1}, {2}, {3, 4}, {5, 6, 7}, {8, 9},
                                               {10},   {11, 12}, {13}};
  const UnconstrainedScreen screen(solver, takes, chosen, reference, units);
  // Every set keeps at least as many equations as shapes in every frame, gaps and all: where
  // the ridge alone curves a direction, any two solves differ by about eps * |G| / ridge.
  const std::vector<std::vector<int>> sets = {
      {0, 1, 2, 3, 4, 5, 6, 7}, {0, 1, 3, 4}, {1, 3, 6}, {2, 4, 5, 7}};
  for (const std::vector<int>& set : sets) {
    std::vector<int> faceMarkers;
    for (int u : set) faceMarkers.insert(faceMarkers.end(), units[u].begin(), units[u].end());
    double squaredSum = 0.0;
    long count = 0;
    for (int t = 0; t < 2; ++t)
      for (int f = 0; f < frames; ++f) {
        if (!chosen[t][f]) continue;
        const test::NormalEquations e = test::normalEquations(
            basis, takes[t].row(f).data(), faceMarkers, test::documentedRidge(basis));
        const Eigen::VectorXd w = e.h.llt().solve(e.c);
        for (int s = 0; s < shapes; ++s) {
          if (!std::isfinite(reference[t](f, s))) continue;
          squaredSum += (w[s] - reference[t](f, s)) * (w[s] - reference[t](f, s));
          ++count;
        }
      }
    const SetError got = screen.error(set);
    EXPECT_EQ(got.count, count);
    EXPECT_NEAR(got.squaredSum, squaredSum, 1e-10 * squaredSum) << set.size() << " units";
  }
}
