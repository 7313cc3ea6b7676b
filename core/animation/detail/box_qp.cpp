#include "core/animation/detail/box_qp.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/animation/detail/cholesky_rows.h"
#include "core/animation/detail/solver_kernels.h"
#include "core/util/error.h"

namespace markerlab {

using detail::backwardSolveRows;
using detail::choleskyRowsForward;
using detail::gradientSums;
using detail::subtractScaledAny;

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

}  // namespace markerlab
