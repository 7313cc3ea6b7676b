#include "core/selection/detail/kmeans_float_bound.h"

#include <cmath>
#include <cstddef>
#include <limits>

#include "core/selection/detail/kmeans_kernels.h"
#include "core/util/simd_lanes.h"

namespace markerlab::detail {

// Float distances, AVX-512 only (16 lanes), with an exact answer: a point's nearest centroid
// by the float distances is taken only when the second nearest is farther by more than twice
// a bound on |float distance - double distance| for that point; the double distances decide
// the others. The bound, for (|x|^2 + |c|^2) - 2 x.c with x, c, |x|^2 and |c|^2 rounded to
// float and q dimensions: every input and operation rounds by u = 2^-24 at most, so
// |df - dd| <= u (3 (|x|^2 + |c|^2) + (2 q + 6) |x| |c|) (1 + 1e-6) plus the double
// distance's own error (about 1e-16 relative), and with |x| |c| <= (|x|^2 + |c|^2) / 2 that is
// below B = K u (|x|^2 + |c|^2) for K = 2 (q + 6) (twice what is needed). |c|^2 is bounded by
// the largest centroid norm of the iteration. If the float gap exceeds 2 B, every other
// centroid's double distance is larger than the nearest one's, strictly: the same argmin as
// the double scan's, ties and all (a tie in double leaves a float gap below 2 B). Values far
// from float's range (|x|^2 > 1e30) take the double path; an absolute 1e-30 covers underflow.
// Floats have one path only, AVX-512's 16 lanes, so these kernels carry its target attribute
// themselves instead of going through simd_dispatch.h.
#ifdef MARKERLAB_HAVE_AVX2_KERNELS
namespace {

using Floats = float __attribute__((vector_size(64)));
using FloatsUnaligned = float __attribute__((vector_size(64), aligned(4), may_alias));
using Ints = int __attribute__((vector_size(64)));
#define MARKERLAB_FLOATS(p) (*reinterpret_cast<const FloatsUnaligned*>(p))
#define MARKERLAB_STORE_FLOATS(p) (*reinterpret_cast<FloatsUnaligned*>(p))

template <int Dims>
MARKERLAB_TARGET_AVX512 void floatDistancesAvx512(const float* pointsT, int np, int runtimeDims,
                                                  const float* pointNorms, const float* centroids,
                                                  int stride, const float* centroidNorms, int c,
                                                  float* distances) {
  const int dims = Dims > 0 ? Dims : runtimeDims;
  float* column = distances + static_cast<std::ptrdiff_t>(c) * np;
  const float cn = centroidNorms[c];
  for (int i = 0; i < np; i += 32) {
    Floats a0 = {}, a1 = a0;
    for (int p = 0; p < dims; ++p) {
      const float* xp = pointsT + static_cast<std::ptrdiff_t>(p) * np + i;
      const float y = centroids[c + static_cast<std::ptrdiff_t>(p) * stride];
      a0 += MARKERLAB_FLOATS(xp) * y, a1 += MARKERLAB_FLOATS(xp + 16) * y;
    }
    MARKERLAB_STORE_FLOATS(column + i) = (MARKERLAB_FLOATS(pointNorms + i) + cn) - 2.0f * a0;
    MARKERLAB_STORE_FLOATS(column + i + 16) =
        (MARKERLAB_FLOATS(pointNorms + i + 16) + cn) - 2.0f * a1;
  }
}

// The nearest centroid of every point by the float distances into best, and the points whose
// second nearest is not farther by more than their margin (marginOfPoint + marginOfCentroids)
// into unsure; returns how many.
MARKERLAB_TARGET_AVX512 int floatArgminAvx512(const float* distances, int np, int n, int k,
                                              const float* marginOfPoint, float marginOfCentroids,
                                              int* best, int* unsure) {
  int count = 0;
  for (int i = 0; i < np; i += 16) {
    const Floats inf = Floats{} + std::numeric_limits<float>::infinity();
    Floats first = inf, second = inf;
    Ints index = {};
    for (int c = 0; c < k; ++c) {
      const Floats d = MARKERLAB_FLOATS(distances + static_cast<std::ptrdiff_t>(c) * np + i);
      const Ints smaller = d < first;
      const Floats other = smaller ? first : d;
      second = other < second ? other : second;
      first = smaller ? d : first;
      index = smaller ? (Ints{} + c) : index;
    }
    const Ints sure = (second - first) > (MARKERLAB_FLOATS(marginOfPoint + i) + marginOfCentroids);
    for (int l = 0; l < 16 && i + l < n; ++l) {
      best[i + l] = index[l];
      if (!sure[l]) unsure[count++] = i + l;
    }
  }
  return count;
}

}  // namespace
#endif

bool floatKernelsBuilt() {
#ifdef MARKERLAB_HAVE_AVX2_KERNELS
  return true;
#else
  return false;
#endif
}

FloatDistanceKernel floatDistanceKernelFor(int dims) {
#ifdef MARKERLAB_HAVE_AVX2_KERNELS
  return forDimensions(
      dims, [](auto d) -> FloatDistanceKernel { return floatDistancesAvx512<decltype(d)::value>; });
#else
  (void)dims;
  return nullptr;
#endif
}

int floatArgmin(const float* distances, int np, int n, int k, const float* marginOfPoint,
                float marginOfCentroids, int* best, int* unsure) {
#ifdef MARKERLAB_HAVE_AVX2_KERNELS
  return floatArgminAvx512(distances, np, n, k, marginOfPoint, marginOfCentroids, best, unsure);
#else
  (void)distances, (void)np, (void)n, (void)k, (void)marginOfPoint, (void)marginOfCentroids;
  (void)best, (void)unsure;
  return 0;
#endif
}

// 2 B / (|x|^2 + max |c|^2): twice the bound above, K = 2 (q + 6), u = 2^-24, rounded up by 1 %
// (the margin is summed and converted to float).
double floatMarginScale(int dims) {
  const double K = 2.0 * (dims + 6);
  return 2.0 * K * std::ldexp(1.0, -24) * 1.01;
}

}  // namespace markerlab::detail
