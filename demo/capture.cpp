#include "demo/detail/capture.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "core/util/error.h"
#include "demo/detail/capture_settings.h"

namespace markerlab {

MarkerPositionsMm demoMarkerPositionsMm(const Scans& scans, const Layout& layout,
                                        const Eigen::VectorXd& weights, const HeadPose& pose) {
  const int shapeCount = static_cast<int>(scans.shapes.size());
  if (weights.size() != shapeCount)
    throw InputError(std::to_string(weights.size()) + " weights for " + std::to_string(shapeCount) +
                     " shapes");
  MarkerPositionsMm out(static_cast<Eigen::Index>(layout.markers.size()), 3);
  for (std::size_t m = 0; m < layout.markers.size(); ++m) {
    const auto& marker = layout.markers[m];
    if (!marker.vertex || *marker.vertex >= scans.vertexCount())
      throw InputError("marker '" + marker.name + "' has no vertex in the scan");
    const int v = *marker.vertex;
    // Explicit sums in a fixed order keep the result identical whatever Eigen vectorises.
    double p[3];
    for (int a = 0; a < 3; ++a) {
      const double n = scans.neutral(v, a);
      double sum = n;
      for (int i = 0; i < shapeCount; ++i)
        if (weights[i] != 0.0) sum += weights[i] * (scans.shapes[i](v, a) - n);
      p[a] = sum;
    }
    for (int a = 0; a < 3; ++a)
      out(static_cast<Eigen::Index>(m), a) = pose.rotation(a, 0) * p[0] +
                                             pose.rotation(a, 1) * p[1] +
                                             pose.rotation(a, 2) * p[2] + pose.translationMm[a];
  }
  return out;
}

namespace demo {

std::vector<int> columnOrder(const Layout& layout, ColumnOrder order, Random& rng) {
  std::vector<int> columns(layout.markers.size());
  for (std::size_t i = 0; i < columns.size(); ++i) columns[i] = static_cast<int>(i);
  if (order == ColumnOrder::Alphabetical)
    std::sort(columns.begin(), columns.end(),
              [&](int a, int b) { return layout.markers[a].name < layout.markers[b].name; });
  if (order == ColumnOrder::Shuffled)
    for (std::size_t i = columns.size() - 1; i > 0; --i)
      std::swap(columns[i], columns[rng.below(i + 1)]);
  return columns;
}

Take capture(std::string source, const Scans& scans, const Layout& layout,
             const std::vector<int>& columns, const DemoTakeTruth& truth, Random& noise) {
  Take take;
  take.source = std::move(source);
  take.rateHz = kDemoRateHz;
  for (int m : columns) take.markerNames.push_back(layout.markers[m].name);
  const int frames = static_cast<int>(truth.weights.values.rows());
  take.positionsMm.resize(frames, 3 * static_cast<Eigen::Index>(columns.size()));
  for (int fr = 0; fr < frames; ++fr) {
    const MarkerPositionsMm clean = demoMarkerPositionsMm(
        scans, layout, truth.weights.values.row(fr).transpose(), truth.headPoses[fr]);
    for (std::size_t c = 0; c < columns.size(); ++c)
      for (int a = 0; a < 3; ++a)
        take.positionsMm(fr, 3 * static_cast<Eigen::Index>(c) + a) =
            clean(columns[c], a) + kDemoNoiseSigmaMm * noise.normal();
  }
  return take;
}

void punchGaps(Take& take, const Layout& layout, const std::vector<bool>& gapFree, Random& rng) {
  std::vector<int> faceColumns;
  for (int c = 0; c < take.markerCount(); ++c)
    if (layout.markers[layout.indexOf(take.markerNames[c])].role == MarkerRole::Face)
      faceColumns.push_back(c);
  const int frames = take.frameCount();
  const long target =
      std::lround(kDemoGapFraction * frames * static_cast<double>(faceColumns.size()));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  long invalid = 0;
  for (int attempt = 0; invalid < target && attempt < 100000; ++attempt) {
    const int column = faceColumns[rng.below(faceColumns.size())];
    const int length =
        kDemoGapMinFrames + static_cast<int>(rng.below(kDemoGapMaxFrames - kDemoGapMinFrames + 1));
    const int start = static_cast<int>(rng.below(static_cast<std::uint64_t>(frames - length + 1)));
    bool free = true;
    for (int fr = std::max(0, start - 1); fr <= std::min(frames - 1, start + length); ++fr)
      free = free && take.valid(fr, column);
    for (int fr = start; fr < start + length; ++fr) free = free && !gapFree[fr];
    if (!free) continue;
    for (int fr = start; fr < start + length; ++fr)
      for (int a = 0; a < 3; ++a) take.positionsMm(fr, 3 * column + a) = nan;
    invalid += length;
  }
}

}  // namespace demo
}  // namespace markerlab
