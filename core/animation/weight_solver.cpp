#include "core/animation/weight_solver.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>

#include "core/util/error.h"
#include "core/util/simd.h"
#include "core/util/simd_lanes.h"

namespace markerlab {

std::string toString(SolverMode mode) {
  switch (mode) {
    case SolverMode::Unconstrained:
      return "none";
    case SolverMode::NonNegative:
      return "nonneg";
    case SolverMode::Bounded:
      return "bounded";
  }
  return "bounded";
}

SolverMode parseSolverMode(const std::string& text) {
  if (text == "bounded") return SolverMode::Bounded;
  if (text == "nonneg") return SolverMode::NonNegative;
  if (text == "none") return SolverMode::Unconstrained;
  throw InputError("unknown solver '" + text + "' (expected bounded, nonneg or none)");
}

// The factor is kept as U = L^T in the upper triangle: every inner product then runs down
// two contiguous columns of the column-major storage.
bool choleskyInPlace(Eigen::MatrixXd& a, int n) {
  for (int j = 0; j < n; ++j) {
    const double* uj = &a(0, j);
    double d = a(j, j);
    for (int k = 0; k < j; ++k) d -= uj[k] * uj[k];
    if (!(d > 0.0)) return false;
    d = std::sqrt(d);
    a(j, j) = d;
    for (int i = j + 1; i < n; ++i) {
      const double* ui = &a(0, i);
      double s = a(j, i);
      for (int k = 0; k < j; ++k) s -= uj[k] * ui[k];
      a(j, i) = s / d;
    }
  }
  return true;
}

void choleskySolveInPlace(const Eigen::MatrixXd& factor, int n, double* b) {
  // U^T y = b, then U x = y.
  for (int i = 0; i < n; ++i) {
    const double* ui = &factor(0, i);
    double s = b[i];
    for (int k = 0; k < i; ++k) s -= ui[k] * b[k];
    b[i] = s / ui[i];
  }
  for (int i = n - 1; i >= 0; --i) {
    double s = b[i];
    for (int k = i + 1; k < n; ++k) s -= factor(i, k) * b[k];
    b[i] = s / factor(i, i);
  }
}

namespace {

// The element-wise kernels of the solver, L lanes at a time and the rest one by one: every
// element gets one multiply and one add or subtract, rounded as Eigen's scalar and SSE2
// packet expressions they replace (y - a x, y + x a, y + |x| a; no FMA anywhere).
// On eight lanes a row of the solver (about 27 free variables, 50 shapes) would leave a long
// scalar tail, so from eight elements on the tail is one more vector: the last eight lanes,
// computed from their values on entry and stored after the loop. The lanes that the loop
// covers as well get the same operation on the same values, so the same bits twice. Shorter
// rows take the four-lane kernel. (y and x never overlap.)
template <int L>
[[gnu::always_inline]] inline void subtractScaled(double* y, const double* x, double a, int n) {
  if constexpr (L == 8) {
    if (n < 8) return subtractScaled<4>(y, x, a, n);
    const auto last = MARKERLAB_LOAD(8, y + n - 8) - a * MARKERLAB_LOAD(8, x + n - 8);
    for (int i = 0; i + 8 <= n; i += 8)
      MARKERLAB_STORE(8, y + i) = MARKERLAB_LOAD(8, y + i) - a * MARKERLAB_LOAD(8, x + i);
    MARKERLAB_STORE(8, y + n - 8) = last;
    return;
  }
  int i = 0;
  for (; i + L <= n; i += L)
    MARKERLAB_STORE(L, y + i) = MARKERLAB_LOAD(L, y + i) - a * MARKERLAB_LOAD(L, x + i);
  for (; i < n; ++i) y[i] -= a * x[i];
}

template <int L>
[[gnu::always_inline]] inline void addScaled(double* y, const double* x, double a, int n) {
  if constexpr (L == 8) {
    if (n < 8) return addScaled<4>(y, x, a, n);
    const auto last = MARKERLAB_LOAD(8, y + n - 8) + MARKERLAB_LOAD(8, x + n - 8) * a;
    for (int i = 0; i + 8 <= n; i += 8)
      MARKERLAB_STORE(8, y + i) = MARKERLAB_LOAD(8, y + i) + MARKERLAB_LOAD(8, x + i) * a;
    MARKERLAB_STORE(8, y + n - 8) = last;
    return;
  }
  int i = 0;
  for (; i + L <= n; i += L)
    MARKERLAB_STORE(L, y + i) = MARKERLAB_LOAD(L, y + i) + MARKERLAB_LOAD(L, x + i) * a;
  for (; i < n; ++i) y[i] += x[i] * a;
}

// y /= a: a division is correctly rounded, so each lane is the scalar quotient.
template <int L>
[[gnu::always_inline]] inline void divideBy(double* y, double a, int n) {
  if constexpr (L == 8) {
    if (n < 8) return divideBy<4>(y, a, n);
    const auto last = MARKERLAB_LOAD(8, y + n - 8) / a;
    for (int i = 0; i + 8 <= n; i += 8) MARKERLAB_STORE(8, y + i) = MARKERLAB_LOAD(8, y + i) / a;
    MARKERLAB_STORE(8, y + n - 8) = last;
    return;
  }
  int i = 0;
  for (; i + L <= n; i += L) MARKERLAB_STORE(L, y + i) = MARKERLAB_LOAD(L, y + i) / a;
  for (; i < n; ++i) y[i] /= a;
}

// y += |x| a (a >= 0): the absolute value by clearing the sign bit, as std::abs.
template <int L>
[[gnu::always_inline]] inline void addAbsScaled(double* y, const double* x, double a, int n) {
  using Vec = typename simd::Lanes<L>::Vec;
  using Mask = typename simd::Lanes<L>::Mask;
  const Mask magnitude = Mask{} + 0x7fffffffffffffffLL;
  // y_i + |x_i| a for the L elements at i, into out (vectors are not passed by value: their
  // calling convention differs between the paths).
  auto step = [&](int i, double* out) {
    Vec v = MARKERLAB_LOAD(L, x + i);
    Mask bits;
    std::memcpy(&bits, &v, sizeof v);
    bits &= magnitude;
    std::memcpy(&v, &bits, sizeof v);
    MARKERLAB_STORE(L, out) = MARKERLAB_LOAD(L, y + i) + v * a;
  };
  if constexpr (L == 8) {
    if (n < 8) return addAbsScaled<4>(y, x, a, n);
    double last[8];
    step(n - 8, last);
    for (int i = 0; i + 8 <= n; i += 8) step(i, y + i);
    std::memcpy(y + n - 8, last, sizeof last);
    return;
  }
  int i = 0;
  for (; i + L <= n; i += L) step(i, y + i);
  for (; i < n; ++i) y[i] += std::abs(x[i]) * a;
}

// The factor as rows of U: u[k * n + i] = U(k, i) for i >= k. Row k of U is then contiguous,
// and choleskyInPlace's sums can run across i instead of along k: every entry still receives
// its terms one at a time in the order k = 0, 1, ..., so it is rounded exactly as there, but
// the entries of a row are independent and go through the vector unit L at a time.
// U^T y = b in place: y_k = (b_k - sum_{l<k} U(l, k) y_l) / U(k, k), the terms of each b_i
// subtracted in the order l = 0, 1, ... as in choleskySolveInPlace, as soon as y_l is known.
// Row k of U is all it reads, so it can run as soon as that row is final.
template <int L>
[[gnu::always_inline]] inline void forwardStep(const double* uk, int k, int n, double* b) {
  b[k] /= uk[k];
  subtractScaled<L>(b + k + 1, uk + k + 1, b[k], n - k - 1);
}

// With b (not null), the forward solve U^T y = b runs along: step k right after row k of U
// is made, the same operations on b in the same order as choleskySolveRowsImpl's, so that
// its dependency chain overlaps the factorisation's work.
template <int L>
[[gnu::always_inline]] inline bool choleskyRowsImpl(const Eigen::MatrixXd& a, const int* indices,
                                                    int n, double* u, double* b) {
  for (int j = 0; j < n; ++j) {
    double* uj = u + static_cast<std::ptrdiff_t>(j) * n;
    // The upper triangle, as choleskyInPlace reads it (a need not be exactly symmetric).
    for (int i = j; i < n; ++i) uj[i] = a(indices[j], indices[i]);
  }
  for (int k = 0; k < n; ++k) {
    double* uk = u + static_cast<std::ptrdiff_t>(k) * n;
    // uk holds A(k, .) minus the terms of rows 0..k-1: choleskyInPlace's d and s.
    const double d = uk[k];
    if (!(d > 0.0)) return false;
    const double root = std::sqrt(d);
    uk[k] = root;
    divideBy<L>(uk + k + 1, root, n - k - 1);
    if (b) forwardStep<L>(uk, k, n, b);
    for (int j = k + 1; j < n; ++j)
      subtractScaled<L>(u + static_cast<std::ptrdiff_t>(j) * n + j, uk + j, uk[j], n - j);
  }
  return true;
}

// U x = y: x_i = (y_i - sum_{k>i} U(i, k) x_k) / U(i, i), along row i as there.
inline void backwardSolveRows(const double* u, int n, double* b) {
  for (int i = n - 1; i >= 0; --i) {
    const double* ui = u + static_cast<std::ptrdiff_t>(i) * n;
    double s = b[i];
    for (int k = i + 1; k < n; ++k) s -= ui[k] * b[k];
    b[i] = s / ui[i];
  }
}

template <int L>
[[gnu::always_inline]] inline void choleskySolveRowsImpl(const double* u, int n, double* b) {
  for (int k = 0; k < n; ++k) forwardStep<L>(u + static_cast<std::ptrdiff_t>(k) * n, k, n, b);
  backwardSolveRows(u, n, b);
}

// g = sum_j H(., j) z_j and e = sum_j |H(., j)| |z_j| over the j with z_j != 0, column by
// column across the rows (H column-major, n x n), g and e from +0.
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

bool choleskyRowsSse2(const Eigen::MatrixXd& a, const int* indices, int n, double* u, double* b) {
  return choleskyRowsImpl<2>(a, indices, n, u, b);
}
void choleskySolveRowsSse2(const double* u, int n, double* b) {
  choleskySolveRowsImpl<2>(u, n, b);
}
void gradientSumsSse2(const double* h, const double* z, int n, double* g, double* e) {
  gradientSumsImpl<2>(h, z, n, g, e);
}
void subtractScaledSse2(double* y, const double* x, double a, int n) {
  subtractScaled<2>(y, x, a, n);
}
void addScaledSse2(double* y, const double* x, double a, int n) {
  addScaled<2>(y, x, a, n);
}

#ifdef MARKERLAB_HAVE_AVX2_KERNELS
MARKERLAB_TARGET_AVX2 bool choleskyRowsAvx2(const Eigen::MatrixXd& a, const int* indices, int n,
                                            double* u, double* b) {
  return choleskyRowsImpl<4>(a, indices, n, u, b);
}
MARKERLAB_TARGET_AVX2 void choleskySolveRowsAvx2(const double* u, int n, double* b) {
  choleskySolveRowsImpl<4>(u, n, b);
}
MARKERLAB_TARGET_AVX2 void gradientSumsAvx2(const double* h, const double* z, int n, double* g,
                                            double* e) {
  gradientSumsImpl<4>(h, z, n, g, e);
}
MARKERLAB_TARGET_AVX2 void subtractScaledAvx2(double* y, const double* x, double a, int n) {
  subtractScaled<4>(y, x, a, n);
}
MARKERLAB_TARGET_AVX2 void addScaledAvx2(double* y, const double* x, double a, int n) {
  addScaled<4>(y, x, a, n);
}
MARKERLAB_TARGET_AVX512 bool choleskyRowsAvx512(const Eigen::MatrixXd& a, const int* indices, int n,
                                                double* u, double* b) {
  return choleskyRowsImpl<8>(a, indices, n, u, b);
}
MARKERLAB_TARGET_AVX512 void choleskySolveRowsAvx512(const double* u, int n, double* b) {
  choleskySolveRowsImpl<8>(u, n, b);
}
MARKERLAB_TARGET_AVX512 void gradientSumsAvx512(const double* h, const double* z, int n, double* g,
                                                double* e) {
  gradientSumsImpl<8>(h, z, n, g, e);
}
MARKERLAB_TARGET_AVX512 void subtractScaledAvx512(double* y, const double* x, double a, int n) {
  subtractScaled<8>(y, x, a, n);
}
MARKERLAB_TARGET_AVX512 void addScaledAvx512(double* y, const double* x, double a, int n) {
  addScaled<8>(y, x, a, n);
}
#endif

// Frames solved together (SetWeightSolver::solveFrames): B_S^T d of kFrameBlock frames at a
// time, and in mode none the triangular solves too, with the frames as the vector lanes.
// Each lane does what the one-frame kernels do for its frame, the same operations in the same
// order, so it gets the same bits; what changes is that the frames' independent chains fill
// the vector unit (the backward solve of one frame is a chain of about n^2 / 2 dependent
// subtractions) and no vector has a tail. Blocks are kFrameBlock x (rows or shapes), a
// frame's value of row r at r * kFrameBlock + lane.
constexpr int kFrameBlock = 16;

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

void blockRightHandSidesSse2(const double* basis, std::ptrdiff_t basisRows, int n, const int* rows,
                             int rowCount, const double* d, double* c) {
  blockRightHandSidesImpl<2>(basis, basisRows, n, rows, rowCount, d, c);
}
void blockSolveRowsSse2(const double* u, int n, double* c) {
  blockSolveRowsImpl<2>(u, n, c);
}
#ifdef MARKERLAB_HAVE_AVX2_KERNELS
MARKERLAB_TARGET_AVX2 void blockRightHandSidesAvx2(const double* basis, std::ptrdiff_t basisRows,
                                                   int n, const int* rows, int rowCount,
                                                   const double* d, double* c) {
  blockRightHandSidesImpl<4>(basis, basisRows, n, rows, rowCount, d, c);
}
MARKERLAB_TARGET_AVX2 void blockSolveRowsAvx2(const double* u, int n, double* c) {
  blockSolveRowsImpl<4>(u, n, c);
}
MARKERLAB_TARGET_AVX512 void blockRightHandSidesAvx512(const double* basis,
                                                       std::ptrdiff_t basisRows, int n,
                                                       const int* rows, int rowCount,
                                                       const double* d, double* c) {
  blockRightHandSidesImpl<8>(basis, basisRows, n, rows, rowCount, d, c);
}
MARKERLAB_TARGET_AVX512 void blockSolveRowsAvx512(const double* u, int n, double* c) {
  blockSolveRowsImpl<8>(u, n, c);
}
#endif

void blockRightHandSides(const double* basis, std::ptrdiff_t basisRows, int n, const int* rows,
                         int rowCount, const double* d, double* c) {
#ifdef MARKERLAB_HAVE_AVX2_KERNELS
  if (simdPath() == SimdPath::Avx512)
    return blockRightHandSidesAvx512(basis, basisRows, n, rows, rowCount, d, c);
  if (simdPath() == SimdPath::Avx2)
    return blockRightHandSidesAvx2(basis, basisRows, n, rows, rowCount, d, c);
#endif
  blockRightHandSidesSse2(basis, basisRows, n, rows, rowCount, d, c);
}

void blockSolveRows(const double* u, int n, double* c) {
#ifdef MARKERLAB_HAVE_AVX2_KERNELS
  if (simdPath() == SimdPath::Avx512) return blockSolveRowsAvx512(u, n, c);
  if (simdPath() == SimdPath::Avx2) return blockSolveRowsAvx2(u, n, c);
#endif
  blockSolveRowsSse2(u, n, c);
}

bool useAvx512() {
#ifdef MARKERLAB_HAVE_AVX2_KERNELS
  return simdPath() == SimdPath::Avx512;
#else
  return false;
#endif
}
bool useAvx2() {
#ifdef MARKERLAB_HAVE_AVX2_KERNELS
  return simdPath() == SimdPath::Avx2;
#else
  return false;
#endif
}

// choleskyRowsOf, and with b (not null) the forward half of choleskySolveRows on b.
bool choleskyRowsForward(const Eigen::MatrixXd& a, const int* indices, int n, double* u,
                         double* b) {
#ifdef MARKERLAB_HAVE_AVX2_KERNELS
  if (useAvx512()) return choleskyRowsAvx512(a, indices, n, u, b);
  if (useAvx2()) return choleskyRowsAvx2(a, indices, n, u, b);
#endif
  return choleskyRowsSse2(a, indices, n, u, b);
}

}  // namespace

bool choleskyRowsOf(const Eigen::MatrixXd& a, const int* indices, int n, double* u) {
  return choleskyRowsForward(a, indices, n, u, nullptr);
}

void choleskySolveRows(const double* u, int n, double* b) {
#ifdef MARKERLAB_HAVE_AVX2_KERNELS
  if (useAvx512()) return choleskySolveRowsAvx512(u, n, b);
  if (useAvx2()) return choleskySolveRowsAvx2(u, n, b);
#endif
  choleskySolveRowsSse2(u, n, b);
}

namespace {

void gradientSums(const double* h, const double* z, int n, double* g, double* e) {
#ifdef MARKERLAB_HAVE_AVX2_KERNELS
  if (useAvx512()) return gradientSumsAvx512(h, z, n, g, e);
  if (useAvx2()) return gradientSumsAvx2(h, z, n, g, e);
#endif
  gradientSumsSse2(h, z, n, g, e);
}

void subtractScaledAny(double* y, const double* x, double a, int n) {
#ifdef MARKERLAB_HAVE_AVX2_KERNELS
  if (useAvx512()) return subtractScaledAvx512(y, x, a, n);
  if (useAvx2()) return subtractScaledAvx2(y, x, a, n);
#endif
  subtractScaledSse2(y, x, a, n);
}

void addScaledAny(double* y, const double* x, double a, int n) {
#ifdef MARKERLAB_HAVE_AVX2_KERNELS
  if (useAvx512()) return addScaledAvx512(y, x, a, n);
  if (useAvx2()) return addScaledAvx2(y, x, a, n);
#endif
  addScaledSse2(y, x, a, n);
}

}  // namespace

FreeSetFactorCache::FreeSetFactorCache(std::size_t maxEntries)
    : maxEntries_(std::max<std::size_t>(maxEntries, 1)) {
  std::size_t slots = 2;
  while (slots < 2 * maxEntries_) slots *= 2, --shift_;
  keys_.assign(slots, 0);
  factors_.assign(slots, nullptr);
}

std::size_t FreeSetFactorCache::slotOf(std::uint64_t freeSet) const {
  // Fibonacci hashing: the free sets of one solve differ in a few bits anywhere.
  std::size_t slot = static_cast<std::size_t>((freeSet * 0x9E3779B97F4A7C15ULL) >> shift_);
  while (factors_[slot] && keys_[slot] != freeSet) slot = (slot + 1) & (keys_.size() - 1);
  return slot;
}

const double* FreeSetFactorCache::find(std::uint64_t freeSet) const {
  const double* factor = factors_[slotOf(freeSet)];
  if (factor) ++hits_;
  return factor;
}

double* FreeSetFactorCache::insert(std::uint64_t freeSet, int nf) {
  const std::size_t length = static_cast<std::size_t>(nf) * static_cast<std::size_t>(nf);
  if (filled_.size() >= maxEntries_ || (used_ + length > kChunk && chunk_ + 1 == kMaxChunks))
    clear();
  ++misses_;
  if (chunks_.empty() || used_ + length > kChunk) {
    if (!chunks_.empty()) ++chunk_, used_ = 0;
    if (chunk_ == chunks_.size())
      chunks_.push_back(std::make_unique_for_overwrite<double[]>(kChunk));
  }
  double* factor = chunks_[chunk_].get() + used_;
  used_ += length;
  const std::size_t slot = slotOf(freeSet);
  keys_[slot] = freeSet;
  factors_[slot] = factor;
  filled_.push_back(slot);
  return factor;
}

void FreeSetFactorCache::clear() {
  for (std::size_t slot : filled_) factors_[slot] = nullptr;
  filled_.clear();
  chunk_ = 0;
  used_ = 0;
}

BoxQpSolver::BoxQpSolver(int n) {
  resize(n);
}

void BoxQpSolver::resize(int n) {
  factor_.resize(n, n);
  rhs_.resize(n);
  z_.resize(n);
  gradient_.resize(n);
  gradientError_.resize(n);
  free_.reserve(n);
}

// A multiplier is taken as zero when it is within the rounding error of computing it,
// 4 n eps (sum_j |H_ij w_j| + |c_i|): a looser tolerance would let the nearly flat directions
// of a small marker set (curvature = the ridge alone) stop short by tolerance / ridge, and
// the answer would depend on the warm start.
void BoxQpSolver::gradientError(const Eigen::MatrixXd& H, const Eigen::VectorXd& c,
                                const Eigen::VectorXd& w) {
  const double scale = 4.0 * static_cast<double>(c.size()) * std::numeric_limits<double>::epsilon();
  gradientError_.noalias() = H.cwiseAbs() * w.cwiseAbs();
  gradientError_ = scale * (gradientError_ + c.cwiseAbs());
}

// z = the minimiser over the free variables with the bound ones held at their values in w.
bool BoxQpSolver::solveFree(const Eigen::MatrixXd& H, const Eigen::VectorXd& c,
                            const Eigen::VectorXd& w, const std::vector<signed char>& state) {
  const int n = static_cast<int>(c.size());
  free_.clear();
  for (int i = 0; i < n; ++i)
    if (state[i] == 0) free_.push_back(i);
  const int nf = static_cast<int>(free_.size());
  z_ = w;
  if (nf == 0) return true;
  for (int a = 0; a < nf; ++a) {
    const int i = free_[a];
    double r = c[i];
    for (int j = 0; j < n; ++j)
      if (state[j] != 0) r -= H(i, j) * w[j];
    rhs_[a] = r;
    for (int b = 0; b <= a; ++b) factor_(b, a) = H(free_[b], i);
  }
  if (!choleskyInPlace(factor_, nf)) return false;
  choleskySolveInPlace(factor_, nf, rhs_.data());
  for (int a = 0; a < nf; ++a) z_[free_[a]] = rhs_[a];
  return true;
}

// solveFree's numbers for the free set of `state`, the factor taken from the cache when the
// set was seen before. The right-hand side is c - H_FB w_B as there, summed across all rows
// at once (each row's terms still in column order), and the bound variables at exactly 0
// are skipped: r - H_ij * 0 is r again, since r starts at c_i (never -0) and a sum that is
// not -0 never becomes -0 in round-to-nearest.
bool BoxQpSolver::solveFreeCached(const Eigen::MatrixXd& H, FreeSetFactorCache* cache,
                                  const Eigen::VectorXd& c, const Eigen::VectorXd& w,
                                  const std::vector<signed char>& state) {
  const int n = static_cast<int>(c.size());
  // The free set without a branch on each variable's state (close to random), then the
  // bound variables away from 0 (few: those at an upper bound).
  free_.resize(n);
  int nf = 0;
  std::uint64_t freeSet = 0;
  for (int j = 0; j < n; ++j) {
    const bool isFree = state[j] == 0;
    free_[nf] = j;
    nf += isFree;
    // (Beyond 64 variables there is no cache, and no bit to set.)
    if (j < FreeSetFactorCache::kMaxVariables) freeSet |= std::uint64_t{isFree} << j;
  }
  free_.resize(nf);
  gradient_ = c;  // scratch: c - H_FB w_B for every row
  for (int j = 0; j < n; ++j)
    if (state[j] != 0 && w[j] != 0.0) subtractScaledAny(gradient_.data(), &H(0, j), w[j], n);
  z_ = w;
  if (nf == 0) return true;
  for (int a = 0; a < nf; ++a) rhs_[a] = gradient_[free_[a]];
  const double* factor = cache ? cache->find(freeSet) : nullptr;
  if (!factor) {
    double* entry;
    if (cache) {
      entry = cache->insert(freeSet, nf);
    } else {
      factorRows_.resize(static_cast<std::size_t>(nf) * static_cast<std::size_t>(nf));
      entry = factorRows_.data();
    }
    // The forward solve along with the factorisation, then the backward one.
    if (!choleskyRowsForward(H, free_.data(), nf, entry, rhs_.data())) {
      if (cache) cache->clear();  // no half-made entry stays behind
      return false;
    }
    backwardSolveRows(entry, nf, rhs_.data());
  } else {
    choleskySolveRows(factor, nf, rhs_.data());
  }
  for (int a = 0; a < nf; ++a) z_[free_[a]] = rhs_[a];
  return true;
}

// H z - c and gradientError's bound 4 n eps (|H| |z| + |c|), each row summed in column order
// from +0 as the matrix-vector products of the straightforward path sum it, column by column
// across the rows. Terms with z_j exactly 0 add +-0 to a sum that is never -0: skipped.
void BoxQpSolver::boundGradients(const Eigen::MatrixXd& H, const Eigen::VectorXd& c) {
  const int n = static_cast<int>(c.size());
  const double scale = 4.0 * static_cast<double>(n) * std::numeric_limits<double>::epsilon();
  gradientSums(H.data(), z_.data(), n, gradient_.data(), gradientError_.data());
  gradient_ -= c;
  gradientError_ = scale * (gradientError_ + c.cwiseAbs());
}

template <bool Fast>
bool BoxQpSolver::freeMinimiser(const Eigen::MatrixXd& H, FreeSetFactorCache* cache,
                                const Eigen::VectorXd& c, const Eigen::VectorXd& w,
                                const std::vector<signed char>& state) {
  if constexpr (Fast)
    return solveFreeCached(H, cache, c, w, state);
  else
    return solveFree(H, c, w, state);
}

template <bool Fast>
void BoxQpSolver::gradients(const Eigen::MatrixXd& H, const Eigen::VectorXd& c) {
  if constexpr (Fast) {
    boundGradients(H, c);
  } else {
    gradient_.noalias() = H * z_;
    gradient_ -= c;
    gradientError(H, c, z_);
  }
}

int BoxQpSolver::solve(const Eigen::MatrixXd& H, const Eigen::VectorXd& c, double lower,
                       double upper, Eigen::VectorXd& w, std::vector<signed char>& state) {
  return solveImpl<false>(H, nullptr, c, lower, upper, w, state);
}

int BoxQpSolver::solve(const Eigen::MatrixXd& H, FreeSetFactorCache* cache,
                       const Eigen::VectorXd& c, double lower, double upper, Eigen::VectorXd& w,
                       std::vector<signed char>& state) {
  return solveImpl<true>(H, cache, c, lower, upper, w, state);
}

template <bool Fast>
int BoxQpSolver::solveImpl(const Eigen::MatrixXd& H, FreeSetFactorCache* cache,
                           const Eigen::VectorXd& c, double lower, double upper, Eigen::VectorXd& w,
                           std::vector<signed char>& state) {
  const int n = static_cast<int>(c.size());
  if (n == 0) return 1;
  if (factor_.rows() < n) resize(n);
  // Block principal pivoting (Judice & Pires 1994; Kim & Park 2011 for NNLS): exchange every
  // infeasible variable at once, which usually ends in two or three factorisations even when
  // many near-zero weights change side between frames. After three rounds that do not reduce
  // the number of infeasible variables (it cycles on the nearly flat problems of small
  // marker sets) the primal active-set method below finishes from where it stands; its
  // objective decreases monotonically, so it cannot cycle. Both end on the same exact
  // KKT point, which is unique because H is positive definite.
  const double slack = 1e-12 * (1.0 + (std::isfinite(upper) ? std::abs(upper) : 0.0) +
                                (std::isfinite(lower) ? std::abs(lower) : 0.0));
  int fewestInfeasible = n + 1;
  int backup = 3;
  const int maxPivots = 5 * n + 20;
  int pivot = 1;
  infeasible_.resize(n);
  for (; pivot <= maxPivots; ++pivot) {
    for (int i = 0; i < n; ++i)
      if (state[i] != 0) w[i] = state[i] < 0 ? lower : upper;
    if (!freeMinimiser<Fast>(H, cache, c, w, state))
      throw Error("weight solver: Gram matrix not positive definite");
    gradients<Fast>(H, c);
    // Which variables are infeasible, without a branch on each variable's state (which way
    // it goes is close to random): all three tests, the one of the state kept.
    int infeasible = 0;
    const double below = lower - slack, above = upper + slack;
    for (int i = 0; i < n; ++i) {
      const int si = state[i];
      const bool outside = (z_[i] < below) | (z_[i] > above);
      const bool pushesUp = gradient_[i] < -gradientError_[i];
      const bool pushesDown = gradient_[i] > gradientError_[i];
      const bool flag = ((si == 0) & outside) | ((si < 0) & pushesUp) | ((si > 0) & pushesDown);
      infeasible_[i] = flag;
      infeasible += flag;
    }
    auto isInfeasible = [&](int i) { return infeasible_[i] != 0; };
    if (infeasible == 0) {
      w = z_.cwiseMax(lower).cwiseMin(upper);
      return pivot;
    }
    auto exchange = [&](int i) {
      if (state[i] != 0)
        state[i] = 0;
      else
        state[i] = z_[i] < lower ? -1 : 1;
    };
    if (infeasible < fewestInfeasible) {
      fewestInfeasible = infeasible;
      backup = 3;
    } else if (backup > 0) {
      --backup;
    } else {
      break;  // cycling: nearly flat problems (small sets) are the active-set method's
    }
    for (int i = 0; i < n; ++i)
      if (isInfeasible(i)) exchange(i);
  }
  // Fallback: a feasible start for the active-set method from the last pivot.
  for (int i = 0; i < n; ++i) {
    if (state[i] != 0) {
      w[i] = state[i] < 0 ? lower : upper;
    } else if (z_[i] <= lower) {
      w[i] = lower, state[i] = -1;
    } else if (z_[i] >= upper) {
      w[i] = upper, state[i] = 1;
    } else {
      w[i] = z_[i];
    }
  }
  const int more = solveActiveSet<Fast>(H, cache, c, lower, upper, w, state);
  return more < 0 ? -1 : pivot + more;
}

template <bool Fast>
int BoxQpSolver::solveActiveSet(const Eigen::MatrixXd& H, FreeSetFactorCache* cache,
                                const Eigen::VectorXd& c, double lower, double upper,
                                Eigen::VectorXd& w, std::vector<signed char>& state) {
  const int n = static_cast<int>(c.size());
  // Multipliers smaller than this are taken as zero: it keeps round-off from freeing and
  // re-binding the same variable forever.
  const int maxIterations = 20 * n + 100;
  for (int iteration = 1; iteration <= maxIterations; ++iteration) {
    if (!freeMinimiser<Fast>(H, cache, c, w, state))
      throw Error("weight solver: Gram matrix not positive definite");
    double alpha = 1.0;
    int blocking = -1;
    for (int i : free_) {
      if (z_[i] < lower) {
        const double a = (w[i] - lower) / (w[i] - z_[i]);
        if (a < alpha) alpha = a, blocking = i;
      } else if (z_[i] > upper) {
        const double a = (upper - w[i]) / (z_[i] - w[i]);
        if (a < alpha) alpha = a, blocking = i;
      }
    }
    if (blocking < 0) {
      w = z_;
      gradients<Fast>(H, c);
      // Release every bound variable whose multiplier has the wrong sign, not only the worst:
      // with noisy data many near-zero weights change side from one frame to the next, and
      // one release per iteration would cost a factorisation each. The minimiser over the
      // larger free set is never worse, so the objective still decreases monotonically.
      bool released = false;
      for (int i = 0; i < n; ++i) {
        // At the lower bound the objective must not fall when w_i grows (gradient >= 0); at the
        // upper bound it must not fall when w_i shrinks (gradient <= 0).
        const double violation = state[i] < 0 ? -gradient_[i] : state[i] > 0 ? gradient_[i] : 0.0;
        if (violation > gradientError_[i]) state[i] = 0, released = true;
      }
      if (!released) return iteration;
      continue;
    }
    alpha = std::max(0.0, alpha);
    for (int i : free_) {
      w[i] += alpha * (z_[i] - w[i]);
      // Bind the blocking variable, and any other that reached its bound on the same step
      // while heading out of the box.
      if (z_[i] < lower && (i == blocking || w[i] <= lower)) {
        w[i] = lower;
        state[i] = -1;
      } else if (z_[i] > upper && (i == blocking || w[i] >= upper)) {
        w[i] = upper;
        state[i] = 1;
      }
    }
  }
  return -1;
}

WeightSolver::WeightSolver(Eigen::MatrixXd basisMm, SolverMode mode, double relativeRidge)
    : basis_(std::move(basisMm)), basisRows_(basis_), mode_(mode) {
  const int n = shapeCount();
  const int markers = markerCount();
  markerGram_.resize(markers);
  double trace = 0.0;
  for (int m = 0; m < markers; ++m) {
    const auto rows = basis_.middleRows(3 * m, 3);
    markerGram_[m].noalias() = rows.transpose() * rows;
    trace += markerGram_[m].trace();
  }
  ridge_ = relativeRidge * (n > 0 ? trace / n : 0.0);
  basisFinite_ = basis_.allFinite();
  if (!(ridge_ > 0.0)) ridge_ = relativeRidge;  // a basis of zeros still gets a unique answer
}

double WeightSolver::lowerBound() const {
  return mode_ == SolverMode::Unconstrained ? -std::numeric_limits<double>::infinity() : 0.0;
}
double WeightSolver::upperBound() const {
  return mode_ == SolverMode::Bounded ? 1.0 : std::numeric_limits<double>::infinity();
}

namespace {

std::vector<double> unconstrainedFactorOf(const Eigen::MatrixXd& gram) {
  const int n = static_cast<int>(gram.cols());
  std::vector<int> all(n);
  for (int i = 0; i < n; ++i) all[i] = i;
  std::vector<double> factor(static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
  if (!choleskyRowsOf(gram, all.data(), n, factor.data()))
    throw Error("weight solver: Gram matrix not positive definite");
  return factor;
}

}  // namespace

SetWeightSolver::SetWeightSolver(const WeightSolver& solver, std::vector<int> markers)
    : solver_(solver), markers_(std::move(markers)), qp_(solver.shapeCount()) {
  const int n = solver.shapeCount();
  gramOfSet_ = Eigen::MatrixXd::Identity(n, n) * solver.ridge();
  for (int m : markers_) gramOfSet_ += solver.markerGram(m);
  if (solver.mode() == SolverMode::Unconstrained)
    unconstrainedFactor_ = unconstrainedFactorOf(gramOfSet_);
  cached_ = n <= FreeSetFactorCache::kMaxVariables;
  h_.resize(n, n);
  c_.resize(n);
  resetWarmStart();
}

void SetWeightSolver::resetWarmStart() {
  const int n = solver_.shapeCount();
  // Start with every weight at its lower bound: the answer of a face at rest.
  w_ = Eigen::VectorXd::Zero(n);
  state_.assign(n, solver_.mode() == SolverMode::Unconstrained ? 0 : -1);
}

namespace {

// A marker is a gap in a frame when any of its coordinates is not finite.
bool isGap(const double* d) {
  return !(std::isfinite(d[0]) && std::isfinite(d[1]) && std::isfinite(d[2]));
}

}  // namespace

void SetWeightSolver::solve(const double* displacementMm, double* weights) {
  const int n = solver_.shapeCount();
  const RowMajorMatrix& basis = solver_.basisRows();
  c_.setZero();
  gaps_.clear();
  for (int m : markers_) {
    const double* d = displacementMm + 3 * m;
    if (isGap(d)) {
      gaps_.push_back(m);
      continue;
    }
    // c += B_r^T d_r, element by element as B^T d over rows in order, from contiguous rows.
    for (int a = 0; a < 3; ++a) addScaledAny(c_.data(), &basis(3 * m + a, 0), d[a], n);
  }
  solveSystem(weights);
}

void SetWeightSolver::selectSystem() {
  system_ = &gramOfSet_;
  systemCache_ = cached_ ? &factorCache_ : nullptr;
  systemFactor_ = &unconstrainedFactor_;
  if (gaps_.empty()) return;
  if (!gapGramValid_ || gaps_ != gapMarkers_) {
    // Removing the few gap markers from the precomputed Gram costs 3 rank-one updates each,
    // far less than rebuilding it from the markers present.
    h_ = gramOfSet_;
    for (int m : gaps_) h_ -= solver_.markerGram(m);
    gapMarkers_ = gaps_;
    gapGramValid_ = true;
    gapFactorCache_.clear();
    if (solver_.mode() == SolverMode::Unconstrained)
      gapUnconstrainedFactor_ = unconstrainedFactorOf(h_);
  }
  system_ = &h_;
  systemCache_ = cached_ ? &gapFactorCache_ : nullptr;
  systemFactor_ = &gapUnconstrainedFactor_;
}

void SetWeightSolver::solveSystem(double* weights) {
  const int n = solver_.shapeCount();
  selectSystem();
  if (solver_.mode() == SolverMode::Unconstrained) {
    Eigen::Map<Eigen::VectorXd>(weights, n) = c_;
    choleskySolveRows(systemFactor_->data(), n, weights);
    return;
  }
  const int iterations =
      qp_.solve(*system_, systemCache_, c_, solver_.lowerBound(), solver_.upperBound(), w_, state_);
  if (iterations < 0) ++nonConverged_;
  iterations_ += iterations < 0 ? 0 : iterations;
  Eigen::Map<Eigen::VectorXd>(weights, n) = w_;
}

void SetWeightSolver::solveFrames(const RowMajorMatrix& displacementsMm,
                                  const std::vector<char>& frameValid, RowMajorMatrix& weights) {
  const int n = solver_.shapeCount();
  const int frames = static_cast<int>(displacementsMm.rows());
  weights.resize(frames, n);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!solver_.basisFinite()) {
    // The blocks stand a gap's rows in as zeros, which adds nothing only to a finite basis.
    for (int f = 0; f < frames; ++f) {
      if (frameValid[f])
        solve(displacementsMm.row(f).data(), weights.row(f).data());
      else
        weights.row(f).setConstant(nan);
    }
    return;
  }
  const int setSize = static_cast<int>(markers_.size());
  std::vector<int> rows;
  for (int m : markers_)
    for (int a = 0; a < 3; ++a) rows.push_back(3 * m + a);
  const int rowCount = static_cast<int>(rows.size());
  blockFrames_.assign(static_cast<std::size_t>(rowCount) * kFrameBlock, 0.0);
  blockSystems_.resize(static_cast<std::size_t>(n) * kFrameBlock);
  int frameOfLane[kFrameBlock];
  // The gaps of each lane's frame: laneGaps_[laneGapsBegin[l], laneGapsBegin[l + 1]).
  int laneGapsBegin[kFrameBlock + 1];
  int f = 0;
  while (f < frames) {
    int lanes = 0;
    laneGaps_.clear();
    laneGapsBegin[0] = 0;
    for (; f < frames && lanes < kFrameBlock; ++f) {
      if (!frameValid[f]) {
        weights.row(f).setConstant(nan);
        continue;
      }
      const double* frame = displacementsMm.row(f).data();
      for (int i = 0; i < setSize; ++i) {
        const int m = markers_[i];
        const double* d = frame + 3 * m;
        const bool gap = isGap(d);
        if (gap) laneGaps_.push_back(m);
        // A gap's rows as +0: B(r, j) * 0 is +-0, and c_j + +-0 is c_j, since c_j starts at +0
        // and a sum that starts at +0 is never -0 in round-to-nearest. The sums of the
        // markers present are then solve()'s.
        for (int a = 0; a < 3; ++a)
          blockFrames_[static_cast<std::size_t>(3 * i + a) * kFrameBlock + lanes] =
              gap ? 0.0 : d[a];
      }
      frameOfLane[lanes] = f;
      laneGapsBegin[++lanes] = static_cast<int>(laneGaps_.size());
    }
    if (lanes == 0) break;
    for (int l = lanes; l < kFrameBlock; ++l)  // the lanes no frame fills this time
      for (int r = 0; r < rowCount; ++r)
        blockFrames_[static_cast<std::size_t>(r) * kFrameBlock + l] = 0.0;
    blockRightHandSides(solver_.basis().data(), solver_.basis().rows(), n, rows.data(), rowCount,
                        blockFrames_.data(), blockSystems_.data());
    auto takeLaneGaps = [&](int l) {
      gaps_.assign(laneGaps_.begin() + laneGapsBegin[l], laneGaps_.begin() + laneGapsBegin[l + 1]);
    };
    bool sameGaps = solver_.mode() == SolverMode::Unconstrained;
    for (int l = 1; l < lanes && sameGaps; ++l)
      sameGaps = laneGapsBegin[l + 1] - laneGapsBegin[l] == laneGapsBegin[1] &&
                 std::equal(laneGaps_.begin() + laneGapsBegin[l],
                            laneGaps_.begin() + laneGapsBegin[l + 1], laneGaps_.begin());
    if (sameGaps) {  // mode none, one system for every lane
      takeLaneGaps(0);
      selectSystem();
      blockSolveRows(systemFactor_->data(), n, blockSystems_.data());
      for (int l = 0; l < lanes; ++l) {
        double* w = weights.row(frameOfLane[l]).data();
        for (int j = 0; j < n; ++j)
          w[j] = blockSystems_[static_cast<std::size_t>(j) * kFrameBlock + l];
      }
      continue;
    }
    // Frame by frame, in order (the warm start goes from each to the next).
    for (int l = 0; l < lanes; ++l) {
      for (int j = 0; j < n; ++j)
        c_[j] = blockSystems_[static_cast<std::size_t>(j) * kFrameBlock + l];
      takeLaneGaps(l);
      solveSystem(weights.row(frameOfLane[l]).data());
    }
  }
}

Eigen::MatrixXd WeightSolver::solveFrames(
    const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>& displacements,
    const std::vector<char>& frameValid, const std::vector<int>& markers) const {
  SetWeightSolver set(*this, markers);
  RowMajorMatrix out;
  set.solveFrames(displacements, frameValid, out);
  return out;
}

}  // namespace markerlab
