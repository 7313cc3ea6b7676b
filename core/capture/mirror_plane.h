#pragma once
// The left/right mirror plane of a set of points (a mean face of markers, or a scan's
// vertices), found from the points themselves, never assumed to be x = 0: captures and scans
// come in their own axes (formats.md).
#include <Eigen/Core>
#include <optional>
#include <utility>
#include <vector>

#include "core/util/point_grid.h"

namespace markerlab {

struct MirrorPlane {
  Eigen::Vector3d n = Eigen::Vector3d::UnitX();  // unit normal
  double d = 0.0;                                // the plane is n . p = d (mm)
  Eigen::Vector3d reflect(const Eigen::Vector3d& p) const { return p - 2.0 * (n.dot(p) - d) * n; }
  double signedDistance(const Eigen::Vector3d& p) const { return n.dot(p) - d; }
  // The same plane with the normal's largest component positive: stable output.
  MirrorPlane oriented() const;
};

// The plane that best maps each pair onto each other: its normal is the dominant direction of
// the pair differences (sign as `hint`), its offset puts it through the pair midpoints and the
// midline points. nullopt without pairs.
std::optional<MirrorPlane> planeFromPairs(const Eigen::Matrix3Xd& p,
                                          const std::vector<std::pair<int, int>>& pairs,
                                          const std::vector<int>& midline,
                                          const Eigen::Vector3d& hint);

struct MirrorPairing {
  std::vector<int> partner;  // per point: mutual nearest neighbour of its reflection, else -1
  std::vector<char> onMidline;  // the reflection is nearest to the point itself
  double score = 0.0;           // mean distance of a reflection from its nearest point
};

// `grid` holds the same points as `p`.
MirrorPairing pairByMirror(const Eigen::Matrix3Xd& p, const PointGrid& grid,
                           const MirrorPlane& plane);

// Alternates pairing and fitting from `start` until the pairs stop changing (at most 50 times).
MirrorPlane refineMirrorPlane(const Eigen::Matrix3Xd& p, const PointGrid& grid, MirrorPlane start);

// The best (lowest pairing score) of the three principal axes of the points through their
// centroid, each refined; oriented(). At least 2 points.
MirrorPlane fitMirrorPlane(const Eigen::Matrix3Xd& p, const PointGrid& grid);

}  // namespace markerlab
