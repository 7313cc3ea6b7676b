#include "core/animation/take_weights.h"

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

}  // namespace markerlab
