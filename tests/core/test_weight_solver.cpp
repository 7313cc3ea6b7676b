#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <cmath>
#include <limits>

#include "core/animation/detail/box_qp.h"
#include "core/util/random.h"
#include "core/animation/weight_solver.h"

using namespace markerlab;

namespace {

Eigen::MatrixXd randomMatrix(Random& random, int rows, int cols) {
  Eigen::MatrixXd m(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) m(i, j) = random.normal();
  return m;
}

// The independent method: every assignment of each variable to {lower, upper, free} (3^n of
// them); each gives the minimiser with those variables held, and the best feasible one is the
// answer, since a strictly convex QP over a box has its minimum on exactly one such face.
Eigen::VectorXd enumerateActiveSets(const Eigen::MatrixXd& H, const Eigen::VectorXd& c,
                                    double lower, double upper) {
  const int n = static_cast<int>(c.size());
  int combinations = 1;
  for (int i = 0; i < n; ++i) combinations *= 3;
  Eigen::VectorXd best;
  double bestValue = std::numeric_limits<double>::infinity();
  for (int code = 0; code < combinations; ++code) {
    std::vector<int> kind(n);
    int rest = code;
    bool usable = true;
    for (int i = 0; i < n; ++i) {
      kind[i] = rest % 3;  // 0 free, 1 lower, 2 upper
      rest /= 3;
      if ((kind[i] == 1 && !std::isfinite(lower)) || (kind[i] == 2 && !std::isfinite(upper)))
        usable = false;
    }
    if (!usable) continue;
    Eigen::VectorXd w = Eigen::VectorXd::Zero(n);
    std::vector<int> freeVars;
    for (int i = 0; i < n; ++i) {
      if (kind[i] == 1)
        w[i] = lower;
      else if (kind[i] == 2)
        w[i] = upper;
      else
        freeVars.push_back(i);
    }
    if (!freeVars.empty()) {
      const int nf = static_cast<int>(freeVars.size());
      Eigen::MatrixXd hf(nf, nf);
      Eigen::VectorXd rhs(nf);
      for (int a = 0; a < nf; ++a) {
        rhs[a] = c[freeVars[a]];
        for (int j = 0; j < n; ++j)
          if (kind[j] != 0) rhs[a] -= H(freeVars[a], j) * w[j];
        for (int b = 0; b < nf; ++b) hf(a, b) = H(freeVars[a], freeVars[b]);
      }
      const Eigen::VectorXd z = hf.ldlt().solve(rhs);
      for (int a = 0; a < nf; ++a) w[freeVars[a]] = z[a];
    }
    if ((w.array() < lower - 1e-12).any() || (w.array() > upper + 1e-12).any()) continue;
    const double value = 0.5 * w.dot(H * w) - c.dot(w);
    if (value < bestValue) bestValue = value, best = w;
  }
  return best;
}

}  // namespace

TEST(WeightSolver, BoxQpMatchesEnumerationOfActiveSetsOnRandomProblems) {
  Random random(42);
  const double inf = std::numeric_limits<double>::infinity();
  int problems = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % 6;
    const int rows = n + static_cast<int>(random.below(6));
    const Eigen::MatrixXd b = randomMatrix(random, rows, n);
    const Eigen::VectorXd d = randomMatrix(random, rows, 1) * 2.0;
    const Eigen::MatrixXd H = b.transpose() * b + 1e-6 * Eigen::MatrixXd::Identity(n, n);
    const Eigen::VectorXd c = b.transpose() * d;
    for (auto [lower, upper] : {std::pair{0.0, 1.0}, std::pair{0.0, inf}}) {
      BoxQpSolver qp(n);
      Eigen::VectorXd w = Eigen::VectorXd::Zero(n);
      std::vector<signed char> state(n, -1);
      ASSERT_GT(qp.solve(H, nullptr, c, lower, upper, w, state), 0);
      const Eigen::VectorXd expected = enumerateActiveSets(H, c, lower, upper);
      ASSERT_EQ(expected.size(), n);
      EXPECT_LT((w - expected).cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial;
      ++problems;
    }
  }
  EXPECT_EQ(problems, 600);
}

TEST(WeightSolver, WarmStartFromAnyFeasiblePointGivesTheSameAnswer) {
  Random random(3);
  const int n = 6;
  const Eigen::MatrixXd b = randomMatrix(random, 9, n);
  const Eigen::MatrixXd H = b.transpose() * b;
  const Eigen::VectorXd c = b.transpose() * randomMatrix(random, 9, 1);
  const Eigen::VectorXd expected = enumerateActiveSets(H, c, 0.0, 1.0);
  for (int start = 0; start < 20; ++start) {
    BoxQpSolver qp(n);
    Eigen::VectorXd w(n);
    std::vector<signed char> state(n);
    for (int i = 0; i < n; ++i) {
      const auto pick = random.below(3);
      state[i] = pick == 0 ? 0 : pick == 1 ? -1 : 1;
      w[i] = state[i] < 0 ? 0.0 : state[i] > 0 ? 1.0 : random.uniform();
    }
    ASSERT_GT(qp.solve(H, nullptr, c, 0.0, 1.0, w, state), 0);
    EXPECT_LT((w - expected).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(WeightSolver, RecoversWeightsExactlyFromNoiseFreeMarkerData) {
  Random random(11);
  const int markers = 20, shapes = 8;
  const Eigen::MatrixXd basis = randomMatrix(random, 3 * markers, shapes) * 5.0;  // mm
  for (SolverMode mode :
       {SolverMode::Bounded, SolverMode::NonNegative, SolverMode::Unconstrained}) {
    const WeightSolver solver(basis, mode);
    std::vector<int> all(markers);
    for (int i = 0; i < markers; ++i) all[i] = i;
    SetWeightSolver set(solver, all);
    for (int frame = 0; frame < 30; ++frame) {
      Eigen::VectorXd truth(shapes);
      for (int s = 0; s < shapes; ++s) truth[s] = random.below(3) == 0 ? 0.0 : random.uniform();
      if (frame % 5 == 0) truth[frame % shapes] = 1.0;  // on the upper bound
      Eigen::VectorXd d = basis * truth;
      if (frame % 3 == 0) d.segment<3>(3 * (frame % markers)).setConstant(std::nan(""));  // a gap
      Eigen::VectorXd w(shapes);
      set.solve(d.data(), w.data());
      EXPECT_LT((w - truth).cwiseAbs().maxCoeff(), 1e-9) << toString(mode) << " frame " << frame;
    }
  }
}

TEST(WeightSolver, BoundsAreRespectedAndTheyMatter) {
  // One marker, one shape: displacement twice the shape gives w = 2 unbounded, 1 bounded;
  // the opposite displacement gives -2 unbounded, 0 with either bound.
  Eigen::MatrixXd basis(3, 1);
  basis << 1.0, 2.0, 2.0;
  const double plus[3] = {2.0, 4.0, 4.0}, minus[3] = {-2.0, -4.0, -4.0};
  auto solve = [&](SolverMode mode, const double* d) {
    const WeightSolver solver(basis, mode);
    SetWeightSolver set(solver, {0});
    double w = 0;
    set.solve(d, &w);
    return w;
  };
  EXPECT_NEAR(solve(SolverMode::Unconstrained, plus), 2.0, 1e-9);
  EXPECT_NEAR(solve(SolverMode::Bounded, plus), 1.0, 1e-15);
  EXPECT_NEAR(solve(SolverMode::NonNegative, plus), 2.0, 1e-9);
  EXPECT_NEAR(solve(SolverMode::Unconstrained, minus), -2.0, 1e-9);
  EXPECT_EQ(solve(SolverMode::Bounded, minus), 0.0);
  EXPECT_EQ(solve(SolverMode::NonNegative, minus), 0.0);
}

TEST(WeightSolver, UnderdeterminedSetsGiveAUniqueDeterministicAnswer) {
  // 4 markers = 12 equations against 40 shapes: the ridge picks one answer, the same whatever
  // the warm start, and the fit to the data is still as good as the data allows.
  Random random(5);
  const int markers = 30, shapes = 40;
  const Eigen::MatrixXd basis = randomMatrix(random, 3 * markers, shapes);
  const WeightSolver solver(basis, SolverMode::Bounded);
  const std::vector<int> set = {0, 7, 13, 21};
  Eigen::VectorXd truth(shapes);
  for (int s = 0; s < shapes; ++s) truth[s] = random.uniform() * 0.5;
  const Eigen::VectorXd d = basis * truth;
  SetWeightSolver a(solver, set), b(solver, set);
  Eigen::VectorXd wa(shapes), wb(shapes), other(shapes);
  a.solve(d.data(), wa.data());
  const Eigen::VectorXd elsewhere = basis * Eigen::VectorXd::Constant(shapes, 0.9);
  b.solve(elsewhere.data(), other.data());  // b starts from a different active set
  b.solve(d.data(), wb.data());
  // Multipliers are accepted as zero only within their rounding error, so both ends on the
  // same active set and the same arithmetic.
  EXPECT_LT((wa - wb).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_TRUE((wa.array() >= 0.0).all() && (wa.array() <= 1.0).all());
  double residual = 0;
  for (int m : set)
    residual += (basis.middleRows(3 * m, 3) * wa - d.segment<3>(3 * m)).squaredNorm();
  EXPECT_LT(std::sqrt(residual), 1e-3);  // 12 equations, 40 unknowns: fitted (to the ridge)
}

TEST(WeightSolver, TheRidgeDoesNotMoveAWellPosedAnswer) {
  Random random(9);
  const Eigen::MatrixXd basis = randomMatrix(random, 60, 10) * 10.0;
  Eigen::VectorXd truth = Eigen::VectorXd::Constant(10, 0.3);
  Eigen::VectorXd d = basis * truth + randomMatrix(random, 60, 1) * 0.2;  // noisy
  std::vector<int> all(20);
  for (int i = 0; i < 20; ++i) all[i] = i;
  const WeightSolver tiny(basis, SolverMode::Unconstrained, 1e-16);
  const WeightSolver normal(basis, SolverMode::Unconstrained);
  SetWeightSolver a(tiny, all), b(normal, all);
  Eigen::VectorXd wa(10), wb(10);
  a.solve(d.data(), wa.data());
  b.solve(d.data(), wb.data());
  EXPECT_LT((wa - wb).cwiseAbs().maxCoeff(), 1e-8);
  // And it matches plain least squares by QR.
  const Eigen::VectorXd lsq = basis.colPivHouseholderQr().solve(d);
  EXPECT_LT((wa - lsq).cwiseAbs().maxCoeff(), 1e-9);
}
