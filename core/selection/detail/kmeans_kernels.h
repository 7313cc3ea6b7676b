#pragma once
// Internal to core/selection: the double-precision kernels of kMeansFastFrom, each written once
// as a template on the lane count (core/util/simd_lanes.h) and on the number of dimensions,
// compiled for every SIMD path (core/util/simd_dispatch.h). They are called through function
// pointers chosen once per run: the distance kernel runs once per moved centroid.
#include <type_traits>

#include "core/util/simd.h"

namespace markerlab::detail {

// The distances of every point to centroids c0 and c1 (c1 < 0: c0 alone) into
// distances[c * np + i]: (pointsT, np, dims, pointNorms, centroids, stride, centroidNorms, c0,
// c1, distances), layouts as in kmeans_kernels.cpp.
using DistanceKernel = void (*)(const double*, int, int, const double*, const double*, int,
                                const double*, int, int, double*);
// The argmin over every cluster: (distances, np, k, first, best).
using ArgminKernel = void (*)(const double*, int, int, double*, int*);
// The means of an assignment: (points, assignment, n, dims, k, centroids, counts, sums).
using MeansKernel = void (*)(const double*, const int*, int, int, int, double*, int*, double*);

struct KMeansKernels {
  DistanceKernel distances;
  ArgminKernel argmin;
  MeansKernel means;
  int block;  // the points are padded to a multiple of this (4 L, the widest loop)
  // The vector argmin over every cluster is used while more than k / fullArgminShare of the
  // centroids moved, the scalar scan of the moved ones below that (0: the vector argmin
  // always). Measured on the virtual actors' PFA sweep: a quarter on SSE2 and AVX2; on
  // AVX-512 the vector argmin of all clusters beats the scalar scan at any share.
  int fullArgminShare;
};

// The kernels of `path` for points of `dims` dimensions.
KMeansKernels kMeansKernelsFor(SimdPath path, int dims);

// make(std::integral_constant<int, Dims>) for Dims = dims where a kernel is unrolled for it,
// for the few dimensions PCA keeps (the virtual actors keep 4, the demo and Facial-Sing 9 to
// 11), and Dims = 0 (the general loop) beyond. The same sums either way.
template <class Make>
auto forDimensions(int dims, Make make) {
  switch (dims) {
    case 1:
      return make(std::integral_constant<int, 1>{});
    case 2:
      return make(std::integral_constant<int, 2>{});
    case 3:
      return make(std::integral_constant<int, 3>{});
    case 4:
      return make(std::integral_constant<int, 4>{});
    case 5:
      return make(std::integral_constant<int, 5>{});
    case 6:
      return make(std::integral_constant<int, 6>{});
    case 7:
      return make(std::integral_constant<int, 7>{});
    case 8:
      return make(std::integral_constant<int, 8>{});
    case 9:
      return make(std::integral_constant<int, 9>{});
    case 10:
      return make(std::integral_constant<int, 10>{});
    case 11:
      return make(std::integral_constant<int, 11>{});
    case 12:
      return make(std::integral_constant<int, 12>{});
    default:
      return make(std::integral_constant<int, 0>{});
  }
}

}  // namespace markerlab::detail
