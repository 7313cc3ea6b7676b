#pragma once
// Internal to core/animation: the bounded least-squares step of the weight solver.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/animation/detail/box_qp_pivoting.h"
#include "core/animation/detail/factor_cache.h"

namespace markerlab {

// Box-constrained strictly convex QP: minimise 0.5 w^T H w - c^T w, lower <= w <= upper,
// by block principal pivoting with a primal active-set method (Lawson & Hanson 1974,
// generalised to two bounds as in Stark & Parker's BVLS) as the fallback
// (box_qp_pivoting.h). Exact: it ends on the active set whose equality-constrained minimiser
// satisfies the KKT conditions, solved by Cholesky. `w` and `state` carry a warm start from
// one call to the next (w must be feasible; state -1 at lower, +1 at upper, 0 free).
class BoxQpSolver {
 public:
  explicit BoxQpSolver(int n = 0);
  void resize(int n);
  // Returns the number of active-set iterations, or -1 when the iteration cap was reached (w is
  // then feasible but not optimal). The steps and the numbers, bit for bit, of the
  // straightforward path (a fresh Cholesky factorisation of the free set at every step, the
  // gradient as a product with the whole of H: tests/reference/box_qp_reference.h), with the
  // factors of free sets seen before taken from `cache` (when given: it must hold factors of
  // this H only, and H have at most 64 variables), new factors and the forward solve
  // vectorised across rows, and the products with H skipping the exact zeros of w. c must
  // have no -0 entry.
  int solve(const Eigen::MatrixXd& H, FreeSetFactorCache* cache, const Eigen::VectorXd& c,
            double lower, double upper, Eigen::VectorXd& w, std::vector<signed char>& state);

 private:
  struct Steps;
  // The free minimiser it_.z, the factor taken from the cache where it is.
  bool solveFreeCached(const Eigen::MatrixXd& H, FreeSetFactorCache* cache,
                       const Eigen::VectorXd& c, const Eigen::VectorXd& w,
                       const std::vector<signed char>& state);
  // it_.gradient and it_.gradientError by columns, skipping the exact zeros of it_.z.
  void boundGradients(const Eigen::MatrixXd& H, const Eigen::VectorXd& c);
  // The factor of the free set before the one being solved: the next factor of the same
  // matrix starts from its rows where the two sets begin alike (the active-set steps bind or
  // release a variable or two). Where it is: a cache entry (valid until the cache's next
  // insert or clear) or previousRows_.
  void keepAsPrevious(const Eigen::MatrixXd& H, const FreeSetFactorCache& cache,
                      const double* factor);
  std::vector<double> factorRows_;  // a fresh factor without a cache
  std::vector<double> previousRows_;
  std::vector<int> previousFree_;
  const double* previousFactor_ = nullptr;
  const Eigen::MatrixXd* previousMatrix_ = nullptr;
  const FreeSetFactorCache* previousCache_ = nullptr;
  std::uint64_t previousGeneration_ = 0;
  Eigen::VectorXd rhs_;
  detail::BoxQpIterate it_;
};

}  // namespace markerlab
