#pragma once
// Proposes a marker layout from a take (markerlab-cli layout-from): which markers are head
// markers (named by the user), and which face markers mirror each other. Pairs come from the
// names (Brow_L/Brow_R, L_Brow/R_Brow, LeftBrow/RightBrow, LBrow/RBrow, BrowL/BrowR, any case)
// and are confirmed by geometry; where the names carry no side, geometry alone pairs them.
//
// Geometry: every marker is moved into the head's frame (rigid fit of the head markers onto
// the first frame that has them all) and averaged over the take; a mirror plane is fitted to
// that mean face; each marker is reflected through it. Its partner is the mutual nearest
// neighbour of its reflection; a marker whose reflection is nearest to itself is on the
// midline.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/capture/layout.h"
#include "core/capture/take.h"

namespace markerlab {

// The partner names a name has by its side token, e.g. "Brow_L" -> {"Brow_R"}, "leftEye" ->
// {"rightEye"}, "LBrow" -> {"RBrow"}. Empty when the name carries no side.
std::vector<std::string> mirrorNameCandidates(const std::string& name);

struct LayoutProposalOptions {
  std::vector<std::string> headMarkers;  // names in the take; empty: no stabilisation
  // Markers valid in fewer frames than this fraction are left out of the layout.
  double minValidFraction = 0.5;
};

struct ProposedMarker {
  std::string name;  // as in the take
  std::string note;  // for the unpaired and the left-out: why
};

struct LayoutProposal {
  Layout layout;                              // in take order; validated
  std::vector<ProposedMarker> leftOut;        // not in the layout, with the reason
  std::vector<ProposedMarker> unpaired;       // in the layout without mirror, not midline
  std::vector<std::string> midline;           // in the layout without mirror, on the plane
  int pairsFromNames = 0, pairsFromGeometry = 0;
  Eigen::Vector3d planeNormal = Eigen::Vector3d::UnitX();  // unit; in the take's axes
  double planeOffset = 0.0;                   // the plane is normal . p = offset (mm)
  double meanMirrorErrorMm = 0.0;             // over the pairs of the layout
  Eigen::Matrix3Xd meanPositions;             // per take marker (NaN for left-out markers)
};

// Throws InputError when a head marker is not in the take, fewer than 3 head markers are
// given (but some are), or fewer than 2 markers are valid often enough.
LayoutProposal proposeLayout(const Take& take, const LayoutProposalOptions& options);

}  // namespace markerlab
