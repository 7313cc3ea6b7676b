#include "core/animation/detail/solver_kernels.h"

#include "core/util/simd_dispatch.h"

namespace markerlab::detail {

namespace {

template <int L>
[[gnu::always_inline]] inline void gradientSumsImpl(const double* h, const double* z, int n,
                                                    double* g, double* e) {
  for (int i = 0; i < n; ++i) g[i] = 0.0, e[i] = 0.0;
  for (int j = 0; j < n; ++j) {
    const double zj = z[j];
    if (zj == 0.0) continue;
    const double* column = h + static_cast<std::ptrdiff_t>(j) * n;
    addScaled<L>(g, column, zj, n);
    addAbsScaled<L>(e, column, std::abs(zj), n);
  }
}

// c(j, .) = sum over `rows` in order of B(r, j) d(r, .), from +0: addScaled's sums of
// SetWeightSolver::solve, c_j + B(r, j) d_r, a shape at a time. S shapes share each load of
// the frames' row (S accumulators of kFrameBlock lanes stay in registers).
template <int L, int S>
[[gnu::always_inline]] inline void blockRightHandSides(const double* basis,
                                                       std::ptrdiff_t basisRows, int j,
                                                       const int* rows, int rowCount,
                                                       const double* d, double* c) {
  using Vec = typename simd::Lanes<L>::Vec;
  constexpr int V = kFrameBlock / L;
  Vec acc[S][V];
#pragma GCC unroll 16
  for (int s = 0; s < S; ++s)
#pragma GCC unroll 16
    for (int v = 0; v < V; ++v) acc[s][v] = Vec{};
  const double* column = basis + static_cast<std::ptrdiff_t>(j) * basisRows;
  for (int r = 0; r < rowCount; ++r) {
    const double* dr = d + static_cast<std::ptrdiff_t>(r) * kFrameBlock;
#pragma GCC unroll 16
    for (int s = 0; s < S; ++s) {
      const double b = column[s * basisRows + rows[r]];
#pragma GCC unroll 16
      for (int v = 0; v < V; ++v) acc[s][v] = acc[s][v] + b * MARKERLAB_LOAD(L, dr + v * L);
    }
  }
#pragma GCC unroll 16
  for (int s = 0; s < S; ++s)
#pragma GCC unroll 16
    for (int v = 0; v < V; ++v)
      MARKERLAB_STORE(L, c + static_cast<std::ptrdiff_t>(j + s) * kFrameBlock + v * L) = acc[s][v];
}

template <int L>
[[gnu::always_inline]] inline void blockRightHandSidesImpl(const double* basis,
                                                           std::ptrdiff_t basisRows, int n,
                                                           const int* rows, int rowCount,
                                                           const double* d, double* c) {
  // As many accumulators as leave registers for the loads: 16 of 32 on AVX-512, 8 of 16
  // otherwise.
  constexpr int S = L == 8 ? 8 : L == 4 ? 2 : 1;
  int j = 0;
  for (; j + S <= n; j += S) blockRightHandSides<L, S>(basis, basisRows, j, rows, rowCount, d, c);
  if constexpr (S > 2)
    for (; j + 2 <= n; j += 2) blockRightHandSides<L, 2>(basis, basisRows, j, rows, rowCount, d, c);
  for (; j < n; ++j) blockRightHandSides<L, 1>(basis, basisRows, j, rows, rowCount, d, c);
}

// choleskySolveRowsImpl on every lane of c (n x kFrameBlock): U^T y = c by forwardStep's
// operations (c_k / U(k, k), then c_i - y_k U(k, i)), then U x = y by backwardSolveRows' (each
// x_i from c_i, its terms U(i, k) x_k subtracted in ascending k, divided by U(i, i)).
template <int L>
[[gnu::always_inline]] inline void blockSolveRowsImpl(const double* u, int n, double* c) {
  using Vec = typename simd::Lanes<L>::Vec;
  constexpr int V = kFrameBlock / L;
  for (int k = 0; k < n; ++k) {
    const double* uk = u + static_cast<std::ptrdiff_t>(k) * n;
    double* ck = c + static_cast<std::ptrdiff_t>(k) * kFrameBlock;
    Vec y[V];
#pragma GCC unroll 16
    for (int v = 0; v < V; ++v) {
      y[v] = MARKERLAB_LOAD(L, ck + v * L) / uk[k];
      MARKERLAB_STORE(L, ck + v * L) = y[v];
    }
    for (int i = k + 1; i < n; ++i) {
      double* ci = c + static_cast<std::ptrdiff_t>(i) * kFrameBlock;
      const double a = uk[i];
#pragma GCC unroll 16
      for (int v = 0; v < V; ++v)
        MARKERLAB_STORE(L, ci + v * L) = MARKERLAB_LOAD(L, ci + v * L) - y[v] * a;
    }
  }
  for (int i = n - 1; i >= 0; --i) {
    const double* ui = u + static_cast<std::ptrdiff_t>(i) * n;
    double* ci = c + static_cast<std::ptrdiff_t>(i) * kFrameBlock;
    Vec s[V];
#pragma GCC unroll 16
    for (int v = 0; v < V; ++v) s[v] = MARKERLAB_LOAD(L, ci + v * L);
    for (int k = i + 1; k < n; ++k) {
      const double* ck = c + static_cast<std::ptrdiff_t>(k) * kFrameBlock;
      const double a = ui[k];
#pragma GCC unroll 16
      for (int v = 0; v < V; ++v) s[v] = s[v] - a * MARKERLAB_LOAD(L, ck + v * L);
    }
#pragma GCC unroll 16
    for (int v = 0; v < V; ++v) MARKERLAB_STORE(L, ci + v * L) = s[v] / ui[i];
  }
}

struct SubtractScaled {
  using Signature = void(double*, const double*, double, int);
  template <int L>
  [[gnu::always_inline]] static void run(double* y, const double* x, double a, int n) {
    subtractScaled<L>(y, x, a, n);
  }
};
struct AddScaled {
  using Signature = void(double*, const double*, double, int);
  template <int L>
  [[gnu::always_inline]] static void run(double* y, const double* x, double a, int n) {
    addScaled<L>(y, x, a, n);
  }
};
struct GradientSums {
  using Signature = void(const double*, const double*, int, double*, double*);
  template <int L>
  [[gnu::always_inline]] static void run(const double* h, const double* z, int n, double* g,
                                         double* e) {
    gradientSumsImpl<L>(h, z, n, g, e);
  }
};
struct BlockRightHandSides {
  using Signature = void(const double*, std::ptrdiff_t, int, const int*, int, const double*,
                         double*);
  template <int L>
  [[gnu::always_inline]] static void run(const double* basis, std::ptrdiff_t basisRows, int n,
                                         const int* rows, int rowCount, const double* d,
                                         double* c) {
    blockRightHandSidesImpl<L>(basis, basisRows, n, rows, rowCount, d, c);
  }
};
struct BlockSolveRows {
  using Signature = void(const double*, int, double*);
  template <int L>
  [[gnu::always_inline]] static void run(const double* u, int n, double* c) {
    blockSolveRowsImpl<L>(u, n, c);
  }
};

}  // namespace

void subtractScaledAny(double* y, const double* x, double a, int n) {
  simd::dispatchSimd<SubtractScaled>(simdPath(), y, x, a, n);
}

void addScaledAny(double* y, const double* x, double a, int n) {
  simd::dispatchSimd<AddScaled>(simdPath(), y, x, a, n);
}

void gradientSums(const double* h, const double* z, int n, double* g, double* e) {
  simd::dispatchSimd<GradientSums>(simdPath(), h, z, n, g, e);
}

void blockRightHandSides(const double* basis, std::ptrdiff_t basisRows, int n, const int* rows,
                         int rowCount, const double* d, double* c) {
  simd::dispatchSimd<BlockRightHandSides>(simdPath(), basis, basisRows, n, rows, rowCount, d, c);
}

void blockSolveRows(const double* u, int n, double* c) {
  simd::dispatchSimd<BlockSolveRows>(simdPath(), u, n, c);
}

}  // namespace markerlab::detail
