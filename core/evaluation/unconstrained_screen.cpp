#include "core/evaluation/unconstrained_screen.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>

namespace markerlab {

UnconstrainedScreen::UnconstrainedScreen(const WeightSolver& solver,
                                         const std::vector<FrameMatrix>& displacementsMm,
                                         const FrameSelection& frames,
                                         const std::vector<Eigen::MatrixXd>& completeWeights,
                                         const std::vector<std::vector<int>>& unitMarkers)
    : solver_(solver), unitMarkers_(unitMarkers) {
  const int n = solver.shapeCount();
  const int faceMarkers = solver.markerCount();
  std::vector<std::pair<std::size_t, Eigen::Index>> chosen;  // (take, frame)
  for (std::size_t t = 0; t < frames.size() && t < displacementsMm.size(); ++t)
    for (std::size_t f = 0; f < frames[t].size(); ++f)
      if (frames[t][f]) chosen.emplace_back(t, static_cast<Eigen::Index>(f));
  const Eigen::Index count = static_cast<Eigen::Index>(chosen.size());
  reference_.resize(n, count);
  gapMarkers_.resize(chosen.size());
  for (Eigen::Index i = 0; i < count; ++i) {
    const auto [t, f] = chosen[static_cast<std::size_t>(i)];
    reference_.col(i) = completeWeights[t].row(f).transpose();
    for (int m = 0; m < faceMarkers; ++m)
      if (!displacementsMm[t].block<1, 3>(f, 3 * m).allFinite())
        gapMarkers_[static_cast<std::size_t>(i)].push_back(m);
  }
  const Eigen::MatrixXd& basis = solver.basis();
  for (const std::vector<int>& markers : unitMarkers_) {
    Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(n, n);
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, count);
    for (int m : markers) {
      gram += solver.markerGram(m);
      for (Eigen::Index i = 0; i < count; ++i) {
        const auto [t, f] = chosen[static_cast<std::size_t>(i)];
        const auto d = displacementsMm[t].block<1, 3>(f, 3 * m);
        if (d.allFinite())
          rhs.col(i).noalias() += basis.middleRows(3 * m, 3).transpose() * d.transpose();
      }
    }
    unitGram_.push_back(std::move(gram));
    unitRhs_.push_back(std::move(rhs));
  }
}

SetError UnconstrainedScreen::error(const std::vector<int>& units) const {
  const int n = solver_.shapeCount();
  const Eigen::Index frames = reference_.cols();
  std::vector<char> inSet(static_cast<std::size_t>(solver_.markerCount()), 0);
  Eigen::MatrixXd gram = Eigen::MatrixXd::Identity(n, n) * solver_.ridge();
  Eigen::MatrixXd weights = Eigen::MatrixXd::Zero(n, frames);  // first the right-hand sides
  for (int u : units) {
    gram += unitGram_[u];
    weights += unitRhs_[u];
    for (int m : unitMarkers_[u]) inSet[m] = 1;
  }
  const Eigen::LLT<Eigen::MatrixXd> factor(gram);
  factor.solveInPlace(weights);  // every frame's as if it had no gap
  // G^-1 B_m^T of each gap marker of the set, made when a frame first needs it.
  std::vector<Eigen::MatrixXd> gapSolve(inSet.size());
  const Eigen::MatrixXd& basis = solver_.basis();
  SetError e;
  for (Eigen::Index i = 0; i < frames; ++i) {
    std::vector<int> gaps;
    for (int m : gapMarkers_[static_cast<std::size_t>(i)])
      if (inSet[m]) gaps.push_back(m);
    if (!gaps.empty()) {
      // (G - U^T U)^-1 c = y + Z (I - U Z)^-1 U y, with y = G^-1 c, Z = G^-1 U^T and U the
      // gap markers' rows of B.
      const Eigen::Index k = 3 * static_cast<Eigen::Index>(gaps.size());
      Eigen::MatrixXd z(n, k), u(k, n);
      for (std::size_t g = 0; g < gaps.size(); ++g) {
        const int m = gaps[g];
        if (gapSolve[m].size() == 0)
          gapSolve[m] = factor.solve(basis.middleRows(3 * m, 3).transpose());
        z.middleCols(3 * static_cast<Eigen::Index>(g), 3) = gapSolve[m];
        u.middleRows(3 * static_cast<Eigen::Index>(g), 3) = basis.middleRows(3 * m, 3);
      }
      const Eigen::MatrixXd small = Eigen::MatrixXd::Identity(k, k) - u * z;
      const Eigen::VectorXd uy = u * weights.col(i);
      weights.col(i) += z * small.partialPivLu().solve(uy);
    }
    for (int s = 0; s < n; ++s) {
      const double reference = reference_(s, i);
      if (!std::isfinite(reference)) continue;
      const double d = weights(s, i) - reference;
      e.squaredSum += d * d;
      ++e.count;
    }
  }
  return e;
}

}  // namespace markerlab
