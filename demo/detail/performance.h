#pragma once
// What the actor's face does: the calibration take's schedule (neutral, then every shape in
// turn) and the performance's talking and expressions, as true weights per frame.
#include <Eigen/Core>

#include "core/animation/scans.h"
#include "core/util/random.h"

namespace markerlab::demo {

// The calibration take: the actor holds the neutral face for a second, then each shape in
// turn, as in the virtual actors of the shared data.
inline constexpr int kNeutralFrames = 100;
inline constexpr int kRampFrames = 30;
inline constexpr int kHoldFrames = 60;
inline constexpr int kFramesPerShape = 2 * kRampFrames + kHoldFrames;
inline constexpr int kNeutralBasisFrame = kNeutralFrames / 2;

// The first frame of a shape's section of the calibration take, and its basis frame (the
// middle of the hold at weight 1).
int shapeSectionStart(int shape);
int shapeBasisFrame(int shape);

// One row per frame of the calibration take, one column per shape.
Eigen::MatrixXd calibrationWeights(int shapeCount);

// One row per frame of a performance of `frames` frames, one column per shape of `scans`;
// every weight in [0, 1].
Eigen::MatrixXd performanceWeights(const Scans& scans, int frames, Random& rng);

}  // namespace markerlab::demo
