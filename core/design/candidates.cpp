#include "core/design/candidates.h"

#include <algorithm>
#include <numeric>
#include <string>

#include "core/design/surface.h"
#include "core/util/error.h"
#include "core/util/point_grid.h"

namespace markerlab {

namespace {

// No point of `taken` within `spacing` (strictly closer) of q.
bool clear(const PointGrid& grid, const std::vector<char>& taken, const Eigen::Vector3d& q,
           double spacing, const Eigen::Matrix3Xd& p) {
  for (int v : grid.within(q, spacing))
    if (taken[v] && (p.col(v) - q).norm() < spacing) return false;
  return true;
}

// Farthest-point order: the first is the site farthest from the sites' centroid, each next the
// one farthest from all before (ties: lower vertex), so that few sites span the head.
std::vector<int> spreadApart(const Eigen::Matrix3Xd& p, const std::vector<int>& sites, int count) {
  std::vector<int> out;
  if (sites.empty()) return out;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int v : sites) centroid += p.col(v);
  centroid /= static_cast<double>(sites.size());
  std::vector<double> distance(sites.size());
  for (std::size_t i = 0; i < sites.size(); ++i) distance[i] = (p.col(sites[i]) - centroid).norm();
  while (static_cast<int>(out.size()) < count) {
    const std::size_t best =
        static_cast<std::size_t>(std::max_element(distance.begin(), distance.end()) - distance.begin());
    if (distance[best] <= 0) break;
    out.push_back(sites[best]);
    for (std::size_t i = 0; i < sites.size(); ++i)
      distance[i] = std::min(distance[i], (p.col(sites[i]) - p.col(sites[best])).norm());
  }
  return out;
}

}  // namespace

CandidateSites designCandidates(const Scans& scans, const CandidateOptions& options,
                                const Eigen::Matrix3Xd& occupiedMm, bool needHeadSites) {
  const int n = scans.vertexCount();
  const Eigen::Matrix3Xd p = scans.neutral.transpose();
  CandidateSites out;
  const VertexMatrix normals = vertexNormals(scans.neutral, scans.triangles);
  out.motionMm = largestShapeMotion(scans);
  out.frame = faceFrame(scans, normals, out.motionMm, options.minMotionMm);
  const FaceFrame& f = out.frame;
  out.visibility = visibleFraction(
      scans.neutral, scans.triangles, normals,
      hemisphereDirections(f.forward, f.left, f.up, options.visibilityDirections),
      options.minFacingCosine, options.pixelMm, options.threads);
  const PointGrid grid(p);
  const std::vector<int> nearestToReflection =
      mirrorPartners(p, grid, f.plane, options.partnerToleranceMm);

  const std::vector<char> skin = largestComponent(n, scans.triangles);
  std::vector<char> edge(n, 0);
  for (const auto& loop : boundaryLoops(n, scans.triangles))
    for (int v : loop) edge[v] = 1;
  out.exclusion.assign(n, SiteExclusion::None);
  for (int v = 0; v < n; ++v) {
    SiteExclusion& e = out.exclusion[v];
    if (!skin[v]) e = SiteExclusion::OffSkin;
    else if (edge[v]) e = SiteExclusion::OpenEdge;
    else if (out.motionMm[v] <= options.minMotionMm) e = SiteExclusion::Rigid;
    else if (out.visibility[v] < options.minVisibleFraction) e = SiteExclusion::Hidden;
  }
  // Pairs must be mutual, and both members placeable.
  out.vertexPartner.assign(n, -1);
  for (int v = 0; v < n; ++v) {
    const int q = nearestToReflection[v];
    if (q >= 0 && nearestToReflection[q] == v) out.vertexPartner[v] = q;
  }
  for (int v = 0; v < n; ++v) {
    if (out.exclusion[v] != SiteExclusion::None) continue;
    const int q = out.vertexPartner[v];
    if (q < 0 || out.exclusion[q] == SiteExclusion::Rigid ||
        out.exclusion[q] == SiteExclusion::Hidden || out.exclusion[q] == SiteExclusion::OffSkin ||
        out.exclusion[q] == SiteExclusion::OpenEdge)
      out.exclusion[v] = SiteExclusion::Unpaired;
    else if (q != v && (p.col(v) - p.col(q)).norm() < options.minSpacingMm)
      out.exclusion[v] = SiteExclusion::NearMidline;
  }
  for (int v = 0; v < n; ++v)
    if (out.exclusion[v] == SiteExclusion::None) ++out.eligibleVertices;

  // The spacing: markers already placed first, then by decreasing motion.
  std::vector<char> taken(n, 0);
  std::vector<int> occupiedVertices;
  for (Eigen::Index k = 0; k < occupiedMm.cols(); ++k) {
    const NearestPoint q = grid.nearest(occupiedMm.col(k));
    if (q.index >= 0) occupiedVertices.push_back(q.index);
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return out.motionMm[a] > out.motionMm[b]; });
  const auto free = [&](const Eigen::Vector3d& q) {
    for (Eigen::Index k = 0; k < occupiedMm.cols(); ++k)
      if ((occupiedMm.col(k) - q).norm() < options.minSpacingMm) return false;
    return clear(grid, taken, q, options.minSpacingMm, p);
  };
  std::vector<int> accepted;
  for (int v : order) {
    if (out.exclusion[v] != SiteExclusion::None || taken[v]) continue;
    const int q = out.vertexPartner[v];
    if (!free(p.col(v)) || !free(p.col(q))) continue;
    taken[v] = taken[q] = 1;
    accepted.push_back(v);
    if (q != v) accepted.push_back(q);
  }
  std::sort(accepted.begin(), accepted.end());
  out.faceVertices = accepted;
  for (int v : accepted) {
    const int q = out.vertexPartner[v];
    out.facePartner.push_back(
        static_cast<int>(std::lower_bound(accepted.begin(), accepted.end(), q) - accepted.begin()));
  }

  // Head sites: rigid in every shape, on the skin away from open edges, seen from the front,
  // and above the middle of the moving face: below it is the neck, which the shapes leave
  // still but which turns independently of the skull in a capture.
  std::vector<int> rigid;
  for (int v = 0; v < n; ++v)
    if (skin[v] && !edge[v] && out.motionMm[v] < options.headMotionMaxMm &&
        out.visibility[v] >= options.minVisibleFraction && f.local(p.col(v)).y() > 0)
      rigid.push_back(v);
  out.headVertices = spreadApart(p, rigid, std::max(4, options.headMarkers));
  if (needHeadSites && out.headVertices.size() < 4)
    throw InputError(scans.neutralSource + ": only " + std::to_string(out.headVertices.size()) +
                     " vertices move less than " + std::to_string(options.headMotionMaxMm) +
                     " mm in every shape and are seen from the front: 4 head markers are needed");
  return out;
}

std::vector<std::vector<int>> siteUnits(const std::vector<int>& partner) {
  std::vector<std::vector<int>> units;
  for (int s = 0; s < static_cast<int>(partner.size()); ++s) {
    if (partner[s] < s) continue;  // the pair is listed at its first site
    if (partner[s] == s)
      units.push_back({s});
    else
      units.push_back({s, partner[s]});
  }
  return units;
}

}  // namespace markerlab
