#pragma once
// The capture a layout would give before anyone is captured: marker motion at scan vertices
// made from blendshape weights, neutral[v] + sum_i w_i (shape_i[v] - neutral[v]), plus Gaussian
// noise. Rigid head motion is not simulated: the head markers remove it.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/animation/scans.h"
#include "core/capture/take.h"

namespace markerlab {

// The sites' displacements under each shape at full strength: 3 rows per site (x, y, z, in
// the scan's axes, mm) x shapes.
Eigen::MatrixXd siteBasis(const Scans& scans, const std::vector<int>& vertices);

// The built-in performance when none is given (frames x shapes): every shape alone at full
// strength, one frame each, then `combinations` frames of random sparse mixes, each 2 to 6
// shapes at weights uniform in (0, 1], the others 0. From (seed, frame) streams.
Eigen::MatrixXd builtinWeightMix(int shapes, int combinations, std::uint64_t seed);

// Per frame, the displacements B w(t) plus noise N(0, noiseMm^2) on every coordinate (frames x
// 3 per site). Frame t's noise comes from its own stream (seed, t), so it does not depend on
// threads or on the other frames.
FrameMatrix simulateDisplacements(const Eigen::MatrixXd& basisMm, const Eigen::MatrixXd& weights,
                                  double noiseMm, std::uint64_t seed);

}  // namespace markerlab
