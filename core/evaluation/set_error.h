#pragma once
// The error of any face-marker set of one actor: the weights solved with the set against the
// complete set's weights, over chosen frames. What every selector and every score of a layout
// is measured by, so that all of them stand on one curve.
#include <Eigen/Core>
#include <vector>

#include "core/animation/weight_solver.h"
#include "core/capture/take.h"

namespace markerlab {

// Which frames of every take count: per take, one flag per frame.
using FrameSelection = std::vector<std::vector<char>>;

// Per take, the active sets its frames' bounded solves ended on (FrameActiveSets).
using TakeActiveSets = std::vector<FrameActiveSets>;

struct SetError {
  double squaredSum = 0.0;         // over frames and shapes of (w_set - w_complete)^2
  long count = 0;                  // finite entries summed
  Eigen::VectorXd shapeSquaredSum;  // the same, per shape
  Eigen::VectorXi shapeCount;
  int notConverged = 0;  // frames whose bounded solve hit the iteration cap

  double mse() const;                 // NaN without a single entry
  std::vector<double> shapeRmse() const;  // per shape, NaN where a shape has no entry
};

class SetErrorEvaluator {
 public:
  // Borrows everything: the solver of the actor's basis, per take the stabilised face-marker
  // displacements from the neutral (frames x 3 * face markers, NaN gaps), the frames that were
  // used, and the complete set's weights (frames x shapes, NaN where not solved).
  // `referenceIsCompleteSet` false: the reference is something else (the weights a simulated
  // capture was made from), and the complete set is solved and judged like any other.
  SetErrorEvaluator(const WeightSolver& solver, const std::vector<FrameMatrix>& displacementsMm,
                    const std::vector<std::vector<char>>& frameUsed,
                    const std::vector<Eigen::MatrixXd>& completeWeights,
                    bool referenceIsCompleteSet = true);

  int faceMarkerCount() const { return faceMarkers_; }
  int shapeCount() const;

  // Up to this many values (a take's solved frames x shapes) a set's weights of a take are
  // held whole, and their squared differences from the reference summed in the storage order
  // of the frames x shapes difference (shape by shape, frames in order), as they always were.
  // Beyond it they are summed as they are solved, block after block of kSolveBlockFrames
  // solved frames, within a block shape by shape and frames in order: every shape's sum keeps
  // its order and its bits (so the per-shape RMSE), the total's last bits differ. 2^24 values
  // are 128 MiB per evaluating thread, a take of about 357 000 frames at 47 shapes; the
  // largest take of the tests, the demo and the shared data has about 10^5 (2101 x 47).
  static constexpr long kExactSumMaxValues = 1L << 24;
  void setExactSumMaxValues(long values) { exactSumMaxValues_ = values; }  // for tests

  // `faceMarkers`: ascending indices into the face markers. `frames` (optional) narrows the
  // frames further. The complete set's error is 0 without a solve: its weights are the
  // reference's own solve, the same arithmetic bit for bit.
  SetError evaluate(const std::vector<int>& faceMarkers,
                    const FrameSelection* frames = nullptr) const;
  // The same error, every frame's bounded solve started from its active set in `startFrom`
  // (when given and not empty: those of a set close to this one) and its own recorded into
  // `endedOn` (when given; left empty for the complete set, whose error needs no solve).
  SetError evaluate(const std::vector<int>& faceMarkers, const FrameSelection* frames,
                    const TakeActiveSets* startFrom, TakeActiveSets* endedOn) const;

 private:
  const WeightSolver& solver_;
  const std::vector<FrameMatrix>& displacementsMm_;
  const std::vector<std::vector<char>>& frameUsed_;
  const std::vector<Eigen::MatrixXd>& completeWeights_;
  int faceMarkers_ = 0;
  bool referenceIsCompleteSet_ = true;
  long exactSumMaxValues_ = kExactSumMaxValues;
};

// Every `stride`-th used frame of every take (stride 1: all of them), counted per take from its
// first used frame.
FrameSelection everyNthFrame(const std::vector<std::vector<char>>& frameUsed, int stride);

// The stride that leaves about `targetFrames` frames of the actor (at least 1).
int strideForFrames(const std::vector<std::vector<char>>& frameUsed, int targetFrames);

}  // namespace markerlab
