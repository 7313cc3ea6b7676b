#pragma once
// Landmarks a technician finds on a face (lip corners, lids, eye corners, brows, nose tip,
// chin...), located on the neutral scan from its geometry alone: the open edges of the mesh
// are the eye and mouth openings, the face frame says which is which. What the printable
// table names as each designed marker's nearest landmark.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/animation/scans.h"
#include "core/design/face_frame.h"

namespace markerlab {

struct Landmark {
  std::string name;  // "lip corner", "upper lid", ...
  std::string side;  // "L", "R" or "" on the midline
  Eigen::Vector3d positionMm;
};

// Empty when the mesh has no recognisable openings (two mirrored loops above the face centre
// for the eyes, one loop across the midline below it for the mouth); then only the nose tip,
// the most forward skin vertex near the midline, is given.
std::vector<Landmark> findLandmarks(const Scans& scans, const FaceFrame& frame,
                                    const std::vector<char>& skin);

struct LandmarkPlace {
  std::string text;  // e.g. "upper lid L, 6 mm above" or "lip corner R"
  double distanceMm = 0.0;
};

// The nearest landmark to p and where p lies from it (within 3 mm: at it).
LandmarkPlace nearestLandmark(const std::vector<Landmark>& landmarks, const FaceFrame& frame,
                              const Eigen::Vector3d& p);

}  // namespace markerlab
