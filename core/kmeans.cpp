#include "kmeans.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "error.h"

namespace markerlab {

void drawDistinctInto(int n, int k, Random& random, std::vector<int>& pool) {
  pool.resize(n);
  std::iota(pool.begin(), pool.end(), 0);
  for (int i = 0; i < k; ++i) {
    const int j = i + static_cast<int>(random.below(static_cast<std::uint64_t>(n - i)));
    std::swap(pool[i], pool[j]);
  }
}

std::vector<int> drawDistinct(int n, int k, Random& random) {
  std::vector<int> pool;
  drawDistinctInto(n, k, random, pool);
  pool.resize(k);
  return pool;
}

namespace {

// The means of `assignment`, summed in point order.
void meansOf(const PointMatrix& points, const std::vector<int>& assignment, int k,
             Eigen::MatrixXd& centroids, std::vector<int>& counts) {
  centroids.setZero();
  std::fill(counts.begin(), counts.end(), 0);
  for (int i = 0; i < static_cast<int>(points.rows()); ++i) {
    centroids.row(assignment[i]) += points.row(i);
    ++counts[assignment[i]];
  }
  for (int c = 0; c < k; ++c)
    if (counts[c] > 0) centroids.row(c) /= counts[c];
}

// Empty clusters, after every mean is final: each takes over the point worst served by its
// cluster, from a cluster that keeps at least one other point, and that donor's mean
// loses the point. A point already on its centroid (distance 0: duplicate rows, k above
// the number of distinct rows) is served perfectly; moving it would only cycle, so the
// cluster stays empty. onMoved(i) is told of every point that changes cluster.
template <typename OnMoved>
void reseedEmpty(const PointMatrix& points, int k, KMeansResult& r, std::vector<int>& counts,
                 double* distanceToOwn, OnMoved onMoved) {
  const int n = static_cast<int>(points.rows());
  for (int c = 0; c < k; ++c) {
    if (counts[c] > 0) continue;
    int farthest = -1;
    for (int i = 0; i < n; ++i)
      if (counts[r.assignment[i]] > 1 &&
          (farthest < 0 || distanceToOwn[i] > distanceToOwn[farthest]))
        farthest = i;
    if (farthest < 0 || !(distanceToOwn[farthest] > 0.0)) continue;
    const int donor = r.assignment[farthest];
    r.centroids.row(donor) =
        (r.centroids.row(donor) * counts[donor] - points.row(farthest)) / (counts[donor] - 1);
    --counts[donor];
    r.assignment[farthest] = c;
    counts[c] = 1;
    distanceToOwn[farthest] = 0.0;
    r.centroids.row(c) = points.row(farthest);
    onMoved(farthest);
  }
}

// The means of the final assignment (a re-seed or the iteration cap can leave the centroids
// one step behind it), and per cluster the representative: the member closest to the
// cluster's mean (the poster's "cluster means correspond to the most uncorrelated features";
// a mean is not a feature, its nearest member is). A cluster without members (possible only
// at the iteration cap) has none: -1.
void finish(const PointMatrix& points, int k, KMeansResult& r, std::vector<int>& counts,
            Eigen::VectorXd& bestDistance) {
  meansOf(points, r.assignment, k, r.centroids, counts);
  r.representatives.assign(k, -1);
  bestDistance.setConstant(k, std::numeric_limits<double>::infinity());
  for (int i = 0; i < static_cast<int>(points.rows()); ++i) {
    const int c = r.assignment[i];
    const double d = (points.row(i) - r.centroids.row(c)).squaredNorm();
    if (d < bestDistance[c]) bestDistance[c] = d, r.representatives[c] = i;
  }
}

}  // namespace

KMeansResult kMeansFrom(const PointMatrix& points, const std::vector<int>& initialRows,
                        const KMeansOptions& options) {
  const int n = static_cast<int>(points.rows());
  const int k = static_cast<int>(initialRows.size());
  const int dims = static_cast<int>(points.cols());
  if (k < 1 || k > n) throw InputError("k-means: k must be in 1.." + std::to_string(n));
  KMeansResult r;
  r.centroids.resize(k, dims);
  for (int c = 0; c < k; ++c) r.centroids.row(c) = points.row(initialRows[c]);
  r.assignment.assign(n, -1);
  std::vector<int> counts(k);
  Eigen::VectorXd pointNorms = points.rowwise().squaredNorm();
  Eigen::MatrixXd cross(n, k);
  Eigen::VectorXd distanceToOwn(n);
  for (r.iterations = 1; r.iterations <= options.maxIterations; ++r.iterations) {
    // |x - c|^2 = |x|^2 + |c|^2 - 2 x.c, with x.c for all pairs as one matrix product.
    cross.noalias() = points * r.centroids.transpose();
    const Eigen::VectorXd centroidNorms = r.centroids.rowwise().squaredNorm();
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      int best = 0;
      double bestDistance = std::numeric_limits<double>::infinity();
      for (int c = 0; c < k; ++c) {
        const double d = pointNorms[i] + centroidNorms[c] - 2.0 * cross(i, c);
        if (d < bestDistance) bestDistance = d, best = c;
      }
      distanceToOwn[i] = bestDistance;
      if (r.assignment[i] != best) r.assignment[i] = best, changed = true;
    }
    if (!changed) {
      r.converged = true;
      break;
    }
    meansOf(points, r.assignment, k, r.centroids, counts);
    reseedEmpty(points, k, r, counts, distanceToOwn.data(), [](int) {});
  }
  if (r.iterations > options.maxIterations) r.iterations = options.maxIterations;
  Eigen::VectorXd bestDistance;
  finish(points, k, r, counts, bestDistance);
  return r;
}

void kMeansFastFrom(const PointMatrix& points, const int* initialRows, int k,
                    const KMeansOptions& options, KMeansWorkspace& ws, KMeansResult& r) {
  const int n = static_cast<int>(points.rows());
  const int dims = static_cast<int>(points.cols());
  if (k < 1 || k > n) throw InputError("k-means: k must be in 1.." + std::to_string(n));
  r.centroids.resize(k, dims);
  for (int c = 0; c < k; ++c) r.centroids.row(c) = points.row(initialRows[c]);
  r.assignment.assign(n, -1);
  r.converged = false;
  ws.counts.assign(k, 0);
  ws.pointNorms = points.rowwise().squaredNorm();  // as kMeansFrom computes them
  ws.cross.resize(n, k);
  ws.distanceToOwn.resize(n);
  ws.best.resize(n);
  double* first = ws.distanceToOwn.data();
  int* best = ws.best.data();
  const double* pointNorms = ws.pointNorms.data();
  for (r.iterations = 1; r.iterations <= options.maxIterations; ++r.iterations) {
    // kMeansFrom's product and norms, into reused buffers.
    ws.cross.noalias() = points * r.centroids.transpose();
    ws.centroidNorms = r.centroids.rowwise().squaredNorm();
    // Its argmin loop (ties to the lowest cluster index).
    for (int i = 0; i < n; ++i) {
      int b = 0;
      double bestDistance = std::numeric_limits<double>::infinity();
      for (int c = 0; c < k; ++c) {
        const double d = pointNorms[i] + ws.centroidNorms[c] - 2.0 * ws.cross(i, c);
        if (d < bestDistance) bestDistance = d, b = c;
      }
      first[i] = bestDistance;
      best[i] = b;
    }
    bool changed = false;
    for (int i = 0; i < n; ++i)
      if (r.assignment[i] != best[i]) r.assignment[i] = best[i], changed = true;
    if (!changed) {
      r.converged = true;
      break;
    }
    meansOf(points, r.assignment, k, r.centroids, ws.counts);
    reseedEmpty(points, k, r, ws.counts, first, [](int) {});
  }
  if (r.iterations > options.maxIterations) r.iterations = options.maxIterations;
  finish(points, k, r, ws.counts, ws.distance);
}

KMeansResult kMeansFastFrom(const PointMatrix& points, const std::vector<int>& initialRows,
                            const KMeansOptions& options) {
  KMeansWorkspace workspace;
  KMeansResult result;
  kMeansFastFrom(points, initialRows.data(), static_cast<int>(initialRows.size()), options,
                 workspace, result);
  return result;
}

KMeansResult kMeans(const PointMatrix& points, int k, Random& random,
                    const KMeansOptions& options) {
  return kMeansFrom(points, drawDistinct(static_cast<int>(points.rows()), k, random), options);
}

}  // namespace markerlab
