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

}  // namespace detail

bool choleskyRowsOf(const Eigen::MatrixXd& a, const int* indices, int n, double* u) {
  return detail::choleskyRowsForward(a, indices, n, u, nullptr);
}

void choleskySolveRows(const double* u, int n, double* b) {
  simd::dispatchSimd<detail::CholeskySolveRows>(simdPath(), u, n, b);
}

}  // namespace markerlab
