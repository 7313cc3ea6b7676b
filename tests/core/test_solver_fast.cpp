// The set solver (precomputed Gram of the set, gap markers subtracted, warm start) against the
// straightforward solve of each frame: the same weights, bit for bit.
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
