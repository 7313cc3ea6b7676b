#pragma once
// The straightforward box QP the weight solver's fast one (core/animation/detail/box_qp.h) is
// checked against: the same pivoting (core/animation/detail/box_qp_pivoting.h), but each step
// from scratch: a fresh Cholesky factorisation of the free block, the gradient and its
// rounding bound as Eigen's products with the whole of H.
#include <Eigen/Core>
#include <vector>

#include "core/animation/detail/box_qp_pivoting.h"

namespace markerlab::reference {

// In-place Cholesky of the leading n x n block: reads the upper triangle, leaves U (A = U^T U)
// there, every inner product summed in order. False if not positive definite.
bool choleskyInPlace(Eigen::MatrixXd& a, int n);
// Solves U^T U x = b in place with the factor from choleskyInPlace.
void choleskySolveInPlace(const Eigen::MatrixXd& factor, int n, double* b);

class StraightforwardBoxQp {
 public:
  explicit StraightforwardBoxQp(int n = 0);
  // As BoxQpSolver::solve without a cache: the number of iterations, or -1 at the cap.
  int solve(const Eigen::MatrixXd& H, const Eigen::VectorXd& c, double lower, double upper,
            Eigen::VectorXd& w, std::vector<signed char>& state);

 private:
  struct Steps;
  void resize(int n);
  // z = the minimiser over the free variables with the bound ones held at their values in w.
  bool solveFree(const Eigen::MatrixXd& H, const Eigen::VectorXd& c, const Eigen::VectorXd& w,
                 const std::vector<signed char>& state);
  // H z - c and its rounding bound 4 n eps (|H| |z| + |c|).
  void gradients(const Eigen::MatrixXd& H, const Eigen::VectorXd& c);
  Eigen::MatrixXd factor_;
  Eigen::VectorXd rhs_;
  detail::BoxQpIterate it_;
};

}  // namespace markerlab::reference
