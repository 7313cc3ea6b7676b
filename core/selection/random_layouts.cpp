#include "core/selection/random_layouts.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/util/random.h"

namespace markerlab {

namespace {

// Kept apart from PFA's (seed, k, restart) streams, whose k never reaches this.
constexpr std::uint64_t kRandomLayoutStream = 1u << 20;

}  // namespace

std::vector<std::vector<int>> randomUnitLayouts(const std::vector<int>& unitSizes, int markers,
                                                int draws, std::uint64_t seed) {
  std::vector<std::vector<int>> out;
  const int units = static_cast<int>(unitSizes.size());
  for (int d = 0; d < draws; ++d) {
    Random random(seed, kRandomLayoutStream + static_cast<std::uint64_t>(markers),
                  static_cast<std::uint64_t>(d));
    for (int attempt = 0; attempt < 32; ++attempt) {
      // A uniform permutation (Fisher-Yates), then units in its order while they fit.
      std::vector<int> order(units);
      std::iota(order.begin(), order.end(), 0);
      for (int i = units - 1; i > 0; --i)
        std::swap(order[i], order[random.below(static_cast<std::uint64_t>(i) + 1)]);
      std::vector<int> set;
      int left = markers;
      for (int u : order) {
        if (left == 0) break;
        if (unitSizes[u] <= left) set.push_back(u), left -= unitSizes[u];
      }
      if (left != 0) continue;
      std::sort(set.begin(), set.end());
      out.push_back(std::move(set));
      break;
    }
  }
  return out;
}

double quantile(std::vector<double> values, double p) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double h = (static_cast<double>(values.size()) - 1.0) * std::clamp(p, 0.0, 1.0);
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

}  // namespace markerlab
