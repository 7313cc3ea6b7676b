#include "tests/reference/kmeans_reference.h"

#include <limits>
#include <stdexcept>

namespace markerlab::reference {

namespace {

// The squared distance as the fast path is specified to compute it (core/selection/kmeans.h):
// |x|^2 + |c|^2 - 2 x.c, the dot product summed over the dimensions in order, so that exact
// ties in real arithmetic are ties here too.
double squaredDistance(const PointMatrix& points, int i, double pointNorm,
                       const Eigen::MatrixXd& centroids, int c, double centroidNorm) {
  double dot = 0.0;
  for (Eigen::Index p = 0; p < points.cols(); ++p) dot += points(i, p) * centroids(c, p);
  return (pointNorm + centroidNorm) - 2.0 * dot;
}

// Each cluster's mean, its members summed in point order; a cluster without members is 0.
Eigen::MatrixXd meansOfAssignment(const PointMatrix& points, const std::vector<int>& assignment,
                                  int k) {
  Eigen::MatrixXd means = Eigen::MatrixXd::Zero(k, points.cols());
  std::vector<int> members(k, 0);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    for (Eigen::Index p = 0; p < points.cols(); ++p) means(assignment[i], p) += points(i, p);
    ++members[assignment[i]];
  }
  for (int c = 0; c < k; ++c)
    if (members[c] > 0)
      for (Eigen::Index p = 0; p < points.cols(); ++p) means(c, p) /= members[c];
  return means;
}

}  // namespace

KMeansResult lloyd(const PointMatrix& points, const std::vector<int>& initialRows,
                   int maxIterations, bool* reseeded) {
  const int n = static_cast<int>(points.rows());
  const int k = static_cast<int>(initialRows.size());
  if (k < 1 || k > n) throw std::invalid_argument("reference k-means: k out of range");
  if (reseeded) *reseeded = false;
  KMeansResult r;
  r.centroids.resize(k, points.cols());
  for (int c = 0; c < k; ++c) r.centroids.row(c) = points.row(initialRows[c]);
  r.assignment.assign(n, -1);
  const Eigen::VectorXd pointNorms = points.rowwise().squaredNorm();
  std::vector<double> distanceToOwn(n);
  for (r.iterations = 1; r.iterations <= maxIterations; ++r.iterations) {
    const Eigen::VectorXd centroidNorms = r.centroids.rowwise().squaredNorm();
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      int nearest = 0;
      double nearestDistance = std::numeric_limits<double>::infinity();
      for (int c = 0; c < k; ++c) {
        const double d =
            squaredDistance(points, i, pointNorms[i], r.centroids, c, centroidNorms[c]);
        if (d < nearestDistance) nearest = c, nearestDistance = d;  // strictly: ties stay lower
      }
      distanceToOwn[i] = nearestDistance;
      changed |= r.assignment[i] != nearest;
      r.assignment[i] = nearest;
    }
    if (!changed) {
      r.converged = true;
      break;
    }
    r.centroids = meansOfAssignment(points, r.assignment, k);
    std::vector<int> members(k, 0);
    for (int c : r.assignment) ++members[c];
    for (int empty = 0; empty < k; ++empty) {
      if (members[empty] > 0) continue;
      int farthest = -1;  // from the distances of this iteration's assignment step
      for (int i = 0; i < n; ++i)
        if (members[r.assignment[i]] > 1 &&
            (farthest < 0 || distanceToOwn[i] > distanceToOwn[farthest]))
          farthest = i;
      if (farthest < 0 || distanceToOwn[farthest] <= 0.0) continue;
      const int donor = r.assignment[farthest];
      r.assignment[farthest] = empty;
      --members[donor];
      members[empty] = 1;
      distanceToOwn[farthest] = 0.0;
      // The donor's mean without the point, from its remaining members.
      const Eigen::MatrixXd means = meansOfAssignment(points, r.assignment, k);
      r.centroids.row(donor) = means.row(donor);
      r.centroids.row(empty) = points.row(farthest);
      if (reseeded) *reseeded = true;
    }
  }
  if (r.iterations > maxIterations) r.iterations = maxIterations;
  r.centroids = meansOfAssignment(points, r.assignment, k);
  r.representatives.assign(k, -1);
  std::vector<double> nearest(k, std::numeric_limits<double>::infinity());
  for (int i = 0; i < n; ++i) {
    const int c = r.assignment[i];
    double d = 0.0;
    for (Eigen::Index p = 0; p < points.cols(); ++p) {
      const double e = points(i, p) - r.centroids(c, p);
      d += e * e;
    }
    if (d < nearest[c]) nearest[c] = d, r.representatives[c] = i;
  }
  return r;
}

}  // namespace markerlab::reference
