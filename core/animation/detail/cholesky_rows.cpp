#include "core/animation/detail/cholesky_rows.h"

#include <cmath>

#include "core/animation/detail/solver_kernels.h"
#include "core/util/simd_dispatch.h"

namespace markerlab {

namespace detail {

namespace {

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

// Rows `first`.. of u from the upper triangle of a(indices, indices), as choleskyInPlace
// reads it (a need not be exactly symmetric).
inline void loadUpperTriangle(const Eigen::MatrixXd& a, const int* indices, int n, double* u,
                              int first) {
  for (int j = first; j < n; ++j) {
    double* uj = u + static_cast<std::ptrdiff_t>(j) * n;
    for (int i = j; i < n; ++i) uj[i] = a(indices[j], indices[i]);
  }
}

// Row k made final: its diagonal's root, the division, and the forward step on b (when b is
// not null). uk holds A(k, .) minus the terms of rows 0..k-1: choleskyInPlace's d and s.
template <int L>
[[gnu::always_inline]] inline bool finishRow(double* uk, int k, int n, double* b) {
  const double d = uk[k];
  if (!(d > 0.0)) return false;
  const double root = std::sqrt(d);
  uk[k] = root;
  divideBy<L>(uk + k + 1, root, n - k - 1);
  if (b) forwardStep<L>(uk, k, n, b);
  return true;
}

// The terms of the final rows u0 and u1 subtracted from rows `first`.. of u, both in one pass
// (y - a0 x0 - a1 x1, in that order: the bits of two passes with half the loads and stores).
template <int L>
[[gnu::always_inline]] inline void subtractTwoRows(double* u, int n, const double* u0,
                                                   const double* u1, int first) {
  for (int j = first; j < n; ++j)
    subtractTwoScaled<L>(u + static_cast<std::ptrdiff_t>(j) * n + j, u0 + j, u0[j], u1 + j, u1[j],
                         n - j);
}

// The rows from `first` on, each made final and its terms subtracted from the rows below it
// (the forward solve of b along with it). Rows before `first` are final and their terms
// already subtracted. Two rows at a time: rows k and k + 1 are made final, and then the rows
// below get both terms in one pass (subtractTwoRows).
template <int L>
[[gnu::always_inline]] inline bool eliminateRows(double* u, int n, double* b, int first) {
  int k = first;
  for (; k + 1 < n; k += 2) {
    double* u0 = u + static_cast<std::ptrdiff_t>(k) * n;
    double* u1 = u0 + n;
    if (!finishRow<L>(u0, k, n, b)) return false;
    subtractScaled<L>(u1 + k + 1, u0 + k + 1, u0[k + 1], n - k - 1);
    if (!finishRow<L>(u1, k + 1, n, b)) return false;
    subtractTwoRows<L>(u, n, u0, u1, k + 2);
  }
  if (k < n) return finishRow<L>(u + static_cast<std::ptrdiff_t>(k) * n, k, n, b);
  return true;
}

// With b (not null), the forward solve U^T y = b runs along: step k right after row k of U
// is made, the same operations on b in the same order as choleskySolveRowsImpl's, so that
// its dependency chain overlaps the factorisation's work.
template <int L>
[[gnu::always_inline]] inline bool choleskyRowsImpl(const Eigen::MatrixXd& a, const int* indices,
                                                    int n, double* u, double* b) {
  loadUpperTriangle(a, indices, n, u, 0);
  return eliminateRows<L>(u, n, b, 0);
}

// choleskyRowsImpl for a free set whose first `prefix` indices are those of a set factored
// before (`previous`, rows of stride previousN). Entry (k, i) of U is made of A(k, i) and of
// rows 0..k-1 alone, one term at a time in the order 0, 1, ..., so the prefix rows are the
// previous factor's wherever the column was there too; the columns new to them get the same
// terms in the same order here. The rows after the prefix get their updates from the prefix
// rows in the order l = 0, 1, ... as in the full factorisation, which then carries on from
// row `prefix`: every entry is rounded exactly as choleskyRowsImpl rounds it, and b too.
template <int L>
[[gnu::always_inline]] inline bool choleskyRowsFromImpl(const Eigen::MatrixXd& a,
                                                        const int* indices, int n, double* u,
                                                        double* b, const PreviousFactor& previous,
                                                        int prefix) {
  // Where each column's variable was in the previous set (-1: not there). Both ascending.
  int oldColumn[64];
  for (int i = prefix, o = prefix; i < n; ++i) {
    while (o < previous.n && previous.indices[o] < indices[i]) ++o;
    oldColumn[i] = o < previous.n && previous.indices[o] == indices[i] ? o : -1;
  }
  for (int k = 0; k < prefix; ++k) {
    const double* from = previous.u + static_cast<std::ptrdiff_t>(k) * previous.n;
    double* uk = u + static_cast<std::ptrdiff_t>(k) * n;
    for (int i = k; i < prefix; ++i) uk[i] = from[i];
    for (int i = prefix; i < n; ++i) {
      if (oldColumn[i] >= 0) {
        uk[i] = from[oldColumn[i]];
        continue;
      }
      double v = a(indices[k], indices[i]);
      for (int l = 0; l < k; ++l) {
        const double* ul = u + static_cast<std::ptrdiff_t>(l) * n;
        v = v - ul[k] * ul[i];
      }
      uk[i] = v / uk[k];
    }
  }
  loadUpperTriangle(a, indices, n, u, prefix);
  if (b)
    for (int k = 0; k < prefix; ++k)
      forwardStep<L>(u + static_cast<std::ptrdiff_t>(k) * n, k, n, b);
  // The prefix rows' terms, two rows at a time as in eliminateRows.
  int k = 0;
  for (; k + 1 < prefix; k += 2) {
    const double* u0 = u + static_cast<std::ptrdiff_t>(k) * n;
    const double* u1 = u0 + n;
    subtractTwoRows<L>(u, n, u0, u1, prefix);
  }
  if (k < prefix) {
    const double* uk = u + static_cast<std::ptrdiff_t>(k) * n;
    for (int j = prefix; j < n; ++j)
      subtractScaled<L>(u + static_cast<std::ptrdiff_t>(j) * n + j, uk + j, uk[j], n - j);
  }
  return eliminateRows<L>(u, n, b, prefix);
}

template <int L>
[[gnu::always_inline]] inline void choleskySolveRowsImpl(const double* u, int n, double* b) {
  for (int k = 0; k < n; ++k) forwardStep<L>(u + static_cast<std::ptrdiff_t>(k) * n, k, n, b);
  backwardSolveRows(u, n, b);
}

struct CholeskyRows {
  using Signature = bool(const Eigen::MatrixXd&, const int*, int, double*, double*);
  template <int L>
  [[gnu::always_inline]] static bool run(const Eigen::MatrixXd& a, const int* indices, int n,
                                         double* u, double* b) {
    return choleskyRowsImpl<L>(a, indices, n, u, b);
  }
};
struct CholeskyRowsFrom {
  using Signature = bool(const Eigen::MatrixXd&, const int*, int, double*, double*,
                         const PreviousFactor&, int);
  template <int L>
  [[gnu::always_inline]] static bool run(const Eigen::MatrixXd& a, const int* indices, int n,
                                         double* u, double* b, const PreviousFactor& previous,
                                         int prefix) {
    return choleskyRowsFromImpl<L>(a, indices, n, u, b, previous, prefix);
  }
};
struct CholeskySolveRows {
  using Signature = void(const double*, int, double*);
  template <int L>
  [[gnu::always_inline]] static void run(const double* u, int n, double* b) {
    choleskySolveRowsImpl<L>(u, n, b);
  }
};

}  // namespace

bool choleskyRowsForward(const Eigen::MatrixXd& a, const int* indices, int n, double* u,
                         double* b) {
  return simd::dispatchSimd<CholeskyRows>(simdPath(), a, indices, n, u, b);
}

bool choleskyRowsForwardFrom(const Eigen::MatrixXd& a, const int* indices, int n, double* u,
                             double* b, const PreviousFactor& previous) {
  int prefix = 0;
  while (prefix < n && prefix < previous.n && indices[prefix] == previous.indices[prefix]) ++prefix;
  // A short common prefix saves less than the bookkeeping costs.
  if (prefix < 4 || n > 64) return choleskyRowsForward(a, indices, n, u, b);
  return simd::dispatchSimd<CholeskyRowsFrom>(simdPath(), a, indices, n, u, b, previous, prefix);
}

}  // namespace detail

bool choleskyRowsOf(const Eigen::MatrixXd& a, const int* indices, int n, double* u) {
  return detail::choleskyRowsForward(a, indices, n, u, nullptr);
}

void choleskySolveRows(const double* u, int n, double* b) {
  simd::dispatchSimd<detail::CholeskySolveRows>(simdPath(), u, n, b);
}

}  // namespace markerlab
