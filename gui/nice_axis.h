#pragma once
// Axis ranges that end on a round tick: the charts' value axes start at 0 and end at the first
// tick of 1, 2 or 5 times a power of ten at or above the largest value, with room for its
// marker (data peaking at 4.8 ends at 6, not at Qt's applyNiceNumbers' 10).
#include <algorithm>
#include <cmath>

namespace markerlab::gui {

// A tick step of 1, 2 or 5 times a power of ten that gives at most ~maxTicks intervals.
inline double niceStep(double span, double maxTicks) {
  if (!(span > 0)) return 1.0;
  const double raw = span / maxTicks;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (double f : {1.0, 2.0, 5.0})
    if (f * decade >= raw * (1 - 1e-12)) return f * decade;
  return 10.0 * decade;
}

struct NiceRange {
  double max = 1.0, step = 0.2;
};

// [0, max] for values up to `largest` (1 when there is none), about 5 ticks.
inline NiceRange niceRangeFromZero(double largest) {
  const double top = largest > 0 && std::isfinite(largest) ? largest : 1.0;
  const double step = niceStep(top, 5.0);
  double max = std::ceil(top / step * (1 - 1e-9)) * step;
  if (max < top * 1.02) max += step;  // room for the top marker
  return {max, step};
}

}  // namespace markerlab::gui
