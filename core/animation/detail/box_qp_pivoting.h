#pragma once
// Internal to core/animation: the pivoting of the box QP (box_qp.h), written once for the
// solver's steps (box_qp.cpp) and the straightforward ones the tests compare them with
// (tests/reference): both take the same pivots from the same numbers.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/util/error.h"

namespace markerlab::detail {

// What the pivoting reads of a step: the free minimiser z (the bound variables at their
// bounds), the free variables, the gradient H z - c and its rounding bound; and its own
// scratch, the infeasible variables of the current pivot.
struct BoxQpIterate {
  Eigen::VectorXd z, gradient, gradientError;
  std::vector<int> free;
  std::vector<char> infeasible;
};

// Steps: bool freeMinimiser(w, state) sets it.z and it.free for the free set of `state` (false:
// not positive definite); void gradients() sets it.gradient and it.gradientError from it.z.

// The primal active-set method from a feasible w: the number of iterations, or -1 at the cap.
template <class Steps>
int solveActiveSet(Steps& steps, BoxQpIterate& it, int n, double lower, double upper,
                   Eigen::VectorXd& w, std::vector<signed char>& state) {
  // Multipliers smaller than this are taken as zero: it keeps round-off from freeing and
  // re-binding the same variable forever.
  const int maxIterations = 20 * n + 100;
  for (int iteration = 1; iteration <= maxIterations; ++iteration) {
    if (!steps.freeMinimiser(w, state))
      throw Error("weight solver: Gram matrix not positive definite");
    double alpha = 1.0;
    int blocking = -1;
    for (int i : it.free) {
      if (it.z[i] < lower) {
        const double a = (w[i] - lower) / (w[i] - it.z[i]);
        if (a < alpha) alpha = a, blocking = i;
      } else if (it.z[i] > upper) {
        const double a = (upper - w[i]) / (it.z[i] - w[i]);
        if (a < alpha) alpha = a, blocking = i;
      }
    }
    if (blocking < 0) {
      w = it.z;
      steps.gradients();
      // Release every bound variable whose multiplier has the wrong sign, not only the worst:
      // with noisy data many near-zero weights change side from one frame to the next, and
      // one release per iteration would cost a factorisation each. The minimiser over the
      // larger free set is never worse, so the objective still decreases monotonically.
      bool released = false;
      for (int i = 0; i < n; ++i) {
        // At the lower bound the objective must not fall when w_i grows (gradient >= 0); at the
        // upper bound it must not fall when w_i shrinks (gradient <= 0).
        const double violation = state[i] < 0   ? -it.gradient[i]
                                 : state[i] > 0 ? it.gradient[i]
                                                : 0.0;
        if (violation > it.gradientError[i]) state[i] = 0, released = true;
      }
      if (!released) return iteration;
      continue;
    }
    alpha = std::max(0.0, alpha);
    for (int i : it.free) {
      w[i] += alpha * (it.z[i] - w[i]);
      // Bind the blocking variable, and any other that reached its bound on the same step
      // while heading out of the box.
      if (it.z[i] < lower && (i == blocking || w[i] <= lower)) {
        w[i] = lower;
        state[i] = -1;
      } else if (it.z[i] > upper && (i == blocking || w[i] >= upper)) {
        w[i] = upper;
        state[i] = 1;
      }
    }
  }
  return -1;
}

// The box QP of n variables by block principal pivoting, the active-set method as the fallback
// (box_qp.h): the number of iterations, or -1 at the cap.
template <class Steps>
int solveBoxQp(Steps& steps, BoxQpIterate& it, int n, double lower, double upper,
               Eigen::VectorXd& w, std::vector<signed char>& state) {
  if (n == 0) return 1;
  // Block principal pivoting (Judice & Pires 1994; Kim & Park 2011 for NNLS): exchange every
  // infeasible variable at once, which usually ends in two or three factorisations even when
  // many near-zero weights change side between frames. At the first round that does not
  // reduce the number of infeasible variables (it cycles on the nearly flat problems of small
  // marker sets) the primal active-set method below finishes from where it stands; its
  // objective decreases monotonically, so it cannot cycle. Both end on the same exact
  // KKT point, which is unique because H is positive definite.
  const double slack = 1e-12 * (1.0 + (std::isfinite(upper) ? std::abs(upper) : 0.0) +
                                (std::isfinite(lower) ? std::abs(lower) : 0.0));
  int fewestInfeasible = n + 1;
  // Rounds without progress allowed before the fallback. Three were allowed until issue 15;
  // on the selectors' small sets a cycling round seldom recovered, and each cost a fresh
  // factorisation: none saves 4 % of the random band's instructions and 13 % of greedy's,
  // and the final active sets, hence the weights, stayed the same (docs/performance.md).
  constexpr int kRoundsWithoutProgress = 0;
  int backup = kRoundsWithoutProgress;
  const int maxPivots = 5 * n + 20;
  int pivot = 1;
  it.infeasible.resize(n);
  for (; pivot <= maxPivots; ++pivot) {
    for (int i = 0; i < n; ++i)
      if (state[i] != 0) w[i] = state[i] < 0 ? lower : upper;
    if (!steps.freeMinimiser(w, state))
      throw Error("weight solver: Gram matrix not positive definite");
    steps.gradients();
    // Which variables are infeasible, without a branch on each variable's state (which way
    // it goes is close to random): all three tests, the one of the state kept.
    int infeasible = 0;
    const double below = lower - slack, above = upper + slack;
    for (int i = 0; i < n; ++i) {
      const int si = state[i];
      const double zi = it.z[i];
      const bool outside = (zi < below) | (zi > above);
      const bool pushesUp = it.gradient[i] < -it.gradientError[i];
      const bool pushesDown = it.gradient[i] > it.gradientError[i];
      const bool flag = ((si == 0) & outside) | ((si < 0) & pushesUp) | ((si > 0) & pushesDown);
      it.infeasible[i] = flag;
      infeasible += flag;
    }
    auto isInfeasible = [&](int i) { return it.infeasible[i] != 0; };
    if (infeasible == 0) {
      w = it.z.cwiseMax(lower).cwiseMin(upper);
      return pivot;
    }
    auto exchange = [&](int i) {
      if (state[i] != 0)
        state[i] = 0;
      else
        state[i] = it.z[i] < lower ? -1 : 1;
    };
    if (infeasible < fewestInfeasible) {
      fewestInfeasible = infeasible;
      backup = kRoundsWithoutProgress;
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
    } else if (it.z[i] <= lower) {
      w[i] = lower, state[i] = -1;
    } else if (it.z[i] >= upper) {
      w[i] = upper, state[i] = 1;
    } else {
      w[i] = it.z[i];
    }
  }
  const int more = solveActiveSet(steps, it, n, lower, upper, w, state);
  return more < 0 ? -1 : pivot + more;
}

}  // namespace markerlab::detail
