#pragma once
// k-means (Lloyd) on the rows of the PCA eigenvector matrix: the second step of PFA.
#include <Eigen/Core>
#include <vector>

#include "random.h"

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
// iteration: every distance of every point in every iteration. It is the oracle of the tests
// and the baseline of the benchmarks; the analysis runs kMeansFastFrom.
KMeansResult kMeansFrom(const PointMatrix& points, const std::vector<int>& initialRows,
                        const KMeansOptions& options = {});

// Buffers of kMeansFastFrom, reused from one run to the next (one per thread).
struct KMeansWorkspace {
  Eigen::VectorXd pointNorms, upper, lower, moved, distance;
  Eigen::MatrixXd previous, cross;
  Eigen::VectorXd centroidNorms;
  std::vector<int> counts;
  std::vector<double> distanceToOwn, first, second;
  std::vector<int> best;
  std::vector<int> pool;
};

// Exactly the result of kMeansFrom (assignment, centroids, representatives, iterations,
// convergence, bit for bit), in far fewer distance computations: Hamerly's bounds (2010) skip
// the points whose cluster provably cannot change. The bounds carry a margin for the rounding
// of both this code's and kMeansFrom's distances, so a skip is taken only where kMeansFrom's
// own floating-point comparison would keep the point where it is. Near-ties (within that
// margin) and iterations with an empty cluster are decided with kMeansFrom's very
// arithmetic (the same matrix product on the same centroids), so ties still go to the lowest
// cluster index exactly as there.
void kMeansFastFrom(const PointMatrix& points, const int* initialRows, int k,
                    const KMeansOptions& options, KMeansWorkspace& workspace, KMeansResult& out);
KMeansResult kMeansFastFrom(const PointMatrix& points, const std::vector<int>& initialRows,
                            const KMeansOptions& options = {});

// k distinct indices from [0, n), by a partial Fisher-Yates shuffle.
std::vector<int> drawDistinct(int n, int k, Random& random);
// The same draw into `pool` (resized to n; the first k entries are the draw).
void drawDistinctInto(int n, int k, Random& random, std::vector<int>& pool);

}  // namespace markerlab
