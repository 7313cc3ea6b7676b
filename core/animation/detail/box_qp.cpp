#include "core/animation/detail/box_qp.h"

#include <algorithm>
#include <cstdint>
#include <limits>

#include "core/animation/detail/box_qp_pivoting.h"
#include "core/animation/detail/cholesky_rows.h"
#include "core/animation/detail/solver_kernels.h"

namespace markerlab {

using detail::backwardSolveRows;
using detail::choleskyRowsForward;
using detail::gradientSums;
using detail::subtractScaledAny;

BoxQpSolver::BoxQpSolver(int n) {
  resize(n);
}

void BoxQpSolver::resize(int n) {
  rhs_.resize(n);
  it_.z.resize(n);
  it_.gradient.resize(n);
  it_.gradientError.resize(n);
  it_.free.reserve(n);
}

// The minimiser z over the free variables of `state`, the bound ones held at their values in
// w, with the numbers of a fresh Cholesky factorisation of the free block (choleskyInPlace's,
// tests/reference), the factor taken from the cache when the set was seen before. The
// right-hand side c - H_FB w_B is summed across all rows at once (each row's terms still in
// column order, as the straightforward path sums them), and the bound variables at exactly 0
// are skipped: r - H_ij * 0 is r again, since r starts at c_i (never -0) and a sum that is
// not -0 never becomes -0 in round-to-nearest.
bool BoxQpSolver::solveFreeCached(const Eigen::MatrixXd& H, FreeSetFactorCache* cache,
                                  const Eigen::VectorXd& c, const Eigen::VectorXd& w,
                                  const std::vector<signed char>& state) {
  const int n = static_cast<int>(c.size());
  // The free set without a branch on each variable's state (close to random), then the
  // bound variables away from 0 (few: those at an upper bound).
  it_.free.resize(n);
  int nf = 0;
  std::uint64_t freeSet = 0;
  for (int j = 0; j < n; ++j) {
    const bool isFree = state[j] == 0;
    it_.free[nf] = j;
    nf += isFree;
    // (Beyond 64 variables there is no cache, and no bit to set.)
    if (j < FreeSetFactorCache::kMaxVariables) freeSet |= std::uint64_t{isFree} << j;
  }
  it_.free.resize(nf);
  it_.gradient = c;  // scratch: c - H_FB w_B for every row
  for (int j = 0; j < n; ++j)
    if (state[j] != 0 && w[j] != 0.0) subtractScaledAny(it_.gradient.data(), &H(0, j), w[j], n);
  it_.z = w;
  if (nf == 0) return true;
  for (int a = 0; a < nf; ++a) rhs_[a] = it_.gradient[it_.free[a]];
  const double* factor = cache ? cache->find(freeSet) : nullptr;
  if (factor) {
    choleskySolveRows(factor, nf, rhs_.data());
    keepAsPrevious(H, *cache, factor);
  } else if (!cache) {
    factorRows_.resize(static_cast<std::size_t>(nf) * static_cast<std::size_t>(nf));
    // The forward solve along with the factorisation, then the backward one.
    if (!choleskyRowsForward(H, it_.free.data(), nf, factorRows_.data(), rhs_.data())) return false;
    backwardSolveRows(factorRows_.data(), nf, rhs_.data());
  } else {
    const std::size_t length = static_cast<std::size_t>(nf) * static_cast<std::size_t>(nf);
    const bool fromPrevious = previousFactor_ && previousMatrix_ == &H && previousCache_ == cache &&
                              previousGeneration_ == cache->generation();
    // A previous factor in the cache is overwritten when the cache starts over: then the new
    // one is made beside it first.
    const bool previousInCache = fromPrevious && previousFactor_ != previousRows_.data();
    double* entry;
    if (previousInCache && cache->startsOverFor(nf)) {
      previousRows_.resize(length);
      entry = previousRows_.data();
    } else {
      entry = cache->insert(freeSet, nf);
    }
    const bool made =
        fromPrevious
            ? detail::choleskyRowsForwardFrom(
                  H, it_.free.data(), nf, entry, rhs_.data(),
                  {previousFree_.data(), static_cast<int>(previousFree_.size()), previousFactor_})
            : choleskyRowsForward(H, it_.free.data(), nf, entry, rhs_.data());
    if (!made) {
      cache->clear();  // no half-made entry stays behind
      previousFactor_ = nullptr;
      return false;
    }
    if (entry == previousRows_.data()) std::copy(entry, entry + length, cache->insert(freeSet, nf));
    backwardSolveRows(entry, nf, rhs_.data());
    keepAsPrevious(H, *cache, entry);
  }
  for (int a = 0; a < nf; ++a) it_.z[it_.free[a]] = rhs_[a];
  return true;
}

void BoxQpSolver::keepAsPrevious(const Eigen::MatrixXd& H, const FreeSetFactorCache& cache,
                                 const double* factor) {
  previousFree_ = it_.free;
  previousFactor_ = factor;
  previousMatrix_ = &H;
  previousCache_ = &cache;
  previousGeneration_ = cache.generation();
}

// H z - c and its rounding bound 4 n eps (|H| |z| + |c|), each row summed in column order from
// +0 as Eigen's matrix-vector products of the straightforward path sum it, column by column
// across the rows. Terms with z_j exactly 0 add +-0 to a sum that is never -0: skipped.
// A multiplier is taken as zero when it is within this rounding error of computing it: a
// looser tolerance would let the nearly flat directions of a small marker set (curvature = the
// ridge alone) stop short by tolerance / ridge, and the answer would depend on the warm start.
void BoxQpSolver::boundGradients(const Eigen::MatrixXd& H, const Eigen::VectorXd& c) {
  const int n = static_cast<int>(c.size());
  const double scale = 4.0 * static_cast<double>(n) * std::numeric_limits<double>::epsilon();
  gradientSums(H.data(), it_.z.data(), n, it_.gradient.data(), it_.gradientError.data());
  it_.gradient -= c;
  it_.gradientError = scale * (it_.gradientError + c.cwiseAbs());
}

// The pivoting's steps on this solver (box_qp_pivoting.h).
struct BoxQpSolver::Steps {
  BoxQpSolver& solver;
  const Eigen::MatrixXd& H;
  FreeSetFactorCache* cache;
  const Eigen::VectorXd& c;
  bool freeMinimiser(const Eigen::VectorXd& w, const std::vector<signed char>& state) {
    return solver.solveFreeCached(H, cache, c, w, state);
  }
  void gradients() { solver.boundGradients(H, c); }
};

int BoxQpSolver::solve(const Eigen::MatrixXd& H, FreeSetFactorCache* cache,
                       const Eigen::VectorXd& c, double lower, double upper, Eigen::VectorXd& w,
                       std::vector<signed char>& state) {
  const int n = static_cast<int>(c.size());
  if (static_cast<int>(rhs_.size()) < n) resize(n);
  Steps steps{*this, H, cache, c};
  return detail::solveBoxQp(steps, it_, n, lower, upper, w, state);
}

}  // namespace markerlab
