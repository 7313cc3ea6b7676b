#include "io/c3d/points.h"

#include <cmath>
#include <limits>

namespace markerlab::c3d {

namespace {

// One pass over the frames, instantiated per processor and storage so that the inner loop
// has no branches on either; writes straight into the take's row-major storage.
template <Processor P, bool Float>
long decode(const unsigned char* data, std::size_t frameBytes, Eigen::Index first,
            Eigen::Index frames, [[maybe_unused]] float scale, double factor, Take& take,
            Eigen::MatrixXf* residualWords) {
  long nonFinite = 0;
  constexpr std::size_t kValue = Float ? 4 : 2;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const int points = take.markerCount();
  for (Eigen::Index f = first; f < first + frames; ++f) {
    const unsigned char* s = data + static_cast<std::size_t>(f - first) * frameBytes;
    double* row = take.positionsMm.data() + f * take.positionsMm.cols();
    for (int m = 0; m < points; ++m, s += 4 * kValue) {
      double x, y, z;
      float word;
      if constexpr (Float) {
        x = loadF32<P>(s);
        y = loadF32<P>(s + 4);
        z = loadF32<P>(s + 8);
        word = loadF32<P>(s + 12);
      } else {
        // Scaled in single precision, as the writers of float files do: c3d.org's float
        // variants hold exactly float(raw * scale), so both storages decode to the same
        // numbers. The rounding (< 1e-4 mm at 2 m) is far below the integer step anyway.
        x = static_cast<float>(loadI16<P>(s)) * scale;
        y = static_cast<float>(loadI16<P>(s + 2)) * scale;
        z = static_cast<float>(loadI16<P>(s + 4)) * scale;
        word = loadI16<P>(s + 6);
      }
      // An invalid sample's coordinates are meaningless (usually 0): a gap is NaN, never 0.
      // `!(word >= 0)` also catches a NaN word.
      const bool finite = std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
      const bool valid = word >= 0.0f && finite;
      if (word >= 0.0f && !finite) ++nonFinite;
      row[3 * m] = valid ? x * factor : nan;
      row[3 * m + 1] = valid ? y * factor : nan;
      row[3 * m + 2] = valid ? z * factor : nan;
      if (residualWords) (*residualWords)(f, m) = word;
    }
  }
  return nonFinite;
}

template <Processor P>
long decode(bool floatStorage, const unsigned char* data, std::size_t frameBytes,
            Eigen::Index first, Eigen::Index frames, float scale, double factor, Take& take,
            Eigen::MatrixXf* residualWords) {
  if (floatStorage)
    return decode<P, true>(data, frameBytes, first, frames, scale, factor, take, residualWords);
  return decode<P, false>(data, frameBytes, first, frames, scale, factor, take, residualWords);
}

}  // namespace

long decodePoints(Processor processor, bool floatStorage, const unsigned char* data,
                  std::size_t frameBytes, Eigen::Index first, Eigen::Index frames, float scale,
                  double unitFactor, Take& take, Eigen::MatrixXf* residualWords) {
  switch (processor) {
    case Processor::Dec:
      return decode<Processor::Dec>(floatStorage, data, frameBytes, first, frames, scale,
                                    unitFactor, take, residualWords);
    case Processor::Mips:
      return decode<Processor::Mips>(floatStorage, data, frameBytes, first, frames, scale,
                                     unitFactor, take, residualWords);
    case Processor::Intel:
      break;
  }
  return decode<Processor::Intel>(floatStorage, data, frameBytes, first, frames, scale, unitFactor,
                                  take, residualWords);
}

}  // namespace markerlab::c3d
