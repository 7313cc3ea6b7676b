#include "core/evaluation/set_error.h"

#include <cmath>
#include <limits>

#include "core/animation/take_weights.h"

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
                                     const FrameSelection* frames,
                                     const TakeActiveSets* startFrom,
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
    const Eigen::MatrixXd w =
        solveTakeWeights(solver_, displacementsMm_[t], used, faceMarkers, &e.notConverged,
                         startFrom ? &(*startFrom)[t] : nullptr, endedOn ? &(*endedOn)[t] : nullptr);
    const Eigen::MatrixXd diff = w - reference;
    // Summed in storage order, as the sweep's evaluation always was, so that its MSE keeps
    // every bit.
    for (Eigen::Index i = 0; i < diff.size(); ++i) {
      const double d = diff.data()[i];
      if (!std::isfinite(d)) continue;
      e.squaredSum += d * d;
      ++e.count;
      const Eigen::Index s = i / rows;
      e.shapeSquaredSum[s] += d * d;
      ++e.shapeCount[s];
    }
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
