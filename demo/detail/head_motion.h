#pragma once
// The rigid motion of the actor's head during a take.
#include <Eigen/Core>
#include <vector>

#include "core/util/random.h"
#include "demo/demo_study.h"

namespace markerlab::demo {

// Smooth random head motion of `frames` frames around placementMm: turns within maxTurnDeg
// and shifts within maxShiftMm per axis, a new random key every keyFrames.
std::vector<HeadPose> headMotion(Random& rng, int frames, int keyFrames,
                                 const Eigen::Vector3d& maxTurnDeg,
                                 const Eigen::Vector3d& maxShiftMm,
                                 const Eigen::Vector3d& placementMm);

}  // namespace markerlab::demo
