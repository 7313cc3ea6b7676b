#include "core/animation/take_weights.h"

namespace markerlab {

Eigen::MatrixXd solveTakeWeights(const WeightSolver& solver, const FrameMatrix& displacementsMm,
                                 const std::vector<char>& frameValid,
                                 const std::vector<int>& faceMarkers, int* notConverged) {
  SetWeightSolver set(solver, faceMarkers);
  RowMajorMatrix weights;
  set.solveFrames(displacementsMm, frameValid, weights);
  if (notConverged) *notConverged += set.nonConverged();
  return weights;
}

}  // namespace markerlab
