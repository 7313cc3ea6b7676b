#include "core/animation/shape_focus.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace markerlab {

std::vector<int> markersSeeingShape(const MocapBasis& basis, int shape, int count,
                                    double minFraction) {
  if (shape < 0 || shape >= basis.shapesMm.cols() || count <= 0) return {};
  const int markers = static_cast<int>(basis.shapesMm.rows() / 3);
  std::vector<double> moved(markers);
  for (int m = 0; m < markers; ++m) moved[m] = basis.shapesMm.block(3 * m, shape, 3, 1).norm();
  std::vector<int> order(markers);
  std::iota(order.begin(), order.end(), 0);
  // Stable: equal displacements keep the layout order, so the answer never depends on the sort.
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return moved[a] > moved[b]; });
  order.resize(std::min(count, markers));
  if (order.empty() || !(moved[order.front()] > 0.0)) return {};
  const double limit = minFraction * moved[order.front()];
  while (!order.empty() && moved[order.back()] < limit) order.pop_back();
  return order;
}

int strongestFrame(const Eigen::MatrixXd& weights, int shape) {
  if (shape < 0 || shape >= weights.cols()) return -1;
  int best = -1;
  for (Eigen::Index f = 0; f < weights.rows(); ++f) {
    const double w = weights(f, shape);
    if (std::isfinite(w) && (best < 0 || w > weights(best, shape))) best = static_cast<int>(f);
  }
  return best;
}

}  // namespace markerlab
