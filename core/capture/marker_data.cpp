#include "core/capture/marker_data.h"

#include <limits>

#include "core/util/error.h"

namespace markerlab {

FrameMatrix inLayoutOrder(const Take& take, const Layout& layout,
                          std::vector<std::string>* ignored) {
  return markerBlocks(take.positionsMm, layoutMarkersInTake(take, layout, ignored));
}

std::vector<int> layoutMarkersInTake(const Take& take, const Layout& layout,
                                     std::vector<std::string>* ignored) {
  std::vector<int> sources(layout.markers.size());
  for (std::size_t m = 0; m < layout.markers.size(); ++m) {
    sources[m] = take.markerIndex(layout.markers[m].name);
    if (sources[m] < 0)
      throw InputError("layout marker '" + layout.markers[m].name + "' is missing from take " +
                       take.source);
  }
  if (ignored) {
    ignored->clear();
    for (const auto& name : take.markerNames)
      if (layout.indexOf(name) < 0) ignored->push_back(name);
  }
  return sources;
}

FrameMatrix markerBlocks(const FrameMatrix& positions, const std::vector<int>& markers) {
  const Eigen::Index frames = positions.rows();
  const auto count = static_cast<Eigen::Index>(markers.size());
  FrameMatrix out(frames, 3 * count);
  for (Eigen::Index f = 0; f < frames; ++f) {
    const double* from = positions.row(f).data();
    double* to = out.row(f).data();
    for (Eigen::Index i = 0; i < count; ++i) {
      const double* p = from + 3 * static_cast<Eigen::Index>(markers[i]);
      to[3 * i] = p[0];
      to[3 * i + 1] = p[1];
      to[3 * i + 2] = p[2];
    }
  }
  return out;
}

std::vector<GapReport> gapReport(const FrameMatrix& positions) {
  const int markers = static_cast<int>(positions.cols() / 3);
  std::vector<GapReport> report(markers);
  for (int m = 0; m < markers; ++m) {
    int run = 0;
    for (int f = 0; f <= positions.rows(); ++f) {
      const bool gap = f < positions.rows() && !sampleValid(positions, f, m);
      if (gap) {
        ++run;
        ++report[m].invalidFrames;
      } else if (run > 0) {
        ++report[m].runs;
        report[m].longestRun = std::max(report[m].longestRun, run);
        run = 0;
      }
    }
  }
  return report;
}

std::vector<GapFill> shortGapFills(const FrameMatrix& positions, int maxGapFrames) {
  const int frames = static_cast<int>(positions.rows());
  const int markers = static_cast<int>(positions.cols() / 3);
  std::vector<GapFill> fills;
  for (int m = 0; m < markers; ++m) {
    int lastValid = -1;
    for (int f = 0; f < frames; ++f) {
      if (!sampleValid(positions, f, m)) continue;
      const int gap = f - lastValid - 1;
      if (lastValid >= 0 && gap > 0 && gap <= maxGapFrames) {
        for (int g = lastValid + 1; g < f; ++g) {
          const double t = static_cast<double>(g - lastValid) / (f - lastValid);
          GapFill fill{g, m, {}};
          for (int a = 0; a < 3; ++a)
            fill.positionMm[a] =
                (1.0 - t) * positions(lastValid, 3 * m + a) + t * positions(f, 3 * m + a);
          fills.push_back(fill);
        }
      }
      lastValid = f;
    }
  }
  return fills;
}

int fillShortGaps(FrameMatrix& positions, int maxGapFrames) {
  const std::vector<GapFill> fills = shortGapFills(positions, maxGapFrames);
  for (const GapFill& fill : fills)
    for (int a = 0; a < 3; ++a) positions(fill.frame, 3 * fill.marker + a) = fill.positionMm[a];
  return static_cast<int>(fills.size());
}

}  // namespace markerlab
