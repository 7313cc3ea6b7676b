#include "core/selection/detail/kmeans_float_bound.h"

#include <cmath>
#include <cstddef>
#include <limits>

#include "core/selection/detail/kmeans_kernels.h"
#include "core/util/simd_dispatch.h"
#include "core/util/simd_lanes.h"

namespace markerlab::detail {

// Float distances with an exact answer: a point's nearest centroid by the float distances is
// taken only when the second nearest is farther by more than twice a bound on
// |float distance - double distance| for that point; the double distances decide the others.
// The bound, for (|x|^2 + |c|^2) - 2 x.c with x, c, |x|^2 and |c|^2 rounded to float and q
// dimensions: every input and operation rounds by u = 2^-24 at most, so
// |df - dd| <= u (3 (|x|^2 + |c|^2) + (2 q + 6) |x| |c|) (1 + 1e-6) plus the double
// distance's own error (about 1e-16 relative), and with |x| |c| <= (|x|^2 + |c|^2) / 2 that is
// below B = K u (|x|^2 + |c|^2) for K = 2 (q + 6) (twice what is needed). |c|^2 is bounded by
// the largest centroid norm of the iteration. If the float gap exceeds 2 B, every other
// centroid's double distance is larger than the nearest one's, strictly: the same argmin as
// the double scan's, ties and all (a tie in double leaves a float gap below 2 B). Values far
// from float's range (|x|^2 > 1e30) take the double path; an absolute 1e-30 covers underflow.
// The bound holds lane by lane, so every SIMD path (2 L float lanes where the double kernels
// have L) decides the same points the same way, and the answer is the double argmin on all.
namespace {

template <int L>
struct FloatLanes;
template <>
struct FloatLanes<2> {
  using Vec = float __attribute__((vector_size(16)));
  using Ints = int __attribute__((vector_size(16)));
  typedef float Unaligned __attribute__((vector_size(16), aligned(4), may_alias));
};
template <>
struct FloatLanes<4> {
  using Vec = float __attribute__((vector_size(32)));
  using Ints = int __attribute__((vector_size(32)));
  typedef float Unaligned __attribute__((vector_size(32), aligned(4), may_alias));
};
template <>
struct FloatLanes<8> {
  using Vec = float __attribute__((vector_size(64)));
  using Ints = int __attribute__((vector_size(64)));
  typedef float Unaligned __attribute__((vector_size(64), aligned(4), may_alias));
};

#define MARKERLAB_FLOATS(L, p) (*reinterpret_cast<const typename FloatLanes<L>::Unaligned*>(p))
#define MARKERLAB_STORE_FLOATS(L, p) (*reinterpret_cast<typename FloatLanes<L>::Unaligned*>(p))

// 4 L points at a time (two vectors of 2 L floats): np is a multiple of the path's block.
template <int L, int Dims>
[[gnu::always_inline]] inline void floatDistancesOf(const float* pointsT, int np, int runtimeDims,
                                                    const float* pointNorms, const float* centroids,
                                                    int stride, const float* centroidNorms, int c,
                                                    float* distances) {
  using Vec = typename FloatLanes<L>::Vec;
  constexpr int F = 2 * L;
  const int dims = Dims > 0 ? Dims : runtimeDims;
  float* column = distances + static_cast<std::ptrdiff_t>(c) * np;
  const float cn = centroidNorms[c];
  for (int i = 0; i < np; i += 2 * F) {
    Vec a0 = {}, a1 = a0;
    for (int p = 0; p < dims; ++p) {
      const float* xp = pointsT + static_cast<std::ptrdiff_t>(p) * np + i;
      const float y = centroids[c + static_cast<std::ptrdiff_t>(p) * stride];
      a0 += MARKERLAB_FLOATS(L, xp) * y, a1 += MARKERLAB_FLOATS(L, xp + F) * y;
    }
    MARKERLAB_STORE_FLOATS(L, column + i) = (MARKERLAB_FLOATS(L, pointNorms + i) + cn) - 2.0f * a0;
    MARKERLAB_STORE_FLOATS(L, column + i + F) =
        (MARKERLAB_FLOATS(L, pointNorms + i + F) + cn) - 2.0f * a1;
  }
}

// The smallest two of the distances in `first`/`second` so far and `d`, and the index of the
// smallest. (By reference: a vector passed by value from code without the path's target
// attribute would change the ABI, which clang warns of even where it is inlined.)
template <class Vec, class Ints>
[[gnu::always_inline]] inline void keepSmallestTwo(const Vec& d, const Ints& c, Vec& first,
                                                   Vec& second, Ints& index) {
  const Ints smaller = d < first;
  const Vec other = smaller ? first : d;
  second = other < second ? other : second;
  first = smaller ? d : first;
  index = smaller ? c : index;
}

// The nearest centroid of every point by the float distances into best, and the points whose
// second nearest is not farther by more than their margin (marginOfPoint + marginOfCentroids)
// into unsure; returns how many. Four chains at a time (two vectors of points, the clusters
// split into even and odd), which the compare-and-blend latency would otherwise serialise;
// the smallest two of a point's distances are the same values in any order, and a point whose
// two smallest are within its margin is decided by the double distances, so which index a float
// tie keeps does not matter.
template <int L>
[[gnu::always_inline]] inline int floatArgminOf(const float* distances, int np, int n, int k,
                                                const float* marginOfPoint, float marginOfCentroids,
                                                int* best, int* unsure) {
  using Vec = typename FloatLanes<L>::Vec;
  using Ints = typename FloatLanes<L>::Ints;
  constexpr int F = 2 * L;
  int count = 0;
  const Vec inf = Vec{} + std::numeric_limits<float>::infinity();
  for (int i = 0; i < np; i += 2 * F) {
    Vec first[2][2] = {{inf, inf}, {inf, inf}}, second[2][2] = {{inf, inf}, {inf, inf}};
    Ints index[2][2] = {};
    int c = 0;
    for (; c + 1 < k; c += 2)
      for (int h = 0; h < 2; ++h) {
        const float* column = distances + static_cast<std::ptrdiff_t>(c + h) * np + i;
        const Ints cc = Ints{} + (c + h);
        for (int t = 0; t < 2; ++t) {
          const Vec d = MARKERLAB_FLOATS(L, column + F * t);
          keepSmallestTwo(d, cc, first[t][h], second[t][h], index[t][h]);
        }
      }
    if (c < k) {
      const float* column = distances + static_cast<std::ptrdiff_t>(c) * np + i;
      const Ints cc = Ints{} + c;
      for (int t = 0; t < 2; ++t) {
        const Vec d = MARKERLAB_FLOATS(L, column + F * t);
        keepSmallestTwo(d, cc, first[t][0], second[t][0], index[t][0]);
      }
    }
    for (int t = 0; t < 2; ++t) {
      // The two chains' smallest two: the smaller first, and the smaller of the larger first
      // and the two seconds.
      const Ints oddSmaller = first[t][1] < first[t][0];
      const Vec smallest = oddSmaller ? first[t][1] : first[t][0];
      const Vec larger = oddSmaller ? first[t][0] : first[t][1];
      Vec next = second[t][0] < second[t][1] ? second[t][0] : second[t][1];
      next = larger < next ? larger : next;
      const Ints nearest = oddSmaller ? index[t][1] : index[t][0];
      const Ints sure =
          (next - smallest) > (MARKERLAB_FLOATS(L, marginOfPoint + i + F * t) + marginOfCentroids);
      for (int l = 0; l < F && i + F * t + l < n; ++l) {
        best[i + F * t + l] = nearest[l];
        if (!sure[l]) unsure[count++] = i + F * t + l;
      }
    }
  }
  return count;
}

#undef MARKERLAB_FLOATS
#undef MARKERLAB_STORE_FLOATS

template <int Dims>
struct FloatDistances {
  using Signature = void(const float*, int, int, const float*, const float*, int, const float*, int,
                         float*);
  template <int L>
  [[gnu::always_inline]] static void run(const float* pointsT, int np, int dims,
                                         const float* pointNorms, const float* centroids,
                                         int stride, const float* centroidNorms, int c,
                                         float* distances) {
    floatDistancesOf<L, Dims>(pointsT, np, dims, pointNorms, centroids, stride, centroidNorms, c,
                              distances);
  }
};

struct FloatArgmin {
  using Signature = int(const float*, int, int, int, const float*, float, int*, int*);
  template <int L>
  [[gnu::always_inline]] static int run(const float* distances, int np, int n, int k,
                                        const float* marginOfPoint, float marginOfCentroids,
                                        int* best, int* unsure) {
    return floatArgminOf<L>(distances, np, n, k, marginOfPoint, marginOfCentroids, best, unsure);
  }
};

}  // namespace

FloatKernels floatKernelsFor(SimdPath path, int dims) {
  FloatKernels kernels;
  kernels.distances = forDimensions(dims, [&](auto d) {
    return simd::SimdEntryPoints<FloatDistances<decltype(d)::value>>::forPath(path);
  });
  kernels.argmin = simd::SimdEntryPoints<FloatArgmin>::forPath(path);
  return kernels;
}

// 2 B / (|x|^2 + max |c|^2): twice the bound above, K = 2 (q + 6), u = 2^-24, rounded up by 1 %
// (the margin is summed and converted to float).
double floatMarginScale(int dims) {
  const double K = 2.0 * (dims + 6);
  return 2.0 * K * std::ldexp(1.0, -24) * 1.01;
}

}  // namespace markerlab::detail
