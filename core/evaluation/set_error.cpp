#include "core/evaluation/set_error.h"

#include "core/animation/take_weights.h"

#include <cmath>
#include <limits>

namespace markerlab {

double SetError::mse() const {
  return count ? squaredSum / count : std::numeric_limits<double>::quiet_NaN();
}

std::vector<double> SetError::shapeRmse() const {
  std::vector<double> out(static_cast<std::size_t>(shapeSquaredSum.size()));
  for (Eigen::Index s = 0; s < shapeSquaredSum.size(); ++s)
    out[s] = shapeCount[s] ? std::sqrt(shapeSquaredSum[s] / shapeCount[s])
                           : std::numeric_limits<double>::quiet_NaN();
  return out;
}

namespace {

// One difference of a frame's weight for shape s from the reference's; entries that are not
// finite (frames not solved) skipped.
inline void addSquaredDifference(double d, Eigen::Index s, SetError& e) {
  if (!std::isfinite(d)) return;
  e.squaredSum += d * d;
  ++e.count;
  e.shapeSquaredSum[s] += d * d;
  ++e.shapeCount[s];
}

}  // namespace

SetErrorEvaluator::SetErrorEvaluator(const WeightSolver& solver,
                                     const std::vector<FrameMatrix>& displacementsMm,
                                     const std::vector<std::vector<char>>& frameUsed,
                                     const std::vector<Eigen::MatrixXd>& completeWeights,
                                     bool referenceIsCompleteSet)
    : solver_(solver),
      displacementsMm_(displacementsMm),
      frameUsed_(frameUsed),
      completeWeights_(completeWeights),
      referenceIsCompleteSet_(referenceIsCompleteSet) {
  if (!displacementsMm.empty()) faceMarkers_ = static_cast<int>(displacementsMm.front().cols() / 3);
}

int SetErrorEvaluator::shapeCount() const {
  return completeWeights_.empty() ? 0 : static_cast<int>(completeWeights_.front().cols());
}

SetError SetErrorEvaluator::evaluate(const std::vector<int>& faceMarkers,
                                     const FrameSelection* frames) const {
  return evaluate(faceMarkers, frames, nullptr, nullptr);
}

SetError SetErrorEvaluator::evaluate(const std::vector<int>& faceMarkers,
                                     const FrameSelection* frames, const TakeActiveSets* startFrom,
                                     TakeActiveSets* endedOn) const {
  SetError e;
  const int shapes = shapeCount();
  e.shapeSquaredSum = Eigen::VectorXd::Zero(shapes);
  e.shapeCount = Eigen::VectorXi::Zero(shapes);
  const bool complete =
      referenceIsCompleteSet_ && static_cast<int>(faceMarkers.size()) == faceMarkers_;
  if (startFrom && startFrom->size() != displacementsMm_.size()) startFrom = nullptr;
  if (endedOn) endedOn->assign(complete ? 0 : displacementsMm_.size(), FrameActiveSets());
  for (std::size_t t = 0; t < displacementsMm_.size(); ++t) {
    const Eigen::MatrixXd& reference = completeWeights_[t];
    const Eigen::Index rows = reference.rows();
    if (complete) {
      // Every finite entry of the reference differs from itself by exactly 0.
      for (Eigen::Index f = 0; f < rows; ++f) {
        if (frames && !(*frames)[t][f]) continue;
        for (int s = 0; s < shapes; ++s)
          if (std::isfinite(reference(f, s))) ++e.count, ++e.shapeCount[s];
      }
      continue;
    }
    std::vector<char> used = frameUsed_[t];
    if (frames)
      for (std::size_t f = 0; f < used.size(); ++f) used[f] = used[f] && (*frames)[t][f];
    const FrameActiveSets* start =
        startFrom && (*startFrom)[t].rows() == rows ? &(*startFrom)[t] : nullptr;
    FrameActiveSets* ended = endedOn ? &(*endedOn)[t] : nullptr;
    long solvedFrames = 0;
    for (char u : used) solvedFrames += u != 0;
    // Only the frames solved are copied and solved (solveUsedFrames): the solver skips frames
    // not used, warm start and all, so these are the weights of the whole take's solve with
    // the frames marked, which is what the error was first computed from.
    if (solvedFrames * shapes <= exactSumMaxValues_) {
      // Their differences summed in the storage order of the frames x shapes difference, as
      // the sweep's errors always were: the same terms in the same order, so the MSE keeps
      // every bit.
      Eigen::MatrixXd w(solvedFrames, shapes);
      std::vector<Eigen::Index> solved;
      solved.reserve(static_cast<std::size_t>(solvedFrames));
      solveUsedFrames(
          solver_, displacementsMm_[t], used, faceMarkers, kSolveBlockFrames,
          [&](const std::vector<Eigen::Index>& block, const RowMajorMatrix& weights) {
            for (std::size_t i = 0; i < block.size(); ++i)
              w.row(static_cast<Eigen::Index>(solved.size() + i)) =
                  weights.row(static_cast<Eigen::Index>(i));
            solved.insert(solved.end(), block.begin(), block.end());
          },
          &e.notConverged, start, ended);
      for (Eigen::Index s = 0; s < shapes; ++s)
        for (Eigen::Index i = 0; i < solvedFrames; ++i)
          addSquaredDifference(w(i, s) - reference(solved[static_cast<std::size_t>(i)], s), s, e);
      continue;
    }
    // A take too large to hold its weights per evaluating thread: each block's differences
    // summed as it is solved (kExactSumMaxValues).
    solveUsedFrames(
        solver_, displacementsMm_[t], used, faceMarkers, kSolveBlockFrames,
        [&](const std::vector<Eigen::Index>& block, const RowMajorMatrix& weights) {
          const Eigen::Index n = static_cast<Eigen::Index>(block.size());
          for (Eigen::Index s = 0; s < shapes; ++s)
            for (Eigen::Index i = 0; i < n; ++i)
              addSquaredDifference(weights(i, s) - reference(block[static_cast<std::size_t>(i)], s),
                                   s, e);
        },
        &e.notConverged, start, ended);
  }
  return e;
}

FrameSelection everyNthFrame(const std::vector<std::vector<char>>& frameUsed, int stride) {
  FrameSelection out(frameUsed.size());
  for (std::size_t t = 0; t < frameUsed.size(); ++t) {
    out[t].assign(frameUsed[t].size(), 0);
    int seen = 0;
    for (std::size_t f = 0; f < frameUsed[t].size(); ++f)
      if (frameUsed[t][f] && seen++ % stride == 0) out[t][f] = 1;
  }
  return out;
}

int strideForFrames(const std::vector<std::vector<char>>& frameUsed, int targetFrames) {
  long used = 0;
  for (const auto& take : frameUsed)
    for (char u : take) used += u != 0;
  if (targetFrames <= 0 || used <= targetFrames) return 1;
  return static_cast<int>((used + targetFrames - 1) / targetFrames);
}

}  // namespace markerlab
