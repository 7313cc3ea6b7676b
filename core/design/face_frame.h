#pragma once
// The neutral scan's own axes, found from the scan and its shapes (formats.md: nothing may
// depend on the file's axes): the mirror plane, the actor's left (its normal), forward (where
// the moving part of the face looks) and up.
#include <Eigen/Core>
#include <vector>

#include "core/animation/scans.h"
#include "core/capture/mirror_plane.h"

namespace markerlab {

// Per vertex, the largest distance any shape moves it from the neutral (mm).
std::vector<double> largestShapeMotion(const Scans& scans);

struct FaceFrame {
  MirrorPlane plane;            // left/right mirror plane of the neutral, fitted to its vertices
  Eigen::Vector3d forward, up, left;  // unit; left = up x forward (a right-handed frame)
  Eigen::Vector3d centre;       // the centroid of the moving vertices, on the plane
  // Coordinates of p in this frame: (left, up, forward) from `centre`.
  Eigen::Vector3d local(const Eigen::Vector3d& p) const;
};

// forward: the area-weighted mean normal of the vertices that move more than minMotionMm,
// within the mirror plane (the face looks where its moving skin faces). up: perpendicular to
// it in the plane, pointing away from the vertex that moves most (the chin when the jaw opens
// is below the eyes). left = up x forward, the actor's left in a right-handed frame.
// `normals`: vertexNormals of the neutral; `motion`: largestShapeMotion.
FaceFrame faceFrame(const Scans& scans, const VertexMatrix& normals,
                    const std::vector<double>& motion, double minMotionMm);

// Per vertex of `vertices` (3 x n), its mirror partner: the vertex nearest its reflection
// through `plane` when within `toleranceMm`, else -1. A vertex nearest to its own reflection
// is its own partner (the midline).
std::vector<int> mirrorPartners(const Eigen::Matrix3Xd& vertices, const PointGrid& grid,
                                const MirrorPlane& plane, double toleranceMm);

}  // namespace markerlab
