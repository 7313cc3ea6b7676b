#pragma once
// A take: one recording of marker trajectories, frames x markers x 3, in millimetres.
#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

namespace markerlab {

// Frame f, marker m, axis a is at (f, 3 * m + a). Row-major so that one frame is contiguous.
using FrameMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct Take {
  std::string source;                    // where it came from (a path), for messages
  std::vector<std::string> markerNames;  // column order of positionsMm, 3 columns each
  FrameMatrix positionsMm;               // NaN marks a gap (an invalid sample), never 0
  double rateHz = 0.0;

  int frameCount() const { return static_cast<int>(positionsMm.rows()); }
  int markerCount() const { return static_cast<int>(markerNames.size()); }
  bool valid(int frame, int marker) const {
    return std::isfinite(positionsMm(frame, 3 * marker)) &&
           std::isfinite(positionsMm(frame, 3 * marker + 1)) &&
           std::isfinite(positionsMm(frame, 3 * marker + 2));
  }
  Eigen::Vector3d position(int frame, int marker) const {
    return positionsMm.block<1, 3>(frame, 3 * marker).transpose();
  }
  // -1 when the take has no such marker.
  int markerIndex(const std::string& name) const;
};

}  // namespace markerlab
