#include "core/animation/basis.h"

#include <algorithm>
#include <cmath>

#include "core/util/error.h"
#include "core/capture/marker_data.h"

namespace markerlab {

namespace {

// Mean of the valid samples per coordinate over frames [first, last]; NaN where none.
Eigen::VectorXd meanOverFrames(const FrameMatrix& face, int first, int last) {
  const int markers = static_cast<int>(face.cols() / 3);
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(face.cols());
  Eigen::VectorXi count = Eigen::VectorXi::Zero(markers);
  for (int f = first; f <= last; ++f)
    for (int m = 0; m < markers; ++m)
      if (sampleValid(face, f, m)) {
        sum.segment<3>(3 * m) += face.block<1, 3>(f, 3 * m).transpose();
        ++count[m];
      }
  for (int m = 0; m < markers; ++m)
    sum.segment<3>(3 * m) = count[m] ? Eigen::Vector3d(sum.segment<3>(3 * m) / count[m])
                                     : Eigen::Vector3d::Constant(std::nan(""));
  return sum;
}

// The frame is compared through the mean of its +-2 neighbours: stabilisation and marker
// noise (about 0.5 mm RMS per marker on the virtual actors) would otherwise end a hold at
// the first noisy frame, long before the expression starts to change.
constexpr int kSmoothing = 2;

bool withinTolerance(const FrameMatrix& face, int frame, const Eigen::VectorXd& reference,
                     double toleranceMm) {
  const int frames = static_cast<int>(face.rows());
  const Eigen::VectorXd smoothed = meanOverFrames(face, std::max(0, frame - kSmoothing),
                                                  std::min(frames - 1, frame + kSmoothing));
  const int markers = static_cast<int>(face.cols() / 3);
  int compared = 0;
  for (int m = 0; m < markers; ++m) {
    if (!std::isfinite(smoothed[3 * m]) || !std::isfinite(reference[3 * m])) continue;
    const double d = (smoothed.segment<3>(3 * m) - reference.segment<3>(3 * m)).norm();
    if (d > toleranceMm) return false;
    ++compared;
  }
  return compared > 0;  // a frame with nothing to compare is no evidence of a hold
}

}  // namespace

BasisHold findHold(const FrameMatrix& face, double rateHz, int frame, const BasisWindow& window) {
  const int frames = static_cast<int>(face.rows());
  if (window.fixed)
    return {std::max(0, frame - window.fixedHalfWidth),
            std::min(frames - 1, frame + window.fixedHalfWidth)};
  const int cap = std::max(0, static_cast<int>(std::floor(window.holdMaxSeconds * rateHz)));
  const Eigen::VectorXd reference = meanOverFrames(face, std::max(0, frame - kSmoothing),
                                                   std::min(frames - 1, frame + kSmoothing));
  if (!reference.array().isFinite().any())
    throw InputError("no face marker is valid within 2 frames of basis frame " +
                     std::to_string(frame) + " (frames without 3 head markers are gaps too)");
  BasisHold hold{frame, frame};
  while (hold.first > 0 && frame - (hold.first - 1) <= cap &&
         withinTolerance(face, hold.first - 1, reference, window.holdToleranceMm))
    --hold.first;
  while (hold.last + 1 < frames && (hold.last + 1) - frame <= cap &&
         withinTolerance(face, hold.last + 1, reference, window.holdToleranceMm))
    ++hold.last;
  return hold;
}

MocapBasis buildBasis(const FrameMatrix& face, double rateHz, int neutralFrame,
                      const std::vector<std::pair<std::string, int>>& shapeFrames,
                      const BasisWindow& window, const std::vector<std::string>& faceMarkerNames) {
  auto averageHold = [&](const std::string& what, int frame, BasisHold& hold) {
    hold = findHold(face, rateHz, frame, window);
    Eigen::VectorXd mean = meanOverFrames(face, hold.first, hold.last);
    for (int m = 0; m < static_cast<int>(faceMarkerNames.size()); ++m)
      if (!std::isfinite(mean[3 * m]))
        throw InputError("basis " + what + " at frame " + std::to_string(frame) +
                         ": face marker '" + faceMarkerNames[m] +
                         "' has no valid sample in frames " + std::to_string(hold.first) + ".." +
                         std::to_string(hold.last));
    return mean;
  };
  MocapBasis basis;
  basis.neutralMm = averageHold("neutral", neutralFrame, basis.neutralHold);
  basis.shapesMm.resize(face.cols(), static_cast<int>(shapeFrames.size()));
  basis.shapeHolds.resize(shapeFrames.size());
  for (std::size_t s = 0; s < shapeFrames.size(); ++s) {
    const auto& [name, frame] = shapeFrames[s];
    basis.shapeNames.push_back(name);
    basis.shapesMm.col(static_cast<int>(s)) =
        averageHold("shape '" + name + "'", frame, basis.shapeHolds[s]) - basis.neutralMm;
  }
  return basis;
}

}  // namespace markerlab
