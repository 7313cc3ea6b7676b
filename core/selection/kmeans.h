#pragma once
// k-means (Lloyd) on the rows of the PCA eigenvector matrix: the second step of PFA.
#include <Eigen/Core>
#include <vector>

#include "core/util/random.h"

namespace markerlab {

struct KMeansOptions {
  int maxIterations = 300;
};

struct KMeansResult {
  std::vector<int> assignment;       // cluster of each point
  Eigen::MatrixXd centroids;         // k x dims
  std::vector<int> representatives;  // per cluster: the point closest to its mean
  int iterations = 0;
  bool converged = false;
};

// Row-major points so that a point is contiguous.
using PointMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Started from k distinct rows drawn with `random`; Lloyd iterations until no assignment
// changes (or maxIterations). Ties go to the lowest cluster index. A cluster left empty is
// re-seeded with the point farthest from its centroid (lowest index on ties), so the outcome
// is a function of the seed alone.
KMeansResult kMeans(const PointMatrix& points, int k, Random& random,
                    const KMeansOptions& options = {});

// Same, from given initial centroid rows (exposed for tests). The straightforward Lloyd
// iteration: every distance of every point in every iteration, |x|^2 + |c|^2 - 2 x.c with
// each x.c summed over the dimensions in order. It is the oracle of the tests and the
// baseline of the benchmarks; the analysis runs kMeansFastFrom.
KMeansResult kMeansFrom(const PointMatrix& points, const std::vector<int>& initialRows,
                        const KMeansOptions& options = {});

// Buffers of kMeansFastFrom, reused from one run to the next (one per thread). It also keeps
// the points of the last run prepared (transposed into blocks, with their norms) and reuses
// them while the points are the same, byte for byte.
struct KMeansWorkspace {
  Eigen::VectorXd pointNorms, centroidNorms, distance;
  std::vector<int> counts, pool, moved, best;
  std::vector<char> current, isMoved;
  std::vector<double> distanceToOwn, pointsT, norms, distances, seen, sums;
  // The points pointsT, norms and pointNorms were made from, and the block size they were
  // padded to (the path's).
  PointMatrix preparedPoints;
  int preparedBlock = 0;
  // The float path of AVX-512 (kmeans.cpp): the points, norms, centroids and distances in
  // float, each point's part of its margin, the points the float distances cannot decide.
  bool floatPoints = false;
  std::vector<float> pointsTf, normsf, marginOfPoint, centroidsf, centroidNormsf, distancesf;
  std::vector<int> unsure;
  std::vector<char> present;
};

// Exactly kMeansFrom (assignment, centroids, representatives, iterations, convergence, bit
// for bit: the same sums, norms, comparisons and means), without allocating: the buffers
// live in `workspace`. The distances run with the points as vector lanes (each lane's sum in
// kMeansFrom's order), fused with the argmin, and only for the centroids whose bits changed
// since the last iteration (an unchanged member set gives the same mean, hence the same
// distances). Hamerly's bounds were tried here and measured slower at PFA's sizes
// (n ~ 200 rows, q ~ 10, about 10 iterations): keeping the bounds, with the square roots and
// rounding margins that make them safe, cost as much as the whole product, and more than
// half of the points stayed unsettled (docs/performance.md).
// On AVX-512 the nearest centroids come from float distances (16 lanes) wherever a proven
// bound on their error shows that the double ones pick the same centroid; the double
// distances decide the other points and the re-seeds (kmeans.cpp, docs/performance.md).
void kMeansFastFrom(const PointMatrix& points, const int* initialRows, int k,
                    const KMeansOptions& options, KMeansWorkspace& workspace, KMeansResult& out);
KMeansResult kMeansFastFrom(const PointMatrix& points, const std::vector<int>& initialRows,
                            const KMeansOptions& options = {});

// k distinct indices from [0, n), by a partial Fisher-Yates shuffle.
std::vector<int> drawDistinct(int n, int k, Random& random);
// The same draw into `pool` (resized to n; the first k entries are the draw).
void drawDistinctInto(int n, int k, Random& random, std::vector<int>& pool);

}  // namespace markerlab
