#pragma once
// Internal to core/animation: the vector kernels of the weight solver, each written once as a
// template on the lane count L (core/util/simd_lanes.h) and compiled for every SIMD path by
// core/util/simd_dispatch.h. The templates here are the pieces the other kernels are built of
// (cholesky_rows.cpp inlines them); the functions declared at the end run on the path
// simdPath() chose.
#include <cmath>
#include <cstddef>
#include <cstring>

#include "core/util/simd_lanes.h"

namespace markerlab::detail {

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

// y = (y - a0 x0) - a1 x1 element by element: subtractScaled with (x0, a0), then with
// (x1, a1), in one pass.
template <int L>
[[gnu::always_inline]] inline void subtractTwoScaled(double* y, const double* x0, double a0,
                                                     const double* x1, double a1, int n) {
  if constexpr (L == 8) {
    if (n < 8) return subtractTwoScaled<4>(y, x0, a0, x1, a1, n);
    const auto last = (MARKERLAB_LOAD(8, y + n - 8) - a0 * MARKERLAB_LOAD(8, x0 + n - 8)) -
                      a1 * MARKERLAB_LOAD(8, x1 + n - 8);
    for (int i = 0; i + 8 <= n; i += 8)
      MARKERLAB_STORE(8, y + i) = (MARKERLAB_LOAD(8, y + i) - a0 * MARKERLAB_LOAD(8, x0 + i)) -
                                  a1 * MARKERLAB_LOAD(8, x1 + i);
    MARKERLAB_STORE(8, y + n - 8) = last;
    return;
  }
  int i = 0;
  for (; i + L <= n; i += L)
    MARKERLAB_STORE(L, y + i) = (MARKERLAB_LOAD(L, y + i) - a0 * MARKERLAB_LOAD(L, x0 + i)) -
                                a1 * MARKERLAB_LOAD(L, x1 + i);
  for (; i < n; ++i) y[i] = (y[i] - a0 * x0[i]) - a1 * x1[i];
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

// y -= a x, y += x a on the path simdPath() chose.
void subtractScaledAny(double* y, const double* x, double a, int n);
void addScaledAny(double* y, const double* x, double a, int n);

// g = sum_j H(., j) z_j and e = sum_j |H(., j)| |z_j| over the j with z_j != 0, column by
// column across the rows (H column-major, n x n), g and e from +0.
void gradientSums(const double* h, const double* z, int n, double* g, double* e);

// Frames solved together (SetWeightSolver::solveFrames): B_S^T d of kFrameBlock frames at a
// time, and in mode none the triangular solves too, with the frames as the vector lanes.
// Each lane does what the one-frame kernels do for its frame, the same operations in the same
// order, so it gets the same bits; what changes is that the frames' independent chains fill
// the vector unit (the backward solve of one frame is a chain of about n^2 / 2 dependent
// subtractions) and no vector has a tail. Blocks are kFrameBlock x (rows or shapes), a
// frame's value of row r at r * kFrameBlock + lane.
constexpr int kFrameBlock = 16;

// c (n x kFrameBlock) = B(rows, .)^T d (rowCount x kFrameBlock), B column-major with
// basisRows rows: addScaledAny's sums of SetWeightSolver::solve for every lane.
void blockRightHandSides(const double* basis, std::ptrdiff_t basisRows, int n, const int* rows,
                         int rowCount, const double* d, double* c);
// choleskySolveRows on every lane of c (n x kFrameBlock), the factor u as choleskyRowsOf
// leaves it.
void blockSolveRows(const double* u, int n, double* c);

}  // namespace markerlab::detail
