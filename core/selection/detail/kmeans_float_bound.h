#pragma once
// Internal to core/selection: the float distances of the AVX-512 path of kMeansFastFrom, and
// the bound on their error that decides where they pick the same nearest centroid as the
// double distances (kmeans_float_bound.cpp).
#include "core/selection/kmeans.h"

namespace markerlab::detail {

// Whether this build has the float kernels (x86-64 with GCC or Clang).
bool floatKernelsBuilt();

// Float distances of every point to centroid c into distances[c * np + i]: (pointsT, np, dims,
// pointNorms, centroids, stride, centroidNorms, c, distances), laid out as the double kernels'.
using FloatDistanceKernel = void (*)(const float*, int, int, const float*, const float*, int,
                                     const float*, int, float*);
// The kernel for `dims` (AVX-512 only; null where not built).
FloatDistanceKernel floatDistanceKernelFor(int dims);

// The nearest centroid of every point by the float distances into best, and the points whose
// second nearest is not farther by more than their margin (marginOfPoint + marginOfCentroids)
// into unsure; returns how many. AVX-512 only.
int floatArgmin(const float* distances, int np, int n, int k, const float* marginOfPoint,
                float marginOfCentroids, int* best, int* unsure);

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
