#pragma once
// The weights of every frame of one take with a chosen set of face markers.
#include <Eigen/Core>
#include <vector>

#include "core/animation/weight_solver.h"
#include "core/capture/take.h"

namespace markerlab {

// The solver's weights for every frame of a stabilised face block (frames x 3 * face markers,
// displacements from the neutral, NaN gaps) with the given face markers; rows of frames not
// valid are NaN. Frames are solved in order, each warm-started from the one before, or from its
// row of `startFrom` (SetWeightSolver::solveFrames); `endedOn` receives their active sets.
Eigen::MatrixXd solveTakeWeights(const WeightSolver& solver, const FrameMatrix& displacementsMm,
                                 const std::vector<char>& frameValid,
                                 const std::vector<int>& faceMarkers, int* notConverged = nullptr,
                                 const FrameActiveSets* startFrom = nullptr,
                                 FrameActiveSets* endedOn = nullptr);

// Every take's weights with all its face markers: the complete set's, which the other sets are
// measured against (per take as solveTakeWeights gives them).
std::vector<Eigen::MatrixXd> completeSetWeights(const WeightSolver& solver,
                                                const std::vector<FrameMatrix>& displacementsMm,
                                                const std::vector<std::vector<char>>& frameUsed);

}  // namespace markerlab
