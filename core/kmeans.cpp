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

// An iteration is run as kMeansFrom's (all distances by one matrix product) when more than
// 1 / kLloydShare of the points are not settled by their bounds.
constexpr int kLloydShare = 2;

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
  std::vector<int>& counts = ws.counts;
  ws.pointNorms = points.rowwise().squaredNorm();  // as kMeansFrom computes them
  ws.upper.setConstant(n, std::numeric_limits<double>::infinity());
  ws.lower.setZero(n);
  ws.distance.resize(k);
  ws.moved.resize(k);
  ws.distanceToOwn.resize(n);
  ws.first.resize(n);
  ws.second.resize(n);
  ws.best.resize(n);

  // Rounding margin. Every centroid is a mean of points, so its squared norm is at most the
  // largest point's, P. Both kMeansFrom's |x|^2 + |c|^2 - 2 x.c and this code's
  // sum (x_d - c_d)^2 are then within (dims + 4) u 4 P of the exact squared distance to the
  // stored centroid (u = eps / 2; Higham's gamma bounds); `margin` is that with a factor of
  // 8 to spare. A decision is taken here only when the exact distances differ by more than
  // 4 margins, so that kMeansFrom's rounded comparison provably makes the same choice.
  const double largest = n > 0 ? ws.pointNorms.maxCoeff() : 0.0;
  const double margin = 16.0 * (dims + 8) * std::numeric_limits<double>::epsilon() * largest +
                        std::numeric_limits<double>::min();
  const double certain = 4.0 * margin;
  const double up = 1.0 + 16.0 * std::numeric_limits<double>::epsilon();
  const double down = 1.0 - 16.0 * std::numeric_limits<double>::epsilon();
  // A computed norm of a difference is within (dims + 2) u of the exact one.
  const double movedUp = 1.0 + 4.0 * (dims + 4) * std::numeric_limits<double>::epsilon();
  // Euclidean bounds from a squared distance computed here (within `margin` of the exact one).
  auto upperFrom = [&](double squared) { return std::sqrt(squared + margin) * up; };
  auto lowerFrom = [&](double squared) {
    return squared > margin ? std::sqrt(squared - margin) * down : 0.0;
  };
  double* distance = ws.distance.data();
  // Squared distances of point i to every centroid; centroids are column-major k x dims, so
  // coordinate d of all centroids is contiguous and the loop over c vectorises.
  auto allDistances = [&](int i) {
    const double* x = points.row(i).data();
    const double* centroids = r.centroids.data();
    // Four centroids at a time in registers: four independent sums, no store per term.
    int c = 0;
    for (; c + 4 <= k; c += 4) {
      double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
      const double* cd = centroids + c;
      for (int d = 0; d < dims; ++d, cd += k) {
        const double xd = x[d];
        const double t0 = xd - cd[0], t1 = xd - cd[1], t2 = xd - cd[2], t3 = xd - cd[3];
        s0 += t0 * t0, s1 += t1 * t1, s2 += t2 * t2, s3 += t3 * t3;
      }
      distance[c] = s0, distance[c + 1] = s1, distance[c + 2] = s2, distance[c + 3] = s3;
    }
    for (; c < k; ++c) {
      double s0 = 0.0;
      const double* cd = centroids + c;
      for (int d = 0; d < dims; ++d, cd += k) {
        const double t0 = x[d] - *cd;
        s0 += t0 * t0;
      }
      distance[c] = s0;
    }
  };
  auto oneDistance = [&](int i, int c) {
    const double* x = points.row(i).data();
    const double* cd = r.centroids.data() + c;
    double s = 0.0;
    for (int d = 0; d < dims; ++d, cd += k) {
      const double t = x[d] - *cd;
      s += t * t;
    }
    return s;
  };
  // kMeansFrom's own distances for this iteration's centroids, computed on demand.
  bool haveCross = false;
  auto referenceDistances = [&] {
    if (haveCross) return;
    ws.cross.resize(n, k);
    ws.cross.noalias() = points * r.centroids.transpose();
    ws.centroidNorms = r.centroids.rowwise().squaredNorm();
    haveCross = true;
  };
  auto referenceBest = [&](int i, double* bestDistanceOut) {
    int best = 0;
    double bestDistance = std::numeric_limits<double>::infinity();
    for (int c = 0; c < k; ++c) {
      const double d = ws.pointNorms[i] + ws.centroidNorms[c] - 2.0 * ws.cross(i, c);
      if (d < bestDistance) bestDistance = d, best = c;
    }
    *bestDistanceOut = bestDistance;
    return best;
  };

  for (r.iterations = 1; r.iterations <= options.maxIterations; ++r.iterations) {
    haveCross = false;
    bool changed = false;
    auto settled = [&](int i) {
      const double u = ws.upper[i], l = ws.lower[i];
      return r.assignment[i] >= 0 && l > u && (l - u) * (l + u) > certain;
    };
    int open = 0;
    for (int i = 0; i < n; ++i) open += !settled(i);
    const bool lloyd = open * kLloydShare > n;
    if (lloyd) {
      // Most points are open (the first iterations): one matrix product for all is cheaper
      // than point by point, and it is kMeansFrom's own iteration, so nothing is in doubt.
      referenceDistances();
      // Column by column (contiguous in the product), keeping per point the smallest and the
      // second smallest distance: the same numbers and the same strict comparisons in the
      // same cluster order as kMeansFrom's loop, so the same choice on ties.
      double* first = ws.first.data();
      double* second = ws.second.data();
      int* best = ws.best.data();
      std::fill(first, first + n, std::numeric_limits<double>::infinity());
      std::fill(second, second + n, std::numeric_limits<double>::infinity());
      std::fill(best, best + n, 0);
      const double* pointNorms = ws.pointNorms.data();
      for (int c = 0; c < k; ++c) {
        const double cn = ws.centroidNorms[c];
        const double* column = &ws.cross(0, c);
        for (int i = 0; i < n; ++i) {
          const double d = pointNorms[i] + cn - 2.0 * column[i];
          const bool better = d < first[i];
          second[i] = better ? first[i] : (d < second[i] ? d : second[i]);
          best[i] = better ? c : best[i];
          first[i] = better ? d : first[i];
        }
      }
      for (int i = 0; i < n; ++i) {
        ws.upper[i] = upperFrom(first[i]);
        ws.lower[i] = k > 1 ? lowerFrom(second[i]) : std::numeric_limits<double>::infinity();
        if (r.assignment[i] != best[i]) r.assignment[i] = best[i], changed = true;
      }
    }
    for (int i = 0; i < n && !lloyd; ++i) {
      const int own = r.assignment[i];
      if (settled(i)) continue;
      const double l = ws.lower[i];
      if (own >= 0) {
        double u;
        u = ws.upper[i] = upperFrom(oneDistance(i, own));
        if (l > u && (l - u) * (l + u) > certain) continue;
      }
      allDistances(i);
      int best = 0;
      double first = distance[0], second = std::numeric_limits<double>::infinity();
      for (int c = 1; c < k; ++c) {
        const double d = distance[c];
        if (d < first)
          second = first, first = d, best = c;
        else if (d < second)
          second = d;
      }
      if (k > 1 && !(second - first > certain)) {
        // A near-tie: kMeansFrom's rounding decides. Bounds from this code's distances.
        referenceDistances();
        double ignored;
        best = referenceBest(i, &ignored);
        second = std::numeric_limits<double>::infinity();
        for (int c = 0; c < k; ++c)
          if (c != best) second = std::min(second, distance[c]);
        first = distance[best];
      }
      ws.upper[i] = upperFrom(first);
      ws.lower[i] = k > 1 ? lowerFrom(second) : std::numeric_limits<double>::infinity();
      if (own != best) r.assignment[i] = best, changed = true;
    }
    if (!changed) {
      r.converged = true;
      break;
    }
    ws.previous = r.centroids;
    meansOf(points, r.assignment, k, r.centroids, counts);
    if (std::find(counts.begin(), counts.end(), 0) != counts.end()) {
      // Empty clusters: kMeansFrom's procedure on kMeansFrom's distances of this iteration
      // (to the centroids before the update).
      Eigen::MatrixXd updated = r.centroids;
      r.centroids = ws.previous;
      haveCross = false;
      referenceDistances();
      for (int i = 0; i < n; ++i) {
        const int c = r.assignment[i];
        ws.distanceToOwn[i] = ws.pointNorms[i] + ws.centroidNorms[c] - 2.0 * ws.cross(i, c);
      }
      r.centroids = updated;
      reseedEmpty(points, k, r, counts, ws.distanceToOwn.data(), [&](int moved) {
        ws.upper[moved] = std::numeric_limits<double>::infinity();  // decided afresh
        ws.lower[moved] = 0.0;
      });
    }
    // Hamerly's update: a point's own centroid moved by at most moved[own], every other by at
    // most the largest move among the others.
    int fastest = 0;
    double most = -1.0, secondMost = 0.0;
    for (int c = 0; c < k; ++c) {
      const double m = (r.centroids.row(c) - ws.previous.row(c)).norm() * movedUp +
                       std::numeric_limits<double>::min();
      ws.moved[c] = m;
      if (m > most)
        secondMost = std::max(secondMost, most), most = m, fastest = c;
      else if (m > secondMost)
        secondMost = m;
    }
    for (int i = 0; i < n; ++i) {
      const int own = r.assignment[i];
      ws.upper[i] = (ws.upper[i] + ws.moved[own]) * up;
      ws.lower[i] = std::max(0.0, (ws.lower[i] - (own == fastest ? secondMost : most)) * down);
    }
  }
  if (r.iterations > options.maxIterations) r.iterations = options.maxIterations;
  finish(points, k, r, counts, ws.distance);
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
