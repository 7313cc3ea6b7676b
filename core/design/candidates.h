#pragma once
// The sites a marker can be designed onto: vertices of the neutral scan where a marker sits on
// moving, visible skin, sampled with a minimum spacing and kept in mirror pairs; and rigid
// sites for head markers. docs/layout-design.md gives the rule and why.
#include <Eigen/Core>
#include <vector>

#include "core/animation/scans.h"
#include "core/design/face_frame.h"

namespace markerlab {

struct CandidateOptions {
  double minSpacingMm = 8.0;  // markers are 3-4 mm wide and must be told apart
  double minMotionMm = 0.3;   // a vertex no shape moves further is rigid: no face marker
  double headMotionMaxMm = 0.35;  // a head site moves less than this in every shape
  int headMarkers = 4;            // rigid head sites to propose (at least 4)
  double partnerToleranceMm = 1.0;  // a partner is the vertex nearest the reflection, this near
  // Visibility: seen from at least this fraction of directions spread over the front
  // hemisphere, where "seen" needs the skin to face the camera within 75 degrees.
  int visibilityDirections = 48;
  double minVisibleFraction = 0.25;
  double minFacingCosine = 0.26;  // cos 75 degrees
  double pixelMm = 0.5;
  int threads = 0;
};

// Why a vertex is not a face candidate (the first reason that applies, in this order).
enum class SiteExclusion {
  None,
  OffSkin,      // not on the largest connected piece (an eyeball, teeth)
  OpenEdge,     // on an open edge of the mesh (the rim of an eye or mouth opening, a cut)
  Rigid,        // no shape moves it more than minMotionMm
  Hidden,       // seen from too little of the front hemisphere (inner lips, folds, mouth bag)
  Unpaired,     // no mirror partner within the tolerance, or the partner is excluded
  NearMidline,  // its partner is another vertex closer than the spacing (the midline takes it)
};

struct CandidateSites {
  FaceFrame frame;
  std::vector<double> motionMm;       // per vertex: largestShapeMotion
  std::vector<double> visibility;     // per vertex: fraction of front directions that see it
  std::vector<int> vertexPartner;     // per vertex: its mirror partner vertex, or -1
  std::vector<SiteExclusion> exclusion;  // per vertex
  // The face candidates, sampled with the spacing: vertices, and per candidate the index (into
  // `faceVertices`) of its mirror partner, itself on the midline.
  std::vector<int> faceVertices;
  std::vector<int> facePartner;
  std::vector<int> headVertices;  // rigid sites, spread apart (farthest-point order)
  int eligibleVertices = 0;       // vertices with SiteExclusion::None before the spacing
};

// `occupiedMm`: positions (3 x n) of markers that are already placed (a layout being
// extended): no candidate within the spacing of them. Candidates are taken in order of
// decreasing motion (ties: lower vertex), a pair both or neither, while every candidate stays
// at least minSpacingMm from every other. Throws InputError when fewer than 4 rigid head sites
// are found and `needHeadSites`.
CandidateSites designCandidates(const Scans& scans, const CandidateOptions& options,
                                const Eigen::Matrix3Xd& occupiedMm, bool needHeadSites);

// The pairs and midline sites of `partner` (index of each site's partner, itself on the
// midline) as selection units, each ascending, ordered by their first site.
std::vector<std::vector<int>> siteUnits(const std::vector<int>& partner);

}  // namespace markerlab
