#include "core/animation/take_weights.h"

#include <numeric>

namespace markerlab {

Eigen::MatrixXd solveTakeWeights(const WeightSolver& solver, const FrameMatrix& displacementsMm,
                                 const std::vector<char>& frameValid,
                                 const std::vector<int>& faceMarkers, int* notConverged,
                                 const FrameActiveSets* startFrom, FrameActiveSets* endedOn) {
  SetWeightSolver set(solver, faceMarkers);
  RowMajorMatrix weights;
  if (startFrom || endedOn)
    set.solveFrames(displacementsMm, frameValid, weights, startFrom, endedOn);
  else
    set.solveFrames(displacementsMm, frameValid, weights);
  if (notConverged) *notConverged += set.nonConverged();
  return weights;
}

std::vector<Eigen::MatrixXd> completeSetWeights(const WeightSolver& solver,
                                                const std::vector<FrameMatrix>& displacementsMm,
                                                const std::vector<std::vector<char>>& frameUsed) {
  std::vector<Eigen::MatrixXd> out;
  if (displacementsMm.empty()) return out;
  std::vector<int> all(displacementsMm.front().cols() / 3);
  std::iota(all.begin(), all.end(), 0);
  for (std::size_t t = 0; t < displacementsMm.size(); ++t)
    out.push_back(solveTakeWeights(solver, displacementsMm[t], frameUsed[t], all));
  return out;
}

}  // namespace markerlab
