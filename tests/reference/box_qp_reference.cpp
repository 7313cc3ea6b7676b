#include "tests/reference/box_qp_reference.h"

#include <cmath>
#include <limits>

namespace markerlab::reference {

// The factor is kept as U = L^T in the upper triangle: every inner product then runs down
// two contiguous columns of the column-major storage.
bool choleskyInPlace(Eigen::MatrixXd& a, int n) {
  for (int j = 0; j < n; ++j) {
    const double* uj = &a(0, j);
    double d = a(j, j);
    for (int k = 0; k < j; ++k) d -= uj[k] * uj[k];
    if (!(d > 0.0)) return false;
    d = std::sqrt(d);
    a(j, j) = d;
    for (int i = j + 1; i < n; ++i) {
      const double* ui = &a(0, i);
      double s = a(j, i);
      for (int k = 0; k < j; ++k) s -= uj[k] * ui[k];
      a(j, i) = s / d;
    }
  }
  return true;
}

void choleskySolveInPlace(const Eigen::MatrixXd& factor, int n, double* b) {
  // U^T y = b, then U x = y.
  for (int i = 0; i < n; ++i) {
    const double* ui = &factor(0, i);
    double s = b[i];
    for (int k = 0; k < i; ++k) s -= ui[k] * b[k];
    b[i] = s / ui[i];
  }
  for (int i = n - 1; i >= 0; --i) {
    double s = b[i];
    for (int k = i + 1; k < n; ++k) s -= factor(i, k) * b[k];
    b[i] = s / factor(i, i);
  }
}

struct StraightforwardBoxQp::Steps {
  StraightforwardBoxQp& solver;
  const Eigen::MatrixXd& H;
  const Eigen::VectorXd& c;
  bool freeMinimiser(const Eigen::VectorXd& w, const std::vector<signed char>& state) {
    return solver.solveFree(H, c, w, state);
  }
  void gradients() { solver.gradients(H, c); }
};

StraightforwardBoxQp::StraightforwardBoxQp(int n) {
  resize(n);
}

void StraightforwardBoxQp::resize(int n) {
  factor_.resize(n, n);
  rhs_.resize(n);
  it_.z.resize(n);
  it_.gradient.resize(n);
  it_.gradientError.resize(n);
  it_.free.reserve(n);
}

bool StraightforwardBoxQp::solveFree(const Eigen::MatrixXd& H, const Eigen::VectorXd& c,
                                     const Eigen::VectorXd& w,
                                     const std::vector<signed char>& state) {
  const int n = static_cast<int>(c.size());
  it_.free.clear();
  for (int i = 0; i < n; ++i)
    if (state[i] == 0) it_.free.push_back(i);
  const int nf = static_cast<int>(it_.free.size());
  it_.z = w;
  if (nf == 0) return true;
  for (int a = 0; a < nf; ++a) {
    const int i = it_.free[a];
    double r = c[i];
    for (int j = 0; j < n; ++j)
      if (state[j] != 0) r -= H(i, j) * w[j];
    rhs_[a] = r;
    for (int b = 0; b <= a; ++b) factor_(b, a) = H(it_.free[b], i);
  }
  if (!choleskyInPlace(factor_, nf)) return false;
  choleskySolveInPlace(factor_, nf, rhs_.data());
  for (int a = 0; a < nf; ++a) it_.z[it_.free[a]] = rhs_[a];
  return true;
}

void StraightforwardBoxQp::gradients(const Eigen::MatrixXd& H, const Eigen::VectorXd& c) {
  it_.gradient.noalias() = H * it_.z;
  it_.gradient -= c;
  const double scale = 4.0 * static_cast<double>(c.size()) * std::numeric_limits<double>::epsilon();
  it_.gradientError.noalias() = H.cwiseAbs() * it_.z.cwiseAbs();
  it_.gradientError = scale * (it_.gradientError + c.cwiseAbs());
}

int StraightforwardBoxQp::solve(const Eigen::MatrixXd& H, const Eigen::VectorXd& c, double lower,
                                double upper, Eigen::VectorXd& w, std::vector<signed char>& state) {
  const int n = static_cast<int>(c.size());
  if (factor_.rows() < n) resize(n);
  Steps steps{*this, H, c};
  return detail::solveBoxQp(steps, it_, n, lower, upper, w, state);
}

}  // namespace markerlab::reference
