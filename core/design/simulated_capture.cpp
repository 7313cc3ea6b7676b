#include "core/design/simulated_capture.h"

#include <algorithm>

#include "core/util/random.h"

namespace markerlab {

namespace {
// Stream tags, so that the weight mix and the noise of the same seed are independent.
constexpr std::uint64_t kMixStream = 0x4D495831;    // "MIX1"
constexpr std::uint64_t kNoiseStream = 0x4E4F4953;  // "NOIS"
}  // namespace

Eigen::MatrixXd siteBasis(const Scans& scans, const std::vector<int>& vertices) {
  const int shapes = static_cast<int>(scans.shapes.size());
  Eigen::MatrixXd basis(3 * vertices.size(), shapes);
  for (std::size_t s = 0; s < vertices.size(); ++s)
    for (int i = 0; i < shapes; ++i)
      basis.block<3, 1>(3 * static_cast<Eigen::Index>(s), i) =
          (scans.shapes[i].row(vertices[s]) - scans.neutral.row(vertices[s])).transpose();
  return basis;
}

Eigen::MatrixXd builtinWeightMix(int shapes, int combinations, std::uint64_t seed) {
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(shapes + combinations, shapes);
  for (int i = 0; i < shapes; ++i) w(i, i) = 1.0;
  for (int f = 0; f < combinations; ++f) {
    Random random(seed, kMixStream, static_cast<std::uint64_t>(f));
    const int active = std::min(shapes, 2 + static_cast<int>(random.below(5)));
    for (int k = 0; k < active; ++k) {
      int shape = static_cast<int>(random.below(static_cast<std::uint64_t>(shapes)));
      while (w(shapes + f, shape) != 0.0) shape = (shape + 1) % shapes;  // distinct shapes
      w(shapes + f, shape) = 1.0 - random.uniform();  // (0, 1]
    }
  }
  return w;
}

FrameMatrix simulateDisplacements(const Eigen::MatrixXd& basisMm, const Eigen::MatrixXd& weights,
                                  double noiseMm, std::uint64_t seed) {
  FrameMatrix d = weights * basisMm.transpose();
  for (Eigen::Index f = 0; f < d.rows(); ++f) {
    Random random(seed, kNoiseStream, static_cast<std::uint64_t>(f));
    for (Eigen::Index c = 0; c < d.cols(); ++c) d(f, c) += noiseMm * random.normal();
  }
  return d;
}

}  // namespace markerlab
