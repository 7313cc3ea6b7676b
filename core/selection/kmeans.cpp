#include "core/selection/kmeans.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <numeric>

#include "core/selection/detail/kmeans_float_bound.h"
#include "core/selection/detail/kmeans_kernels.h"
#include "core/selection/detail/kmeans_workspace.h"
#include "core/util/error.h"
#include "core/util/simd.h"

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
// cluster stays empty. onMoved(i, donor) is told of every point that changes cluster.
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
    onMoved(farthest, donor);
  }
}

// The means of the final assignment (a re-seed or the iteration cap can leave the centroids
// one step behind it), and per cluster the representative: the member closest to the
// cluster's mean (the poster's "cluster means correspond to the most uncorrelated features";
// a mean is not a feature, its nearest member is). A cluster without members (possible only
// at the iteration cap) has none: -1.
// meansAreCurrent: the centroids are already meansOf(assignment), bit for bit (the caller
// knows: no re-seed or iteration cap since they were last computed from their members).
void finish(const PointMatrix& points, int k, KMeansResult& r, std::vector<int>& counts,
            Eigen::VectorXd& bestDistance, bool meansAreCurrent = false) {
  if (!meansAreCurrent) meansOf(points, r.assignment, k, r.centroids, counts);
  r.representatives.assign(k, -1);
  bestDistance.setConstant(k, std::numeric_limits<double>::infinity());
  for (int i = 0; i < static_cast<int>(points.rows()); ++i) {
    const int c = r.assignment[i];
    const double d = (points.row(i) - r.centroids.row(c)).squaredNorm();
    if (d < bestDistance[c]) bestDistance[c] = d, r.representatives[c] = i;
  }
}

// The points transposed into blocks and their norms depend only on the points (and the block
// size of the path): PFA clusters the same rows in every restart of the sweep, so they are made
// again only when the points differ from the last run's, compared whole.
void preparePoints(const PointMatrix& points, int np, int block, KMeansWorkspace& ws) {
  const int n = static_cast<int>(points.rows());
  const int dims = static_cast<int>(points.cols());
  const std::size_t pointBytes = sizeof(double) * static_cast<std::size_t>(n) * dims;
  if (ws.preparedPoints.rows() == n && ws.preparedPoints.cols() == dims &&
      ws.preparedBlock == block &&
      std::memcmp(ws.preparedPoints.data(), points.data(), pointBytes) == 0)
    return;
  ws.pointNorms = points.rowwise().squaredNorm();  // as the reference Lloyd computes them
  ws.pointsT.assign(static_cast<std::size_t>(dims) * np, 0.0);
  ws.norms.assign(np, 0.0);
  for (int i = 0; i < n; ++i) {
    for (int p = 0; p < dims; ++p) ws.pointsT[static_cast<std::size_t>(p) * np + i] = points(i, p);
    ws.norms[i] = ws.pointNorms[i];
  }
  ws.preparedPoints = points;
  ws.preparedBlock = block;
  // The float copies, where every norm is within float's range.
  const double largest = n > 0 ? ws.pointNorms.maxCoeff() : 0.0;
  ws.floatPoints = std::isfinite(largest) && largest <= 1e30;
  if (ws.floatPoints) {
    const double scale = detail::floatMarginScale(dims);
    ws.pointsTf.assign(ws.pointsT.begin(), ws.pointsT.end());
    ws.normsf.assign(np, 0.0f);
    ws.marginOfPoint.assign(np, 0.0f);
    for (int i = 0; i < n; ++i) {
      ws.normsf[i] = static_cast<float>(ws.pointNorms[i]);
      ws.marginOfPoint[i] = static_cast<float>(scale * ws.pointNorms[i]);
    }
  }
}

// The buffers of one run, for k centroids and np padded points.
void prepareRun(int k, int dims, int np, KMeansWorkspace& ws) {
  ws.counts.assign(k, 0);
  ws.sums.resize(static_cast<std::size_t>(k) * dims);
  if (ws.floatPoints) {
    ws.centroidsf.resize(static_cast<std::size_t>(k) * dims);
    ws.centroidNormsf.resize(k);
    ws.distancesf.resize(static_cast<std::size_t>(k) * np);
    ws.unsure.resize(np);
  } else {
    ws.distances.resize(static_cast<std::size_t>(k) * np);
  }
  ws.seen.assign(static_cast<std::size_t>(k) * dims, 0.0);
  ws.current.assign(k, 0);  // whether `seen` holds centroid c's distances: none at first
  ws.isMoved.assign(k, 0);
  ws.distanceToOwn.resize(np);
  ws.best.resize(np);
}

// A centroid whose members did not change is the same mean, bit for bit, and so are its
// distances: only the columns of centroids whose bits changed are computed again. Lists them
// in ws.moved and keeps their bits in ws.seen.
void findMovedCentroids(const Eigen::MatrixXd& centroids, KMeansWorkspace& ws) {
  const int k = static_cast<int>(centroids.rows());
  const int dims = static_cast<int>(centroids.cols());
  ws.moved.clear();
  for (int c = 0; c < k; ++c) {
    double* seen = &ws.seen[static_cast<std::size_t>(c) * dims];
    bool same = ws.current[c] != 0;
    for (int p = 0; p < dims && same; ++p) {
      const double now = centroids(c, p);
      same = std::memcmp(&now, seen + p, sizeof now) == 0;
    }
    if (same) continue;
    for (int p = 0; p < dims; ++p) seen[p] = centroids(c, p);
    ws.current[c] = 1;
    ws.moved.push_back(c);
  }
}

// Each point's nearest centroid into ws.best from the float distances where their bound
// decides it, from the double distances elsewhere (detail/kmeans_float_bound.h).
// ws.distanceToOwn is made only when a cluster is left empty (the re-seed reads it).
void assignByFloatDistances(const PointMatrix& points, const Eigen::MatrixXd& centroids,
                            const detail::FloatKernels& floatKernels, int np, KMeansWorkspace& ws) {
  const int n = static_cast<int>(points.rows());
  const int dims = static_cast<int>(points.cols());
  const int k = static_cast<int>(centroids.rows());
  for (int c : ws.moved) {
    for (int p = 0; p < dims; ++p)
      ws.centroidsf[c + static_cast<std::size_t>(p) * k] = static_cast<float>(centroids(c, p));
    ws.centroidNormsf[c] = static_cast<float>(ws.centroidNorms[c]);
    floatKernels.distances(ws.pointsTf.data(), np, dims, ws.normsf.data(), ws.centroidsf.data(), k,
                           ws.centroidNormsf.data(), c, ws.distancesf.data());
  }
  const float marginOfCentroids =
      static_cast<float>(detail::floatMarginScale(dims) * ws.centroidNorms.maxCoeff() + 1e-30);
  const int unsure = floatKernels.argmin(ws.distancesf.data(), np, n, k, ws.marginOfPoint.data(),
                                         marginOfCentroids, ws.best.data(), ws.unsure.data());
  for (int u = 0; u < unsure; ++u) {  // decided by the double distances, as the scan does
    const int i = ws.unsure[u];
    double smallest = std::numeric_limits<double>::infinity();
    int b = 0;
    for (int c = 0; c < k; ++c) {
      const double d =
          detail::doubleDistance(points, i, ws.pointNorms[i], centroids, ws.centroidNorms, c);
      if (d < smallest) smallest = d, b = c;
    }
    ws.best[i] = b;
  }
  // A cluster left without points is re-seeded from the points' double distances to their
  // own centroids (the double argmin's `first`): made only then.
  // Through local pointers: a store through char may alias the vectors' own pointers, which
  // the loop would otherwise load again for every point.
  ws.present.assign(k, 0);
  char* present = ws.present.data();
  const int* best = ws.best.data();
  for (int i = 0; i < n; ++i) present[best[i]] = 1;
  if (std::find(ws.present.begin(), ws.present.end(), 0) != ws.present.end())
    for (int i = 0; i < n; ++i)
      ws.distanceToOwn[i] = detail::doubleDistance(points, i, ws.pointNorms[i], centroids,
                                                   ws.centroidNorms, ws.best[i]);
}

// The scalar argmin over the moved centroids only. A point whose cluster did not move keeps
// its distance to it, and every other unmoved distance is as before: at least that one, and
// larger where the index is lower. So the first minimum over all clusters is the first minimum
// of its cluster and the moved ones, the same answer as a scan of all of them.
void argminOverMoved(const std::vector<int>& assignment, int k, int np, KMeansWorkspace& ws) {
  for (int c = 0; c < k; ++c) ws.isMoved[c] = 0;
  for (int c : ws.moved) ws.isMoved[c] = 1;
  double* first = ws.distanceToOwn.data();
  for (int i = 0; i < static_cast<int>(assignment.size()); ++i) {
    const double* distances = ws.distances.data() + i;
    const int own = assignment[i];
    int b = 0;
    double bestDistance = std::numeric_limits<double>::infinity();
    if (own < 0 || ws.isMoved[own]) {
      for (int c = 0; c < k; ++c) {
        const double d = distances[static_cast<std::ptrdiff_t>(c) * np];
        if (d < bestDistance) bestDistance = d, b = c;
      }
    } else {
      b = own;
      bestDistance = first[i];
      for (int c : ws.moved) {
        const double d = distances[static_cast<std::ptrdiff_t>(c) * np];
        if (d < bestDistance || (d == bestDistance && c < b)) bestDistance = d, b = c;
      }
    }
    first[i] = bestDistance;
    ws.best[i] = b;
  }
}

// The double path: the distances of the moved centroids, then each point's nearest centroid
// into ws.best and its distance into ws.distanceToOwn.
void assignByDoubleDistances(const detail::KMeansKernels& kernels, const Eigen::MatrixXd& centroids,
                             const std::vector<int>& assignment, int np, KMeansWorkspace& ws) {
  const int k = static_cast<int>(centroids.rows());
  const int dims = static_cast<int>(centroids.cols());
  const int movedCount = static_cast<int>(ws.moved.size());
  for (int e = 0; e < movedCount; e += 2)
    kernels.distances(ws.pointsT.data(), np, dims, ws.norms.data(), centroids.data(), k,
                      ws.centroidNorms.data(), ws.moved[e],
                      e + 1 < movedCount ? ws.moved[e + 1] : -1, ws.distances.data());
  if (kernels.fullArgminShare * movedCount > k || kernels.fullArgminShare == 0) {
    // The argmin over every cluster, always exact (every column is current). On SSE2 and AVX2
    // the vector scan of all clusters beats the scalar scan of the moved ones until fewer than
    // a quarter of the centroids moved (measured: at half, as before, PFA restarts were 4-8 %
    // slower at k = 5 to 60); on AVX-512 always.
    kernels.argmin(ws.distances.data(), np, k, ws.distanceToOwn.data(), ws.best.data());
  } else {
    argminOverMoved(assignment, k, np, ws);
  }
}

// Takes ws.best as the assignment; false if it is the one already there. Compared and copied
// whole (both vectorised by the library) instead of point by point.
bool takeNewAssignment(KMeansWorkspace& ws, std::vector<int>& assignment) {
  const std::size_t bytes = sizeof(int) * assignment.size();
  if (std::memcmp(assignment.data(), ws.best.data(), bytes) == 0) return false;
  std::memcpy(assignment.data(), ws.best.data(), bytes);
  return true;
}

}  // namespace

void kMeansFastFrom(const PointMatrix& points, const int* initialRows, int k,
                    const KMeansOptions& options, KMeansWorkspace& ws, KMeansResult& r) {
  const int n = static_cast<int>(points.rows());
  const int dims = static_cast<int>(points.cols());
  if (k < 1 || k > n) throw InputError("k-means: k must be in 1.." + std::to_string(n));
  const detail::KMeansKernels kernels = detail::kMeansKernelsFor(simdPath(), dims);
  const int np = (n + kernels.block - 1) / kernels.block * kernels.block;  // whole blocks
  r.centroids.resize(k, dims);
  for (int c = 0; c < k; ++c) r.centroids.row(c) = points.row(initialRows[c]);
  r.assignment.assign(n, -1);
  r.converged = false;
  preparePoints(points, np, kernels.block, ws);
  prepareRun(k, dims, np, ws);
  const detail::FloatKernels floatKernels = detail::floatKernelsFor(simdPath(), dims);
  bool meansCurrent = false;  // whether the centroids are meansOf(assignment), bit for bit
  for (r.iterations = 1; r.iterations <= options.maxIterations; ++r.iterations) {
    ws.centroidNorms = r.centroids.rowwise().squaredNorm();  // as the reference computes them
    findMovedCentroids(r.centroids, ws);
    if (ws.floatPoints)
      assignByFloatDistances(points, r.centroids, floatKernels, np, ws);
    else
      assignByDoubleDistances(kernels, r.centroids, r.assignment, np, ws);
    if (!takeNewAssignment(ws, r.assignment)) {
      r.converged = true;
      break;
    }
    kernels.means(points.data(), r.assignment.data(), n, dims, k, r.centroids.data(),
                  ws.counts.data(), ws.sums.data());
    meansCurrent = true;
    // A re-seeded point's distance to its new cluster is set to 0 there, not computed: both
    // clusters are recomputed, so that the point takes the full argmin next time. The donor's
    // centroid is then reseedEmpty's update, not a sum over its members.
    reseedEmpty(points, k, r, ws.counts, ws.distanceToOwn.data(), [&](int point, int donor) {
      ws.current[donor] = 0;
      ws.current[r.assignment[point]] = 0;
      meansCurrent = false;
    });
  }
  if (r.iterations > options.maxIterations) r.iterations = options.maxIterations;
  // Converged, the centroids are the means of the final assignment unless a re-seed came
  // after them; at the iteration cap the last assignment has not been averaged.
  finish(points, k, r, ws.counts, ws.distance, r.converged && meansCurrent);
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
  return kMeansFastFrom(points, drawDistinct(static_cast<int>(points.rows()), k, random), options);
}

}  // namespace markerlab
