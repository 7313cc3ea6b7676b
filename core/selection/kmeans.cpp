#include "core/selection/kmeans.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <numeric>

#include "core/util/error.h"
#include "core/util/simd.h"
#include "core/util/simd_lanes.h"

namespace markerlab {

void drawDistinctInto(int n, int k, Random& random, std::vector<int>& pool) {
  pool.resize(n);
  std::iota(pool.begin(), pool.end(), 0);
  for (int i = 0; i < k; ++i) {
    const int j = i + static_cast<int>(random.below(static_cast<std::uint64_t>(n - i)));
    std::swap(pool[i], pool[j]);
  }
}

std::vector<int> drawDistinct(int n, int k, Random& random) {
  std::vector<int> pool;
  drawDistinctInto(n, k, random, pool);
  pool.resize(k);
  return pool;
}

namespace {

// The means of `assignment`, summed in point order.
void meansOf(const PointMatrix& points, const std::vector<int>& assignment, int k,
             Eigen::MatrixXd& centroids, std::vector<int>& counts) {
  centroids.setZero();
  std::fill(counts.begin(), counts.end(), 0);
  for (int i = 0; i < static_cast<int>(points.rows()); ++i) {
    centroids.row(assignment[i]) += points.row(i);
    ++counts[assignment[i]];
  }
  for (int c = 0; c < k; ++c)
    if (counts[c] > 0) centroids.row(c) /= counts[c];
}

// Empty clusters, after every mean is final: each takes over the point worst served by its
// cluster, from a cluster that keeps at least one other point, and that donor's mean
// loses the point. A point already on its centroid (distance 0: duplicate rows, k above
// the number of distinct rows) is served perfectly; moving it would only cycle, so the
// cluster stays empty. onMoved(i, donor) is told of every point that changes cluster.
template <typename OnMoved>
void reseedEmpty(const PointMatrix& points, int k, KMeansResult& r, std::vector<int>& counts,
                 double* distanceToOwn, OnMoved onMoved) {
  const int n = static_cast<int>(points.rows());
  for (int c = 0; c < k; ++c) {
    if (counts[c] > 0) continue;
    int farthest = -1;
    for (int i = 0; i < n; ++i)
      if (counts[r.assignment[i]] > 1 &&
          (farthest < 0 || distanceToOwn[i] > distanceToOwn[farthest]))
        farthest = i;
    if (farthest < 0 || !(distanceToOwn[farthest] > 0.0)) continue;
    const int donor = r.assignment[farthest];
    r.centroids.row(donor) =
        (r.centroids.row(donor) * counts[donor] - points.row(farthest)) / (counts[donor] - 1);
    --counts[donor];
    r.assignment[farthest] = c;
    counts[c] = 1;
    distanceToOwn[farthest] = 0.0;
    r.centroids.row(c) = points.row(farthest);
    onMoved(farthest, donor);
  }
}

// The means of the final assignment (a re-seed or the iteration cap can leave the centroids
// one step behind it), and per cluster the representative: the member closest to the
// cluster's mean (the poster's "cluster means correspond to the most uncorrelated features";
// a mean is not a feature, its nearest member is). A cluster without members (possible only
// at the iteration cap) has none: -1.
// meansAreCurrent: the centroids are already meansOf(assignment), bit for bit (the caller
// knows: no re-seed or iteration cap since they were last computed from their members).
void finish(const PointMatrix& points, int k, KMeansResult& r, std::vector<int>& counts,
            Eigen::VectorXd& bestDistance, bool meansAreCurrent = false) {
  if (!meansAreCurrent) meansOf(points, r.assignment, k, r.centroids, counts);
  r.representatives.assign(k, -1);
  bestDistance.setConstant(k, std::numeric_limits<double>::infinity());
  for (int i = 0; i < static_cast<int>(points.rows()); ++i) {
    const int c = r.assignment[i];
    const double d = (points.row(i) - r.centroids.row(c)).squaredNorm();
    if (d < bestDistance[c]) bestDistance[c] = d, r.representatives[c] = i;
  }
}

}  // namespace

KMeansResult kMeansFrom(const PointMatrix& points, const std::vector<int>& initialRows,
                        const KMeansOptions& options) {
  const int n = static_cast<int>(points.rows());
  const int k = static_cast<int>(initialRows.size());
  const int dims = static_cast<int>(points.cols());
  if (k < 1 || k > n) throw InputError("k-means: k must be in 1.." + std::to_string(n));
  KMeansResult r;
  r.centroids.resize(k, dims);
  for (int c = 0; c < k; ++c) r.centroids.row(c) = points.row(initialRows[c]);
  r.assignment.assign(n, -1);
  std::vector<int> counts(k);
  Eigen::VectorXd pointNorms = points.rowwise().squaredNorm();
  Eigen::MatrixXd cross(n, k);
  Eigen::VectorXd distanceToOwn(n);
  for (r.iterations = 1; r.iterations <= options.maxIterations; ++r.iterations) {
    // |x - c|^2 = |x|^2 + |c|^2 - 2 x.c, each x.c summed over the dimensions in order.
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < k; ++c) {
        double dot = 0.0;
        for (int p = 0; p < dims; ++p) dot += points(i, p) * r.centroids(c, p);
        cross(i, c) = dot;
      }
    const Eigen::VectorXd centroidNorms = r.centroids.rowwise().squaredNorm();
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      int best = 0;
      double bestDistance = std::numeric_limits<double>::infinity();
      for (int c = 0; c < k; ++c) {
        const double d = pointNorms[i] + centroidNorms[c] - 2.0 * cross(i, c);
        if (d < bestDistance) bestDistance = d, best = c;
      }
      distanceToOwn[i] = bestDistance;
      if (r.assignment[i] != best) r.assignment[i] = best, changed = true;
    }
    if (!changed) {
      r.converged = true;
      break;
    }
    meansOf(points, r.assignment, k, r.centroids, counts);
    reseedEmpty(points, k, r, counts, distanceToOwn.data(), [](int, int) {});
  }
  if (r.iterations > options.maxIterations) r.iterations = options.maxIterations;
  Eigen::VectorXd bestDistance;
  finish(points, k, r, counts, bestDistance);
  return r;
}

namespace {

using simd::Lanes;

// The distances of every point to centroids c0 and c1 (c1 < 0: c0 alone), each kMeansFrom's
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

// kMeansFrom's argmin over every cluster, 4 L points at a time: the clusters in order, a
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

using DistanceKernel = void (*)(const double*, int, int, const double*, const double*, int,
                                const double*, int, int, double*);
using ArgminKernel = void (*)(const double*, int, int, double*, int*);
using MeansKernel = void (*)(const double*, const int*, int, int, int, double*, int*, double*);

template <int Dims>
void distancesSse2(const double* pointsT, int np, int dims, const double* pointNorms,
                   const double* centroids, int stride, const double* centroidNorms, int c0, int c1,
                   double* distances) {
  centroidDistancesOf<2, Dims>(pointsT, np, dims, pointNorms, centroids, stride, centroidNorms, c0,
                               c1, distances);
}

void argminSse2(const double* distances, int np, int k, double* first, int* best) {
  argminOf<2>(distances, np, k, first, best);
}

template <int Dims>
void meansSse2(const double* points, const int* assignment, int n, int dims, int k,
               double* centroids, int* counts, double* sums) {
  meansOfRows<2, Dims>(points, assignment, n, dims, k, centroids, counts, sums);
}

// The same templates compiled for AVX2. Called only where avx2Supported().
#ifdef MARKERLAB_HAVE_AVX2_KERNELS
template <int Dims>
MARKERLAB_TARGET_AVX2 void distancesAvx2(const double* pointsT, int np, int dims,
                                         const double* pointNorms, const double* centroids,
                                         int stride, const double* centroidNorms, int c0, int c1,
                                         double* distances) {
  centroidDistancesOf<4, Dims>(pointsT, np, dims, pointNorms, centroids, stride, centroidNorms, c0,
                               c1, distances);
}

MARKERLAB_TARGET_AVX2 void argminAvx2(const double* distances, int np, int k, double* first,
                                      int* best) {
  argminOf<4>(distances, np, k, first, best);
}

// (The AVX-512 path uses these means too: a point's few dimensions fill four lanes at most.)
template <int Dims>
MARKERLAB_TARGET_AVX2 void meansAvx2(const double* points, const int* assignment, int n, int dims,
                                     int k, double* centroids, int* counts, double* sums) {
  meansOfRows<4, Dims>(points, assignment, n, dims, k, centroids, counts, sums);
}

// And for AVX-512: eight lanes, so the blocks are of 32 points (single centroid, argmin).
template <int Dims>
MARKERLAB_TARGET_AVX512 void distancesAvx512(const double* pointsT, int np, int dims,
                                             const double* pointNorms, const double* centroids,
                                             int stride, const double* centroidNorms, int c0,
                                             int c1, double* distances) {
  centroidDistancesOf<8, Dims>(pointsT, np, dims, pointNorms, centroids, stride, centroidNorms, c0,
                               c1, distances);
}

MARKERLAB_TARGET_AVX512 void argminAvx512(const double* distances, int np, int k, double* first,
                                          int* best) {
  argminOf<8>(distances, np, k, first, best);
}
#endif

// The kernel for `dims`: unrolled for the few dimensions PCA keeps (the virtual actors keep 4,
// the demo and Facial-Sing 9 to 11), the general loop beyond. The same sums either way.
template <template <int> class Kernel>
decltype(Kernel<0>::run) kernelOf(int dims) {
  switch (dims) {
    case 1:
      return Kernel<1>::run;
    case 2:
      return Kernel<2>::run;
    case 3:
      return Kernel<3>::run;
    case 4:
      return Kernel<4>::run;
    case 5:
      return Kernel<5>::run;
    case 6:
      return Kernel<6>::run;
    case 7:
      return Kernel<7>::run;
    case 8:
      return Kernel<8>::run;
    case 9:
      return Kernel<9>::run;
    case 10:
      return Kernel<10>::run;
    case 11:
      return Kernel<11>::run;
    case 12:
      return Kernel<12>::run;
    default:
      return Kernel<0>::run;
  }
}

template <int Dims>
struct Sse2Distances {
  static constexpr DistanceKernel run = distancesSse2<Dims>;
};
template <int Dims>
struct Sse2Means {
  static constexpr MeansKernel run = meansSse2<Dims>;
};
#ifdef MARKERLAB_HAVE_AVX2_KERNELS
template <int Dims>
struct Avx2Distances {
  static constexpr DistanceKernel run = distancesAvx2<Dims>;
};
template <int Dims>
struct Avx2Means {
  static constexpr MeansKernel run = meansAvx2<Dims>;
};
template <int Dims>
struct Avx512Distances {
  static constexpr DistanceKernel run = distancesAvx512<Dims>;
};
#endif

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
#ifdef MARKERLAB_HAVE_AVX2_KERNELS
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

using FloatDistanceKernel = void (*)(const float*, int, int, const float*, const float*, int,
                                     const float*, int, float*);
template <int Dims>
struct FloatDistances {
  static constexpr FloatDistanceKernel run = floatDistancesAvx512<Dims>;
};
#endif

// 2 B / (|x|^2 + max |c|^2): twice the bound above, K = 2 (q + 6), u = 2^-24, rounded up by 1 %
// (the margin is summed and converted to float).
double floatMarginScale(int dims) {
  const double K = 2.0 * (dims + 6);
  return 2.0 * K * std::ldexp(1.0, -24) * 1.01;
}

// A point's double distance to centroid c, as the distance kernels compute it:
// (|x|^2 + |c|^2) - 2 x.c, x.c summed over the dimensions in order from +0.
double doubleDistance(const PointMatrix& points, int i, double pointNorm,
                      const Eigen::MatrixXd& centroids, const Eigen::VectorXd& centroidNorms,
                      int c) {
  double a = 0.0;
  for (int p = 0; p < static_cast<int>(points.cols()); ++p) a += points(i, p) * centroids(c, p);
  return (pointNorm + centroidNorms[c]) - 2.0 * a;
}

struct Kernels {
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

Kernels kernelsFor(int dims) {
#ifdef MARKERLAB_HAVE_AVX2_KERNELS
  if (simdPath() == SimdPath::Avx512)
    return {kernelOf<Avx512Distances>(dims), argminAvx512, kernelOf<Avx2Means>(dims), 32, 0};
  if (simdPath() == SimdPath::Avx2)
    return {kernelOf<Avx2Distances>(dims), argminAvx2, kernelOf<Avx2Means>(dims), 16, 4};
#endif
  return {kernelOf<Sse2Distances>(dims), argminSse2, kernelOf<Sse2Means>(dims), 16, 4};
}

}  // namespace

void kMeansFastFrom(const PointMatrix& points, const int* initialRows, int k,
                    const KMeansOptions& options, KMeansWorkspace& ws, KMeansResult& r) {
  const int n = static_cast<int>(points.rows());
  const int dims = static_cast<int>(points.cols());
  if (k < 1 || k > n) throw InputError("k-means: k must be in 1.." + std::to_string(n));
  const Kernels kernels = kernelsFor(dims);
  const int np = (n + kernels.block - 1) / kernels.block * kernels.block;  // whole blocks
  r.centroids.resize(k, dims);
  for (int c = 0; c < k; ++c) r.centroids.row(c) = points.row(initialRows[c]);
  r.assignment.assign(n, -1);
  r.converged = false;
  ws.counts.assign(k, 0);
  ws.sums.resize(static_cast<std::size_t>(k) * dims);
  // The points transposed into blocks and their norms depend only on the points (and the
  // block size of the path): PFA clusters the same rows in every restart of the sweep, so
  // they are made again only when the points differ from the last run's, compared whole.
  const std::size_t pointBytes = sizeof(double) * static_cast<std::size_t>(n) * dims;
  if (ws.preparedPoints.rows() != n || ws.preparedPoints.cols() != dims ||
      ws.preparedBlock != kernels.block ||
      std::memcmp(ws.preparedPoints.data(), points.data(), pointBytes) != 0) {
    ws.pointNorms = points.rowwise().squaredNorm();  // as kMeansFrom computes them
    ws.pointsT.assign(static_cast<std::size_t>(dims) * np, 0.0);
    ws.norms.assign(np, 0.0);
    for (int i = 0; i < n; ++i) {
      for (int p = 0; p < dims; ++p)
        ws.pointsT[static_cast<std::size_t>(p) * np + i] = points(i, p);
      ws.norms[i] = ws.pointNorms[i];
    }
    ws.preparedPoints = points;
    ws.preparedBlock = kernels.block;
    // The float copies, for the AVX-512 path (whose blocks of 32 points are whole vectors of
    // 16 floats), where every norm is within float's range.
    const double largest = n > 0 ? ws.pointNorms.maxCoeff() : 0.0;
    ws.floatPoints = kernels.block == 32 && std::isfinite(largest) && largest <= 1e30;
    if (ws.floatPoints) {
      const double scale = floatMarginScale(dims);
      ws.pointsTf.assign(ws.pointsT.begin(), ws.pointsT.end());
      ws.normsf.assign(np, 0.0f);
      ws.marginOfPoint.assign(np, 0.0f);
      for (int i = 0; i < n; ++i) {
        ws.normsf[i] = static_cast<float>(ws.pointNorms[i]);
        ws.marginOfPoint[i] = static_cast<float>(scale * ws.pointNorms[i]);
      }
    }
  }
  const bool floatPath = ws.floatPoints;
#ifdef MARKERLAB_HAVE_AVX2_KERNELS
  const FloatDistanceKernel floatDistances = kernelOf<FloatDistances>(dims);
#endif
  if (floatPath) {
    ws.centroidsf.resize(static_cast<std::size_t>(k) * dims);
    ws.centroidNormsf.resize(k);
    ws.distancesf.resize(static_cast<std::size_t>(k) * np);
    ws.unsure.resize(np);
  } else {
    ws.distances.resize(static_cast<std::size_t>(k) * np);
  }
  ws.seen.assign(static_cast<std::size_t>(k) * dims, 0.0);
  ws.current.assign(k, 0);  // whether `seen` holds centroid c's distances: none at first
  ws.isMoved.assign(k, 0);
  bool meansCurrent = false;  // whether the centroids are meansOf(assignment), bit for bit
  ws.distanceToOwn.resize(np);
  ws.best.resize(np);
  double* first = ws.distanceToOwn.data();
  for (r.iterations = 1; r.iterations <= options.maxIterations; ++r.iterations) {
    // A centroid whose members did not change is the same mean, bit for bit, and so are its
    // distances: only the columns of centroids whose bits changed are computed again.
    ws.centroidNorms = r.centroids.rowwise().squaredNorm();  // as kMeansFrom computes them
    ws.moved.clear();
    for (int c = 0; c < k; ++c) {
      double* seen = &ws.seen[static_cast<std::size_t>(c) * dims];
      bool same = ws.current[c] != 0;
      for (int p = 0; p < dims && same; ++p) {
        const double now = r.centroids(c, p);
        same = std::memcmp(&now, seen + p, sizeof now) == 0;
      }
      if (same) continue;
      for (int p = 0; p < dims; ++p) seen[p] = r.centroids(c, p);
      ws.current[c] = 1;
      ws.moved.push_back(c);
    }
    const int movedCount = static_cast<int>(ws.moved.size());
    bool changed = false;
#ifdef MARKERLAB_HAVE_AVX2_KERNELS
    if (floatPath) {
      for (int c : ws.moved) {
        for (int p = 0; p < dims; ++p)
          ws.centroidsf[c + static_cast<std::size_t>(p) * k] =
              static_cast<float>(r.centroids(c, p));
        ws.centroidNormsf[c] = static_cast<float>(ws.centroidNorms[c]);
        floatDistances(ws.pointsTf.data(), np, dims, ws.normsf.data(), ws.centroidsf.data(), k,
                       ws.centroidNormsf.data(), c, ws.distancesf.data());
      }
      const float marginOfCentroids =
          static_cast<float>(floatMarginScale(dims) * ws.centroidNorms.maxCoeff() + 1e-30);
      const int unsure = floatArgminAvx512(ws.distancesf.data(), np, n, k, ws.marginOfPoint.data(),
                                           marginOfCentroids, ws.best.data(), ws.unsure.data());
      for (int u = 0; u < unsure; ++u) {  // decided by the double distances, as the scan does
        const int i = ws.unsure[u];
        double smallest = std::numeric_limits<double>::infinity();
        int b = 0;
        for (int c = 0; c < k; ++c) {
          const double d =
              doubleDistance(points, i, ws.pointNorms[i], r.centroids, ws.centroidNorms, c);
          if (d < smallest) smallest = d, b = c;
        }
        ws.best[i] = b;
      }
      // A cluster left without points is re-seeded from the points' double distances to their
      // own centroids (the double argmin's `first`): made only then.
      ws.present.assign(k, 0);
      for (int i = 0; i < n; ++i) ws.present[ws.best[i]] = 1;
      if (std::find(ws.present.begin(), ws.present.end(), 0) != ws.present.end())
        for (int i = 0; i < n; ++i)
          first[i] = doubleDistance(points, i, ws.pointNorms[i], r.centroids, ws.centroidNorms,
                                    ws.best[i]);
    } else
#endif
    {
      for (int e = 0; e < movedCount; e += 2)
        kernels.distances(ws.pointsT.data(), np, dims, ws.norms.data(), r.centroids.data(), k,
                          ws.centroidNorms.data(), ws.moved[e],
                          e + 1 < movedCount ? ws.moved[e + 1] : -1, ws.distances.data());
      if (kernels.fullArgminShare * movedCount > k || kernels.fullArgminShare == 0) {
        // kMeansFrom's argmin over every cluster, always exact (every column is current). On
        // SSE2 and AVX2 the vector scan of all clusters beats the scalar scan of the moved ones
        // below until fewer than a quarter of the centroids moved (measured: at half, as
        // before, PFA restarts were 4-8 % slower at k = 5 to 60); on AVX-512 always.
        kernels.argmin(ws.distances.data(), np, k, first, ws.best.data());
      } else {
        // A point whose cluster did not move keeps its distance to it, and every other
        // unmoved distance is as before: at least that one, and larger where the index is
        // lower. So the first minimum over all clusters is the first minimum of its cluster
        // and the moved ones, the same answer as a scan of all of them.
        for (int c = 0; c < k; ++c) ws.isMoved[c] = 0;
        for (int c : ws.moved) ws.isMoved[c] = 1;
        for (int i = 0; i < n; ++i) {
          const double* distances = ws.distances.data() + i;
          const int own = r.assignment[i];
          int b = 0;
          double bestDistance = std::numeric_limits<double>::infinity();
          if (own < 0 || ws.isMoved[own]) {
            for (int c = 0; c < k; ++c) {
              const double d = distances[static_cast<std::ptrdiff_t>(c) * np];
              if (d < bestDistance) bestDistance = d, b = c;
            }
          } else {
            b = own;
            bestDistance = first[i];
            for (int c : ws.moved) {
              const double d = distances[static_cast<std::ptrdiff_t>(c) * np];
              if (d < bestDistance || (d == bestDistance && c < b)) bestDistance = d, b = c;
            }
          }
          first[i] = bestDistance;
          ws.best[i] = b;
        }
      }
    }
    // Compared and copied whole (both vectorised by the library) instead of point by point.
    const std::size_t bytes = sizeof(int) * static_cast<std::size_t>(n);
    if (std::memcmp(r.assignment.data(), ws.best.data(), bytes) != 0) {
      std::memcpy(r.assignment.data(), ws.best.data(), bytes);
      changed = true;
    }
    if (!changed) {
      r.converged = true;
      break;
    }
    kernels.means(points.data(), r.assignment.data(), n, dims, k, r.centroids.data(),
                  ws.counts.data(), ws.sums.data());
    meansCurrent = true;
    // A re-seeded point's distance to its new cluster is set to 0 above, not computed: both
    // clusters are recomputed, so that the point takes the full argmin next time. The donor's
    // centroid is then reseedEmpty's update, not a sum over its members.
    reseedEmpty(points, k, r, ws.counts, first, [&](int point, int donor) {
      ws.current[donor] = 0;
      ws.current[r.assignment[point]] = 0;
      meansCurrent = false;
    });
  }
  if (r.iterations > options.maxIterations) r.iterations = options.maxIterations;
  // Converged, the centroids are the means of the final assignment unless a re-seed came
  // after them; at the iteration cap the last assignment has not been averaged.
  finish(points, k, r, ws.counts, ws.distance, r.converged && meansCurrent);
}

KMeansResult kMeansFastFrom(const PointMatrix& points, const std::vector<int>& initialRows,
                            const KMeansOptions& options) {
  KMeansWorkspace workspace;
  KMeansResult result;
  kMeansFastFrom(points, initialRows.data(), static_cast<int>(initialRows.size()), options,
                 workspace, result);
  return result;
}

KMeansResult kMeans(const PointMatrix& points, int k, Random& random,
                    const KMeansOptions& options) {
  return kMeansFrom(points, drawDistinct(static_cast<int>(points.rows()), k, random), options);
}

}  // namespace markerlab
