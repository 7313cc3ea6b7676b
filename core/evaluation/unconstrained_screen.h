#pragma once
// The greedy search's cheap ranking of unit sets: a set's unconstrained weights (mode none)
// against the complete set's unconstrained weights, over chosen frames, built from pieces made
// once per unit: its Gram B_u^T B_u and, per frame, its right-hand side B_u^T d_u (a gap's
// rows left out). A set's system is the sum of its units', so a candidate costs one Cholesky
// factor and the triangular solves of its frames; a frame in which markers of the set are gaps
// corrects that solve by their rows (Woodbury: G - U^T U from G's factor) instead of
// factorising G - U^T U again, as the set solver does for every new pattern of gaps. Not the
// solver's arithmetic: these errors rank candidates and are never reported.
#include <Eigen/Core>
#include <vector>

#include "core/animation/weight_solver.h"
#include "core/capture/take.h"
#include "core/evaluation/set_error.h"

namespace markerlab {

class UnconstrainedScreen {
 public:
  // `solver`: the basis and its ridge (its mode is not used); per take the face-marker
  // displacements (frames x 3 * face markers, NaN gaps); the frames to judge on (used frames
  // only); the complete set's unconstrained weights (frames x shapes); per unit its face
  // markers.
  UnconstrainedScreen(const WeightSolver& solver, const std::vector<FrameMatrix>& displacementsMm,
                      const FrameSelection& frames,
                      const std::vector<Eigen::MatrixXd>& completeWeights,
                      const std::vector<std::vector<int>>& unitMarkers);

  // Squared differences summed over the frames and shapes (`count` of them): the MSE of the
  // unconstrained weights of the units' markers (ascending unit indices).
  SetError error(const std::vector<int>& units) const;

 private:
  const WeightSolver& solver_;
  std::vector<std::vector<int>> unitMarkers_;
  std::vector<Eigen::MatrixXd> unitGram_;      // per unit: sum of its markers' B_m^T B_m
  std::vector<Eigen::MatrixXd> unitRhs_;       // per unit: shapes x frames, B_u^T d_u
  Eigen::MatrixXd reference_;                  // shapes x frames
  std::vector<std::vector<int>> gapMarkers_;   // per frame: the face markers that are gaps
};

}  // namespace markerlab
