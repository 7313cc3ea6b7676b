#include "demo/detail/head_motion.h"

#include <numbers>

#include "demo/detail/demo_math.h"

namespace markerlab::demo {

// The keys are joined by a Catmull-Rom spline.
// Keys stay within 0.8 of the amplitude, so that the spline's overshoot stays within it.
std::vector<HeadPose> headMotion(Random& rng, int frames, int keyFrames,
                                 const Eigen::Vector3d& maxTurnDeg,
                                 const Eigen::Vector3d& maxShiftMm,
                                 const Eigen::Vector3d& placementMm) {
  using Vector6d = Eigen::Matrix<double, 6, 1>;
  std::vector<Vector6d> keys(frames / keyFrames + 4);
  for (auto& k : keys) {
    for (int a = 0; a < 3; ++a) k[a] = (1.6 * rng.uniform() - 0.8) * maxTurnDeg[a];
    for (int a = 0; a < 3; ++a) k[3 + a] = (1.6 * rng.uniform() - 0.8) * maxShiftMm[a];
  }
  std::vector<HeadPose> poses(frames);
  for (int fr = 0; fr < frames; ++fr) {
    const int seg = fr / keyFrames;
    const double u = static_cast<double>(fr % keyFrames) / keyFrames;
    const Vector6d &p0 = keys[seg], &p1 = keys[seg + 1], &p2 = keys[seg + 2], &p3 = keys[seg + 3];
    const Vector6d q =
        0.5 * (2.0 * p1 + (p2 - p0) * u + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * u * u +
               (3.0 * p1 - p0 - 3.0 * p2 + p3) * u * u * u);
    poses[fr].rotation = rotationFromVector(q.head<3>() * (std::numbers::pi / 180.0));
    poses[fr].translationMm = placementMm + q.tail<3>();
  }
  return poses;
}

}  // namespace markerlab::demo
