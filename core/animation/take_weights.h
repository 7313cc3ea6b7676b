#pragma once
// The weights of every frame of one take with a chosen set of face markers.
#include <Eigen/Core>
#include <functional>
#include <vector>

#include "core/animation/weight_solver.h"
#include "core/capture/take.h"

namespace markerlab {

// The weights of the frames `frameUsed` marks in one take, solved with one set of face
// markers a block of `blockFrames` such frames at a time: the block's rows are copied out, so
// the solver sees only frames it solves, and `use` gets each block's weights (rows: the frames
// in `frames`, ascending). One SetWeightSolver runs through every block, its warm start going
// on from block to block, and with blockFrames a multiple of 256 its lanes of 16 frames hold
// the frames one SetWeightSolver::solveFrames call on the whole take gives them: the same
// weights, bit for bit, without a whole-take matrix (at 1M frames and 47 shapes, 0.35 GiB).
// `startFrom` and `endedOn` as in solveFrames (frames of the take x shapes; endedOn's rows of
// frames not solved 0).
void solveUsedFrames(const WeightSolver& solver, const FrameMatrix& displacementsMm,
                     const std::vector<char>& frameUsed, const std::vector<int>& faceMarkers,
                     Eigen::Index blockFrames,
                     const std::function<void(const std::vector<Eigen::Index>& frames,
                                              const RowMajorMatrix& weights)>& use,
                     int* notConverged = nullptr, const FrameActiveSets* startFrom = nullptr,
                     FrameActiveSets* endedOn = nullptr);

// The blocks solveTakeWeights and the evaluation solve: a multiple of 256, and small beside a
// take worth blocking (4096 frames of 66 markers: 6.5 MB of displacements).
inline constexpr Eigen::Index kSolveBlockFrames = 4096;

// The solver's weights for every frame of a stabilised face block (frames x 3 * face markers,
// displacements from the neutral, NaN gaps) with the given face markers; rows of frames not
// valid are NaN. Frames are solved in order, each warm-started from the one before, or from its
// row of `startFrom` (SetWeightSolver::solveFrames); `endedOn` receives their active sets.
// Filled block by block by solveUsedFrames: one frames x shapes matrix, the whole take's
// numbers.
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
