#include "core/util/random.h"

#include <cmath>
#include <numbers>

namespace markerlab {

double Random::normal() {
  if (haveSpare_) {
    haveSpare_ = false;
    return spare_;
  }
  double u1 = uniform();
  while (u1 <= 0.0) u1 = uniform();
  const double u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  spare_ = r * std::sin(2.0 * std::numbers::pi * u2);
  haveSpare_ = true;
  return r * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace markerlab
