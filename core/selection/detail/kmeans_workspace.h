#pragma once
// Internal to core/selection: the buffers of kMeansFastFrom, and the entry point that reuses
// them (PFA keeps one per thread; tests and benchmarks use it as PFA does).
#include <Eigen/Core>
#include <vector>

#include "core/selection/kmeans.h"

namespace markerlab {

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
  // The float path (detail/kmeans_float_bound.h): the points, norms, centroids and
  // distances in float, each point's part of its margin, the points the float distances
  // cannot decide.
  bool floatPoints = false;
  std::vector<float> pointsTf, normsf, marginOfPoint, centroidsf, centroidNormsf, distancesf;
  std::vector<int> unsure;
  std::vector<char> present;
};

// kMeansFastFrom from initialRows[0, k), the buffers in `workspace`: no allocation once they
// have grown to the sizes of the run.
void kMeansFastFrom(const PointMatrix& points, const int* initialRows, int k,
                    const KMeansOptions& options, KMeansWorkspace& workspace, KMeansResult& out);

}  // namespace markerlab
