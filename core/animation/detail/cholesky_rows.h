#pragma once
// Internal to core/animation: Cholesky factorisation of a symmetric positive definite block
// by rows of U with the entries of a row vectorised, and the solves with its factor: the
// numbers, bit for bit, of the straightforward choleskyInPlace and choleskySolveInPlace
// (tests/reference/box_qp_reference.h), which read and sum every inner product in order.
#include <Eigen/Core>
#include <cstddef>

namespace markerlab {

// The Cholesky factor U (A = U^T U) of the submatrix a(indices, indices) (n of them,
// ascending), read from its upper triangle, into u as rows of U: u[k * n + i] = U(k, i) for
// i >= k (below the diagonal: unspecified). Each entry gets its terms in choleskyInPlace's
// order, but the entries of a row are computed together (vectorised). False if not positive
// definite.
bool choleskyRowsOf(const Eigen::MatrixXd& a, const int* indices, int n, double* u);
// choleskySolveInPlace's numbers, bit for bit, from the factor of choleskyRowsOf.
void choleskySolveRows(const double* u, int n, double* b);

namespace detail {

// choleskyRowsOf, and with b (not null) the forward half of choleskySolveRows on b.
bool choleskyRowsForward(const Eigen::MatrixXd& a, const int* indices, int n, double* u, double* b);

// A factor made before from the same matrix: its free set (ascending) and its rows.
struct PreviousFactor {
  const int* indices = nullptr;
  int n = 0;
  const double* u = nullptr;
};

// choleskyRowsForward's numbers, bit for bit, with the rows of the longest common prefix of
// `indices` and previous.indices taken from the previous factor instead of computed again
// (u and previous.u must not overlap).
bool choleskyRowsForwardFrom(const Eigen::MatrixXd& a, const int* indices, int n, double* u,
                             double* b, const PreviousFactor& previous);

// U x = y: x_i = (y_i - sum_{k>i} U(i, k) x_k) / U(i, i), along row i as there.
inline void backwardSolveRows(const double* u, int n, double* b) {
  for (int i = n - 1; i >= 0; --i) {
    const double* ui = u + static_cast<std::ptrdiff_t>(i) * n;
    double s = b[i];
    for (int k = i + 1; k < n; ++k) s -= ui[k] * b[k];
    b[i] = s / ui[i];
  }
}

}  // namespace detail

}  // namespace markerlab
