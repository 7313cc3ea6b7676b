#include "core/design/simulated_judge.h"

#include <Eigen/Cholesky>

#include "core/design/simulated_capture.h"

namespace markerlab {

SimulatedJudge::SimulatedJudge(Eigen::MatrixXd basisMm, const Eigen::MatrixXd& weights,
                               double noiseMm, std::uint64_t seed, SolverMode mode)
    : solver_(basisMm, mode),
      noiseMm_(noiseMm),
      displacements_{simulateDisplacements(basisMm, weights, noiseMm, seed)},
      frameUsed_{std::vector<char>(static_cast<std::size_t>(weights.rows()), 1)},
      truth_{weights},
      evaluator_(solver_, displacements_, frameUsed_, truth_, false) {}

SetError SimulatedJudge::judge(const std::vector<int>& sites, const FrameSelection* frames) const {
  return evaluator_.evaluate(sites, frames);
}

double SimulatedJudge::closedFormMse(const std::vector<int>& sites) const {
  const int n = shapes();
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(n, n);
  for (int s : sites) gram += solver_.markerGram(s);
  Eigen::MatrixXd a = gram;
  a.diagonal().array() += solver_.ridge();
  const Eigen::LLT<Eigen::MatrixXd> llt(a);
  const Eigen::MatrixXd aInvG = llt.solve(gram);             // A^-1 G
  const Eigen::MatrixXd cov = llt.solve(aInvG.transpose());  // A^-1 G A^-1 (A symmetric)
  return noiseMm_ * noiseMm_ * cov.trace() / n;
}

}  // namespace markerlab
