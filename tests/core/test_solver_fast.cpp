// The weight solver's reused Cholesky columns against factoring afresh: the same weights, bit
// for bit, over sequences of frames of large and small marker sets, with and without gaps.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/random.h"
#include "core/weight_solver.h"

using namespace markerlab;

namespace {

Eigen::MatrixXd randomBasis(int markers, int shapes, Random& random) {
  Eigen::MatrixXd basis(3 * markers, shapes);
  for (int i = 0; i < basis.rows(); ++i)
    for (int j = 0; j < shapes; ++j) basis(i, j) = random.normal() * (j % 5 + 1);
  return basis;
}

}  // namespace

TEST(SolverFast, ReusedFactorGivesTheSameWeightsAsAFreshOne) {
  Random random(11);
  for (SolverMode mode : {SolverMode::Bounded, SolverMode::NonNegative}) {
    for (int markers : {4, 12, 40}) {
      const int shapes = 30;
      const Eigen::MatrixXd basis = randomBasis(markers, shapes, random);
      const Eigen::MatrixXd h = basis.transpose() * basis +
                                1e-10 * (basis.squaredNorm() / shapes) *
                                    Eigen::MatrixXd::Identity(shapes, shapes);
      const double lower = 0.0;
      const double upper = mode == SolverMode::Bounded ? 1.0 : std::numeric_limits<double>::infinity();
      BoxQpSolver reused(shapes);
      Eigen::VectorXd w = Eigen::VectorXd::Zero(shapes);
      std::vector<signed char> state(shapes, -1);
      for (int f = 0; f < 300; ++f) {
        Eigen::VectorXd truth(shapes);
        for (int s = 0; s < shapes; ++s)
          truth[s] = 0.6 * std::sin(0.07 * f + s) + 0.3 * random.normal();
        Eigen::VectorXd d = basis * truth;
        for (int i = 0; i < d.size(); ++i) d[i] += 0.3 * random.normal();
        const Eigen::VectorXd c = basis.transpose() * d;
        // The fresh solver starts from the same warm start.
        Eigen::VectorXd wFresh = w;
        std::vector<signed char> stateFresh = state;
        BoxQpSolver fresh(shapes);
        const int a = reused.solve(h, c, lower, upper, w, state, 1);
        const int b = fresh.solve(h, c, lower, upper, wFresh, stateFresh);
        ASSERT_EQ(a, b) << markers << " markers, frame " << f;
        ASSERT_EQ(state, stateFresh);
        for (int s = 0; s < shapes; ++s) ASSERT_EQ(w[s], wFresh[s]) << "frame " << f;
      }
    }
  }
}

TEST(SolverFast, SetSolverMatchesTheStraightforwardSolvePerFrameWithGaps) {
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
    Eigen::VectorXd c = Eigen::VectorXd::Zero(shapes);
    Eigen::MatrixXd h = gram;
    for (int m : set) {
      if (!d.segment<3>(3 * m).allFinite()) {
        h -= solver.markerGram(m);
        continue;
      }
      for (int a = 0; a < 3; ++a)
        c.noalias() += solver.basis().row(3 * m + a).transpose() * d[3 * m + a];
    }
    BoxQpSolver fresh(shapes);
    fresh.solve(h, c, 0.0, 1.0, wRef, stateRef);
    for (int s = 0; s < shapes; ++s) ASSERT_EQ(w[s], wRef[s]) << "frame " << f << " shape " << s;
  }
}
