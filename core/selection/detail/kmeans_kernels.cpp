#include "core/selection/detail/kmeans_kernels.h"

#include <algorithm>
#include <cstddef>
#include <limits>

#include "core/util/simd_dispatch.h"
#include "core/util/simd_lanes.h"

namespace markerlab::detail {

namespace {

using simd::Lanes;

// The distances of every point to centroids c0 and c1 (c1 < 0: c0 alone), each
// (|x|^2 + |c|^2) - 2 x.c with x.c summed over the dimensions in order, 4 L points at a time:
// the lanes are points, so the sums are independent and keep the adder busy.
// pointsT: dims x np, the points transposed (np a multiple of 4 L, zeros past the last point).
// centroids: column-major, centroid c's dimension p at centroids[c + p * stride].
// Dims > 0: the number of dimensions known at compile time (the loops unrolled), else `dims`.
template <int L, int Dims>
[[gnu::always_inline]] inline void centroidDistancesOf(const double* pointsT, int np,
                                                       int runtimeDims, const double* pointNorms,
                                                       const double* centroids, int stride,
                                                       const double* centroidNorms, int c0, int c1,
                                                       double* distances) {
  using Vec = typename Lanes<L>::Vec;
  const int dims = Dims > 0 ? Dims : runtimeDims;
  double* column0 = distances + static_cast<std::ptrdiff_t>(c0) * np;
  if (c1 < 0) {
    for (int i = 0; i < np; i += 4 * L) {
      Vec a0 = {}, a1 = a0, a2 = a0, a3 = a0;
      for (int p = 0; p < dims; ++p) {
        const double* xp = pointsT + static_cast<std::ptrdiff_t>(p) * np + i;
        const double y = centroids[c0 + static_cast<std::ptrdiff_t>(p) * stride];
        a0 += MARKERLAB_LOAD(L, xp) * y, a1 += MARKERLAB_LOAD(L, xp + L) * y;
        a2 += MARKERLAB_LOAD(L, xp + 2 * L) * y, a3 += MARKERLAB_LOAD(L, xp + 3 * L) * y;
      }
      const double cn = centroidNorms[c0];
      const double* pn = pointNorms + i;
      MARKERLAB_STORE(L, column0 + i) = (MARKERLAB_LOAD(L, pn) + cn) - 2.0 * a0;
      MARKERLAB_STORE(L, column0 + i + L) = (MARKERLAB_LOAD(L, pn + L) + cn) - 2.0 * a1;
      MARKERLAB_STORE(L, column0 + i + 2 * L) = (MARKERLAB_LOAD(L, pn + 2 * L) + cn) - 2.0 * a2;
      MARKERLAB_STORE(L, column0 + i + 3 * L) = (MARKERLAB_LOAD(L, pn + 3 * L) + cn) - 2.0 * a3;
    }
    return;
  }
  double* column1 = distances + static_cast<std::ptrdiff_t>(c1) * np;
  for (int i = 0; i < np; i += 2 * L) {
    Vec a0 = {}, a1 = a0, b0 = a0, b1 = a0;
    for (int p = 0; p < dims; ++p) {
      const double* xp = pointsT + static_cast<std::ptrdiff_t>(p) * np + i;
      const Vec x0 = MARKERLAB_LOAD(L, xp), x1 = MARKERLAB_LOAD(L, xp + L);
      const double y = centroids[c0 + static_cast<std::ptrdiff_t>(p) * stride];
      const double z = centroids[c1 + static_cast<std::ptrdiff_t>(p) * stride];
      a0 += x0 * y, a1 += x1 * y;
      b0 += x0 * z, b1 += x1 * z;
    }
    const Vec n0 = MARKERLAB_LOAD(L, pointNorms + i), n1 = MARKERLAB_LOAD(L, pointNorms + i + L);
    MARKERLAB_STORE(L, column0 + i) = (n0 + centroidNorms[c0]) - 2.0 * a0;
    MARKERLAB_STORE(L, column0 + i + L) = (n1 + centroidNorms[c0]) - 2.0 * a1;
    MARKERLAB_STORE(L, column1 + i) = (n0 + centroidNorms[c1]) - 2.0 * b0;
    MARKERLAB_STORE(L, column1 + i + L) = (n1 + centroidNorms[c1]) - 2.0 * b1;
  }
}

// The argmin over every cluster, 4 L points at a time: the clusters in order, a
// strictly smaller distance wins (ties to the lowest cluster index). Writes each point's
// smallest distance to `first` and its cluster to `best` (np entries each).
template <int L>
[[gnu::always_inline]] inline void argminOf(const double* distances, int np, int k, double* first,
                                            int* best) {
  using Vec = typename Lanes<L>::Vec;
  using Mask = typename Lanes<L>::Mask;
  for (int i = 0; i < np; i += 4 * L) {
    const Vec inf = Vec{} + std::numeric_limits<double>::infinity();
    Vec smallest[4] = {inf, inf, inf, inf};
    Mask index[4] = {};
    for (int c = 0; c < k; ++c) {
      const double* column = distances + static_cast<std::ptrdiff_t>(c) * np + i;
      const Mask cc = Mask{} + static_cast<long long>(c);
      for (int t = 0; t < 4; ++t) {
        const Vec d = MARKERLAB_LOAD(L, column + L * t);
        const Mask smaller = d < smallest[t];
        smallest[t] = smaller ? d : smallest[t];
        index[t] = smaller ? cc : index[t];
      }
    }
    for (int t = 0; t < 4; ++t) {
      MARKERLAB_STORE(L, first + i + L * t) = smallest[t];
      for (int l = 0; l < L; ++l) best[i + L * t + l] = static_cast<int>(index[t][l]);
    }
  }
}

// meansOf's numbers: each cluster's sums from +0 over its points in point order, then divided
// by the count (a cluster without points keeps the +0 sums), L dimensions of a point at a
// time: every element still gets its own additions in the same order and one division.
// points: n x dims, row-major; centroids: k x dims, column-major (Eigen's MatrixXd).
template <int L, int Dims>
[[gnu::always_inline]] inline void meansOfRows(const double* points, const int* assignment, int n,
                                               int runtimeDims, int k, double* centroids,
                                               int* counts, double* sums) {
  using Vec = typename Lanes<L>::Vec;
  const int dims = Dims > 0 ? Dims : runtimeDims;
  std::fill_n(sums, static_cast<std::ptrdiff_t>(k) * dims, 0.0);
  std::fill_n(counts, k, 0);
  for (int i = 0; i < n; ++i) {
    double* sum = sums + static_cast<std::ptrdiff_t>(assignment[i]) * dims;
    const double* x = points + static_cast<std::ptrdiff_t>(i) * dims;
    int p = 0;
    for (; p + L <= dims; p += L)
      MARKERLAB_STORE(L, sum + p) = MARKERLAB_LOAD(L, sum + p) + MARKERLAB_LOAD(L, x + p);
    for (; p < dims; ++p) sum[p] += x[p];
    ++counts[assignment[i]];
  }
  for (int c = 0; c < k; ++c) {
    const double* sum = sums + static_cast<std::ptrdiff_t>(c) * dims;
    double* centroid = centroids + c;
    if (counts[c] == 0) {
      for (int p = 0; p < dims; ++p) centroid[static_cast<std::ptrdiff_t>(p) * k] = sum[p];
      continue;
    }
    const double count = counts[c];
    int p = 0;
    for (; p + L <= dims; p += L) {
      const Vec mean = MARKERLAB_LOAD(L, sum + p) / count;
      for (int l = 0; l < L; ++l) centroid[static_cast<std::ptrdiff_t>(p + l) * k] = mean[l];
    }
    for (; p < dims; ++p) centroid[static_cast<std::ptrdiff_t>(p) * k] = sum[p] / count;
  }
}

template <int Dims>
struct Distances {
  using Signature = void(const double*, int, int, const double*, const double*, int, const double*,
                         int, int, double*);
  template <int L>
  [[gnu::always_inline]] static void run(const double* pointsT, int np, int dims,
                                         const double* pointNorms, const double* centroids,
                                         int stride, const double* centroidNorms, int c0, int c1,
                                         double* distances) {
    centroidDistancesOf<L, Dims>(pointsT, np, dims, pointNorms, centroids, stride, centroidNorms,
                                 c0, c1, distances);
  }
};

struct Argmin {
  using Signature = void(const double*, int, int, double*, int*);
  template <int L>
  [[gnu::always_inline]] static void run(const double* distances, int np, int k, double* first,
                                         int* best) {
    argminOf<L>(distances, np, k, first, best);
  }
};

template <int Dims>
struct Means {
  using Signature = void(const double*, const int*, int, int, int, double*, int*, double*);
  template <int L>
  [[gnu::always_inline]] static void run(const double* points, const int* assignment, int n,
                                         int dims, int k, double* centroids, int* counts,
                                         double* sums) {
    meansOfRows<L, Dims>(points, assignment, n, dims, k, centroids, counts, sums);
  }
};

}  // namespace

KMeansKernels kMeansKernelsFor(SimdPath path, int dims) {
  KMeansKernels kernels;
  kernels.distances = forDimensions(dims, [&](auto d) {
    return simd::SimdEntryPoints<Distances<decltype(d)::value>>::forPath(path);
  });
  kernels.argmin = simd::SimdEntryPoints<Argmin>::forPath(path);
  // The AVX-512 path takes the AVX2 means: a point's few dimensions fill four lanes at most.
  kernels.means = forDimensions(dims, [&](auto d) {
    return simd::SimdEntryPoints<Means<decltype(d)::value>>::forPath(
        std::min(path, SimdPath::Avx2));
  });
  kernels.block = path == SimdPath::Avx512 ? 32 : 16;
  kernels.fullArgminShare = path == SimdPath::Avx512 ? 0 : 4;
  return kernels;
}

}  // namespace markerlab::detail
