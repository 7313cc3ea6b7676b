#pragma once
// The C3D 3D point data: frames of (x, y, z, residual word) per point, then the analog samples
// (skipped).
#include <Eigen/Core>
#include <cstddef>

#include "core/capture/take.h"
#include "io/c3d/bytes.h"

namespace markerlab::c3d {

// Fills frames first .. first + frames - 1 of take.positionsMm (already sized: every frame x
// 3 points) from `data`, which holds those frames, one every `frameBytes`; integer samples
// times `scale`, then everything times `unitFactor` (to mm).
// Invalid samples (negative residual word) and valid ones with non-finite coordinates become
// NaN. residualWords, when given (already sized frames x points), receives every raw word.
// Returns the number of samples marked valid whose coordinates are not finite.
long decodePoints(Processor processor, bool floatStorage, const unsigned char* data,
                  std::size_t frameBytes, Eigen::Index first, Eigen::Index frames, float scale,
                  double unitFactor, Take& take, Eigen::MatrixXf* residualWords);

}  // namespace markerlab::c3d
