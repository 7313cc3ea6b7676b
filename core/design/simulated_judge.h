#pragma once
// How a designed set of sites is judged: the weights solved from its markers in a simulated
// capture against the weights that made the capture, and the unconstrained solve's closed form.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/animation/weight_solver.h"
#include "core/evaluation/set_error.h"

namespace markerlab {

class SimulatedJudge {
 public:
  // `basisMm`: siteBasis of every site (3 rows per site x shapes); `weights`: frames x shapes,
  // the performance to simulate; the noise as simulateDisplacements makes it.
  SimulatedJudge(Eigen::MatrixXd basisMm, const Eigen::MatrixXd& weights, double noiseMm,
                 std::uint64_t seed, SolverMode mode);
  SimulatedJudge(const SimulatedJudge&) = delete;
  SimulatedJudge& operator=(const SimulatedJudge&) = delete;

  // The weight error of the markers at `sites` (ascending site indices) against the weights
  // that made the capture, over `frames` (nullptr: every frame).
  SetError judge(const std::vector<int>& sites, const FrameSelection* frames = nullptr) const;

  // The expected weight MSE of the unconstrained solve with `sites` under this noise, per
  // weight: sigma^2 trace(A^-1 G A^-1) / shapes, G = B_S^T B_S, A = G + ridge I (with the
  // solver's negligible ridge this is sigma^2 trace(G^-1) / shapes, the least-squares
  // estimator's variance; the scan basis is exact, so there is no bias).
  double closedFormMse(const std::vector<int>& sites) const;

  const WeightSolver& solver() const { return solver_; }
  const std::vector<std::vector<char>>& frameUsed() const { return frameUsed_; }
  int frames() const { return static_cast<int>(truth_.front().rows()); }
  int shapes() const { return solver_.shapeCount(); }
  int sites() const { return solver_.markerCount(); }
  double noiseMm() const { return noiseMm_; }

 private:
  WeightSolver solver_;
  double noiseMm_;
  std::vector<FrameMatrix> displacements_;  // one "take": the simulated capture
  std::vector<std::vector<char>> frameUsed_;
  std::vector<Eigen::MatrixXd> truth_;
  SetErrorEvaluator evaluator_;  // borrows the members above
};

}  // namespace markerlab
