#pragma once
// Internal to core/selection: the float distances of kMeansFastFrom (every SIMD path), and the
// bound on their error that decides where they pick the same nearest centroid as the double
// distances (kmeans_float_bound.cpp).
#include "core/selection/kmeans.h"
#include "core/util/simd.h"

namespace markerlab::detail {

// Float distances of every point to centroid c into distances[c * np + i]: (pointsT, np, dims,
// pointNorms, centroids, stride, centroidNorms, c, distances), laid out as the double kernels'.
using FloatDistanceKernel = void (*)(const float*, int, int, const float*, const float*, int,
                                     const float*, int, float*);
// The nearest centroid of every point by the float distances into best, and the points whose
// second nearest is not farther by more than their margin (marginOfPoint + marginOfCentroids)
// into unsure; returns how many: (distances, np, n, k, marginOfPoint, marginOfCentroids, best,
// unsure).
using FloatArgminKernel = int (*)(const float*, int, int, int, const float*, float, int*, int*);

struct FloatKernels {
  FloatDistanceKernel distances;
  FloatArgminKernel argmin;
};

// The float kernels of `path` for points of `dims` dimensions (np a multiple of the path's
// block, kMeansKernelsFor(path, dims).block).
FloatKernels floatKernelsFor(SimdPath path, int dims);

// The margin of a point or of the centroids is floatMarginScale(dims) times its squared norm.
double floatMarginScale(int dims);

// A point's double distance to centroid c, as the distance kernels compute it:
// (|x|^2 + |c|^2) - 2 x.c, x.c summed over the dimensions in order from +0.
// (Inline: it runs k times for every point the float distances leave undecided.)
inline double doubleDistance(const PointMatrix& points, int i, double pointNorm,
                             const Eigen::MatrixXd& centroids, const Eigen::VectorXd& centroidNorms,
                             int c) {
  double a = 0.0;
  for (int p = 0; p < static_cast<int>(points.cols()); ++p) a += points(i, p) * centroids(c, p);
  return (pointNorm + centroidNorms[c]) - 2.0 * a;
}

}  // namespace markerlab::detail
