#pragma once
// Blendshape weights solved the plain way, for tests that check core/animation/weight_solver
// against numbers it did not make: the normal equations built here from the basis, Eigen's
// Cholesky, and for bounds a textbook primal active-set method (Nocedal & Wright, Numerical
// Optimization, 16.5) started cold every frame. Slow and simple; it shares no code with the
// solver under test, only the problem as weight_solver.h states it.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <vector>

namespace markerlab::test {

// The ridge as weight_solver.h documents it: relativeRidge * trace(B^T B) / shapes of the whole
// basis (trace(B^T B) is the sum of B's squared entries).
inline double documentedRidge(const Eigen::MatrixXd& basisMm, double relativeRidge = 1e-10) {
  return relativeRidge * basisMm.squaredNorm() / static_cast<double>(basisMm.cols());
}

// H = B_S^T B_S + ridge I and c = B_S^T d_S over the markers of `markers` whose three
// coordinates are all finite in this frame (`displacementMm`: 3 per face marker of the basis).
struct NormalEquations {
  Eigen::MatrixXd h;
  Eigen::VectorXd c;
};

inline NormalEquations normalEquations(const Eigen::MatrixXd& basisMm, const double* displacementMm,
                                       const std::vector<int>& markers, double ridge) {
  const Eigen::Index shapes = basisMm.cols();
  NormalEquations e{Eigen::MatrixXd::Identity(shapes, shapes) * ridge,
                    Eigen::VectorXd::Zero(shapes)};
  for (int m : markers) {
    const Eigen::Map<const Eigen::Vector3d> d(displacementMm + 3 * m);
    if (!d.allFinite()) continue;
    const auto rows = basisMm.middleRows(3 * m, 3);
    e.h += rows.transpose() * rows;
    e.c += rows.transpose() * d;
  }
  return e;
}

// argmin 0.5 w^T H w - c^T w with lower <= w <= upper (both infinite: no bounds). Starts with
// every weight at its lower bound (the product does too, but that only picks the path: the
// answer of a strictly convex problem is unique). NaN when the method does not finish.
inline Eigen::VectorXd plainWeights(const NormalEquations& e, double lower, double upper) {
  const int n = static_cast<int>(e.c.size());
  if (!std::isfinite(lower) && !std::isfinite(upper)) return e.h.llt().solve(e.c);
  Eigen::VectorXd w = Eigen::VectorXd::Constant(n, std::isfinite(lower) ? lower : 0.0);
  std::vector<int> at(n, std::isfinite(lower) ? -1 : 0);  // -1 lower bound, +1 upper, 0 free
  for (int iteration = 0; iteration < 20 * n + 20; ++iteration) {
    // The minimiser over the free weights, the others held at their bounds.
    std::vector<int> free;
    for (int i = 0; i < n; ++i)
      if (at[i] == 0) free.push_back(i);
    const int nf = static_cast<int>(free.size());
    Eigen::VectorXd z = w;
    if (nf > 0) {
      Eigen::MatrixXd hff(nf, nf);
      Eigen::VectorXd rhs(nf);
      for (int a = 0; a < nf; ++a) {
        rhs[a] = e.c[free[a]];
        for (int j = 0; j < n; ++j)
          if (at[j] != 0) rhs[a] -= e.h(free[a], j) * w[j];
        for (int b = 0; b < nf; ++b) hff(a, b) = e.h(free[a], free[b]);
      }
      const Eigen::VectorXd zf = hff.llt().solve(rhs);
      for (int a = 0; a < nf; ++a) z[free[a]] = zf[a];
    }
    // Towards it as far as the bounds allow; a weight that meets its bound is held there.
    double step = 1.0;
    int blocking = -1;
    for (int i : free) {
      double t = 2.0;
      if (z[i] < lower) t = (w[i] - lower) / (w[i] - z[i]);
      if (z[i] > upper) t = (upper - w[i]) / (z[i] - w[i]);
      if (t < step) step = t, blocking = i;
    }
    for (int i : free) w[i] += step * (z[i] - w[i]);
    if (blocking >= 0) {
      at[blocking] = z[blocking] < lower ? -1 : 1;
      w[blocking] = at[blocking] < 0 ? lower : upper;
      continue;
    }
    // Optimal unless a held weight lowers the objective by leaving its bound (its Lagrange
    // multiplier is negative): then the most negative one is freed.
    // A multiplier within the rounding error of computing it counts as 0: a looser test
    // stops short in the directions a small set leaves flat (curved by the ridge alone).
    const Eigen::VectorXd gradient = e.h * w - e.c;
    const Eigen::VectorXd rounding = (4.0 * n * std::numeric_limits<double>::epsilon()) *
                                     (e.h.cwiseAbs() * w.cwiseAbs() + e.c.cwiseAbs());
    int leave = -1;
    double most = 0.0;
    for (int i = 0; i < n; ++i) {
      if (at[i] == 0) continue;
      const double multiplier = at[i] < 0 ? gradient[i] : -gradient[i];
      if (multiplier < -rounding[i] && multiplier < most) most = multiplier, leave = i;
    }
    if (leave < 0) return w;
    at[leave] = 0;
  }
  return Eigen::VectorXd::Constant(n, std::numeric_limits<double>::quiet_NaN());
}

// plainWeights for every frame of a take (displacements: frames x 3 per face marker, NaN gaps);
// rows of frames not used are NaN. `lower`, `upper`: 0 and 1 for "bounded", infinite for "none".
template <typename Displacements>
Eigen::MatrixXd plainTakeWeights(const Eigen::MatrixXd& basisMm, const Displacements& displacements,
                                 const std::vector<char>& frameUsed,
                                 const std::vector<int>& markers, double lower, double upper) {
  const double ridge = documentedRidge(basisMm);
  Eigen::MatrixXd w = Eigen::MatrixXd::Constant(displacements.rows(), basisMm.cols(),
                                                std::numeric_limits<double>::quiet_NaN());
  Eigen::VectorXd row(displacements.cols());
  for (Eigen::Index f = 0; f < displacements.rows(); ++f) {
    if (!frameUsed[f]) continue;
    row = displacements.row(f).transpose();
    w.row(f) = plainWeights(normalEquations(basisMm, row.data(), markers, ridge), lower, upper)
                   .transpose();
  }
  return w;
}

// Mean over the finite entries of (a - b)^2, and how many there were.
inline double meanSquaredDifference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                    long* count = nullptr) {
  double sum = 0.0;
  long n = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    const double d = a.data()[i] - b.data()[i];
    if (std::isfinite(d)) sum += d * d, ++n;
  }
  if (count) *count = n;
  return n ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace markerlab::test
