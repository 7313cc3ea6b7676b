#pragma once
// Removal of rigid head motion (Curio et al. 2006, step one of facial motion analysis): every
// frame is moved so that its head markers land on the same markers of a reference frame.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "core/capture/take.h"

namespace markerlab {

struct RigidTransform {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return rotation * p + translation; }
};

// The rotation and translation (no scale) that map `from` onto `to` in the least-squares sense
// (Kabsch 1976 / Umeyama 1991 without scaling; a reflection is never returned). Columns are
// corresponding points; at least 3 are needed.
RigidTransform fitRigid(const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to);

// True when the points lie on a line (or coincide) to within about 1 % of their extent: no
// rotation can be fitted to them.
bool collinear(const Eigen::Matrix3Xd& points);

struct StabilisedTake {
  FrameMatrix positionsMm;         // every (output) marker, in the reference frame
  std::vector<char> frameValid;    // 0 where the frame could not be stabilised (all NaN)
  int framesSkipped = 0;           // fewer than 3 valid head markers, or all of them on a line
  double headResidualRmsMm = 0.0;  // RMS distance of aligned head markers from the reference
  double headResidualMaxMm = 0.0;
};

// `positions` in any marker order; `headMarkers` are marker indices into it; `reference`
// holds the reference position of each head marker (3 x headMarkers.size(), NaN allowed for a
// marker the reference lacks). Frames are fitted on the head markers valid both in the frame
// and in the reference.
StabilisedTake stabilise(const FrameMatrix& positions, const std::vector<int>& headMarkers,
                         const Eigen::Matrix3Xd& reference);

// The same fit, with only `outputMarkers` (indices into `positions`) kept: column block i of
// positionsMm is marker outputMarkers[i], so the caller does not copy every marker of a take
// to keep a few. The frames are fitted on up to `threads` threads (<= 0: all hardware
// threads); the result is the same bit for bit whatever the thread count.
StabilisedTake stabilise(const FrameMatrix& positions, const std::vector<int>& headMarkers,
                         const Eigen::Matrix3Xd& reference, const std::vector<int>& outputMarkers,
                         int threads);

// The same fit written over the take's own samples: `positions` is taken over and comes back
// empty, and the stabilised markers are in its buffer, shortened in place, so that a take
// handed over to the analysis never coexists with its stabilised copy (1.5 GiB each at 1M
// frames). The same numbers, bit for bit, as stabilise() of the same arguments.
StabilisedTake stabiliseInPlace(FrameMatrix& positions, const std::vector<int>& headMarkers,
                                const Eigen::Matrix3Xd& reference,
                                const std::vector<int>& outputMarkers, int threads);

// The positions of `markers` in `frame`, as columns (NaN kept).
Eigen::Matrix3Xd markerColumns(const FrameMatrix& positions, int frame,
                               const std::vector<int>& markers);

}  // namespace markerlab
