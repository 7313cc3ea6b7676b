#pragma once
// The mocap blendshape basis (Curio et al. 2006): for each expression the actor holds in the
// basis take, the stabilised displacement of the face markers from the neutral face.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/capture/take.h"

namespace markerlab {

// How the frames around a given basis frame are averaged.
struct BasisWindow {
  // Hold (default): the run of frames about the given one over which every valid face marker
  // stays within holdToleranceMm of its position at the given frame, capped at
  // +-holdMaxSeconds. Both sides of the comparison are means over +-2 frames, so that one
  // noisy sample neither is the reference nor ends the hold.
  // Fixed: exactly +-fixedHalfWidth frames (gaps ignored).
  bool fixed = false;
  int fixedHalfWidth = 2;
  double holdToleranceMm = 1.0;
  double holdMaxSeconds = 0.5;
};

struct BasisHold {
  int first = 0;  // frame range averaged, inclusive
  int last = 0;
};

struct MocapBasis {
  std::vector<std::string> shapeNames;
  Eigen::VectorXd neutralMm;  // 3 per face marker
  Eigen::MatrixXd shapesMm;   // 3 per face marker x shapes: displacement from neutral
  BasisHold neutralHold;
  std::vector<BasisHold> shapeHolds;
};

// `face` holds the stabilised face markers only (frames x 3 * faceMarkers), NaN for gaps.
// Throws InputError when a face marker has no valid sample in a hold (naming shape and
// marker through faceMarkerNames).
MocapBasis buildBasis(const FrameMatrix& face, double rateHz, int neutralFrame,
                      const std::vector<std::pair<std::string, int>>& shapeFrames,
                      const BasisWindow& window, const std::vector<std::string>& faceMarkerNames);

// The hold around `frame` as defined above (exposed for tests and the GUI).
BasisHold findHold(const FrameMatrix& face, double rateHz, int frame, const BasisWindow& window);

}  // namespace markerlab
