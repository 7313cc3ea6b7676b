#pragma once
// Internal to core/animation: the bounded least-squares step of the weight solver.
#include <Eigen/Core>
#include <vector>

#include "core/animation/detail/factor_cache.h"

namespace markerlab {

// Box-constrained strictly convex QP: minimise 0.5 w^T H w - c^T w, lower <= w <= upper,
// by block principal pivoting with a primal active-set method (Lawson & Hanson 1974,
// generalised to two bounds as in Stark & Parker's BVLS) as the fallback. Exact: it ends on
// the active set whose equality-constrained minimiser satisfies the KKT conditions, solved by
// Cholesky. `w` and `state` carry a warm start from one
// call to the next (w must be feasible; state -1 at lower, +1 at upper, 0 free).
class BoxQpSolver {
 public:
  explicit BoxQpSolver(int n = 0);
  void resize(int n);
  // Returns the number of active-set iterations, or -1 when the iteration cap was reached (w is
  // then feasible but not optimal). The straightforward path: a fresh factorisation of the
  // free set at every step, the gradient as a product with the whole of H.
  int solve(const Eigen::MatrixXd& H, const Eigen::VectorXd& c, double lower, double upper,
            Eigen::VectorXd& w, std::vector<signed char>& state);
  // The same steps and the same numbers, bit for bit, with the factors of free sets seen
  // before taken from `cache` (when given: it must hold factors of this H only, and H have
  // at most 64 variables), new factors and the forward solve vectorised across rows, and the
  // products with H skipping the exact zeros of w. c must have no -0 entry.
  int solve(const Eigen::MatrixXd& H, FreeSetFactorCache* cache, const Eigen::VectorXd& c,
            double lower, double upper, Eigen::VectorXd& w, std::vector<signed char>& state);

 private:
  template <bool Fast>
  int solveImpl(const Eigen::MatrixXd& H, FreeSetFactorCache* cache, const Eigen::VectorXd& c,
                double lower, double upper, Eigen::VectorXd& w, std::vector<signed char>& state);
  template <bool Fast>
  int solveActiveSet(const Eigen::MatrixXd& H, FreeSetFactorCache* cache, const Eigen::VectorXd& c,
                     double lower, double upper, Eigen::VectorXd& w,
                     std::vector<signed char>& state);
  // The free minimiser z_ (solveFree or solveFreeCached), and the gradient with its rounding
  // bound (the whole of it, or boundGradients).
  template <bool Fast>
  bool freeMinimiser(const Eigen::MatrixXd& H, FreeSetFactorCache* cache, const Eigen::VectorXd& c,
                     const Eigen::VectorXd& w, const std::vector<signed char>& state);
  template <bool Fast>
  void gradients(const Eigen::MatrixXd& H, const Eigen::VectorXd& c);
  bool solveFree(const Eigen::MatrixXd& H, const Eigen::VectorXd& c, const Eigen::VectorXd& w,
                 const std::vector<signed char>& state);
  bool solveFreeCached(const Eigen::MatrixXd& H, FreeSetFactorCache* cache,
                       const Eigen::VectorXd& c, const Eigen::VectorXd& w,
                       const std::vector<signed char>& state);
  Eigen::MatrixXd factor_;
  std::vector<double> factorRows_;  // a fresh factor of the fast path without a cache
  void gradientError(const Eigen::MatrixXd& H, const Eigen::VectorXd& c, const Eigen::VectorXd& w);
  // gradient_ and gradientError_ by columns, skipping the exact zeros of z_.
  void boundGradients(const Eigen::MatrixXd& H, const Eigen::VectorXd& c);
  Eigen::VectorXd rhs_, z_, gradient_, gradientError_;
  std::vector<int> free_;
  std::vector<char> infeasible_;  // of the current pivot
};

}  // namespace markerlab
