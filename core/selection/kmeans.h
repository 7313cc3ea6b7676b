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

// The same from given initial centroid rows: |x - c|^2 as |x|^2 + |c|^2 - 2 x.c with x.c summed
// over the dimensions in order, bit for bit on every SIMD path. (PFA reuses its buffers through
// core/selection/detail/kmeans_workspace.h.) How it is fast: docs/performance.md, "k-means:
// the fast path".
KMeansResult kMeansFastFrom(const PointMatrix& points, const std::vector<int>& initialRows,
                            const KMeansOptions& options = {});

// k distinct indices from [0, n), by a partial Fisher-Yates shuffle.
std::vector<int> drawDistinct(int n, int k, Random& random);
// The same draw into `pool` (resized to n; the first k entries are the draw).
void drawDistinctInto(int n, int k, Random& random, std::vector<int>& pool);

}  // namespace markerlab
