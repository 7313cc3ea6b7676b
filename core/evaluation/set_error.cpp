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

namespace {

// Summed in storage order (shape by shape, frames in order), as the sweep's evaluation always
// was, so that its MSE keeps every bit; entries that are not finite (frames not solved) skipped.
void addSquaredDifferences(const Eigen::MatrixXd& diff, SetError& e) {
  const Eigen::Index rows = diff.rows();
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
    std::vector<Eigen::Index> solved;  // the frames solved, in order
    for (std::size_t f = 0; f < used.size(); ++f)
      if (used[f]) solved.push_back(static_cast<Eigen::Index>(f));
    if (static_cast<Eigen::Index>(solved.size()) * 2 >= rows) {
      const Eigen::MatrixXd w = solveTakeWeights(solver_, displacementsMm_[t], used, faceMarkers,
                                                 &e.notConverged, start, ended);
      addSquaredDifferences(w - reference, e);
      continue;
    }
    // Few frames (a screen's or the random band's every n-th): only their rows are copied
    // and solved. The solver skips the frames not used, warm start and all, and their rows of
    // the difference are NaN and skipped, so the same frames are solved in the same order and
    // the same terms summed in the same order: the same bits as the whole take's matrices.
    const Eigen::Index n = static_cast<Eigen::Index>(solved.size());
    FrameMatrix d(n, displacementsMm_[t].cols());
    Eigen::MatrixXd r(n, reference.cols());
    FrameActiveSets startRows, endedRows;
    if (start) startRows.resize(n, start->cols());
    for (Eigen::Index i = 0; i < n; ++i) {
      d.row(i) = displacementsMm_[t].row(solved[i]);
      r.row(i) = reference.row(solved[i]);
      if (start) startRows.row(i) = start->row(solved[i]);
    }
    const Eigen::MatrixXd w =
        solveTakeWeights(solver_, d, std::vector<char>(n, 1), faceMarkers, &e.notConverged,
                         start ? &startRows : nullptr, ended ? &endedRows : nullptr);
    if (ended) {
      ended->setZero(rows, shapes);
      for (Eigen::Index i = 0; i < n; ++i) ended->row(solved[i]) = endedRows.row(i);
    }
    addSquaredDifferences(w - r, e);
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
