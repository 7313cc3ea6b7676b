#include "core/capture/mirror_plane.h"

#include <Eigen/Eigenvalues>
#include <limits>

namespace markerlab {

MirrorPlane MirrorPlane::oriented() const {
  Eigen::Index major = 0;
  n.cwiseAbs().maxCoeff(&major);
  if (n(major) >= 0) return *this;
  MirrorPlane flipped;
  flipped.n = -n;
  flipped.d = -d;
  return flipped;
}

std::optional<MirrorPlane> planeFromPairs(const Eigen::Matrix3Xd& p,
                                          const std::vector<std::pair<int, int>>& pairs,
                                          const std::vector<int>& midline,
                                          const Eigen::Vector3d& hint) {
  if (pairs.empty()) return std::nullopt;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& [i, j] : pairs) {
    const Eigen::Vector3d v = p.col(i) - p.col(j);
    scatter += v * v.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  MirrorPlane plane;
  plane.n = eig.eigenvectors().col(2).normalized();
  if (plane.n.dot(hint) < 0) plane.n = -plane.n;
  double sum = 0;
  for (const auto& [i, j] : pairs) sum += plane.n.dot(0.5 * (p.col(i) + p.col(j)));
  for (int m : midline) sum += plane.n.dot(p.col(m));
  plane.d = sum / static_cast<double>(pairs.size() + midline.size());
  return plane;
}

MirrorPairing pairByMirror(const Eigen::Matrix3Xd& p, const PointGrid& grid,
                           const MirrorPlane& plane) {
  const int n = static_cast<int>(p.cols());
  MirrorPairing g;
  g.partner.assign(n, -1);
  g.onMidline.assign(n, 0);
  std::vector<int> nn(n);
  for (int i = 0; i < n; ++i) {
    const NearestPoint best = grid.nearest(plane.reflect(p.col(i)));
    nn[i] = best.index;
    g.score += best.distance / n;
  }
  for (int i = 0; i < n; ++i) {
    if (nn[i] == i)
      g.onMidline[i] = 1;
    else if (nn[nn[i]] == i)
      g.partner[i] = nn[i];
  }
  return g;
}

MirrorPlane refineMirrorPlane(const Eigen::Matrix3Xd& p, const PointGrid& grid, MirrorPlane plane) {
  std::vector<int> previous;
  for (int iteration = 0; iteration < 50; ++iteration) {
    const MirrorPairing g = pairByMirror(p, grid, plane);
    if (g.partner == previous) break;
    previous = g.partner;
    std::vector<std::pair<int, int>> pairs;
    std::vector<int> midline;
    for (int i = 0; i < static_cast<int>(p.cols()); ++i) {
      if (g.partner[i] > i) pairs.emplace_back(i, g.partner[i]);
      if (g.onMidline[i]) midline.push_back(i);
    }
    const auto next = planeFromPairs(p, pairs, midline, plane.n);
    if (!next) break;
    plane = *next;
  }
  return plane;
}

MirrorPlane fitMirrorPlane(const Eigen::Matrix3Xd& p, const PointGrid& grid) {
  const Eigen::Vector3d centroid = p.rowwise().mean();
  const Eigen::Matrix3Xd centred = p.colwise() - centroid;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(centred * centred.transpose());
  MirrorPlane plane;
  double bestScore = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 3; ++axis) {
    MirrorPlane start;
    start.n = eig.eigenvectors().col(axis).normalized();
    start.d = start.n.dot(centroid);
    const MirrorPlane candidate = refineMirrorPlane(p, grid, start);
    const double score = pairByMirror(p, grid, candidate).score;
    if (score < bestScore) {
      bestScore = score;
      plane = candidate;
    }
  }
  return plane.oriented();
}

}  // namespace markerlab
