#pragma once
// Nearest points among many (a scan's 11k vertices) by a uniform grid of cells, so that a
// query looks at the few cells around it instead of every point.
#include <Eigen/Core>
#include <limits>
#include <vector>

namespace markerlab {

struct NearestPoint {
  int index = -1;  // -1 when the grid is empty
  double distance = std::numeric_limits<double>::infinity();
  double next = std::numeric_limits<double>::infinity();  // the second nearest point's distance
};

class PointGrid {
 public:
  // `points`: one column per point (mm). `cellMm` <= 0 picks a cell holding a few points on
  // average. The grid borrows nothing: the points are copied.
  explicit PointGrid(const Eigen::Matrix3Xd& points, double cellMm = 0.0);

  // The nearest point to q and the distance of the next nearest; ties go to the lower index,
  // exactly as a scan over every point in index order gives them.
  NearestPoint nearest(const Eigen::Vector3d& q) const;
  // Every point within `radiusMm` of q (inclusive), ascending.
  std::vector<int> within(const Eigen::Vector3d& q, double radiusMm) const;
  int size() const { return static_cast<int>(points_.cols()); }

 private:
  long cellOf(const Eigen::Vector3i& c) const;
  Eigen::Vector3i cellCoordinates(const Eigen::Vector3d& p) const;

  Eigen::Matrix3Xd points_;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double cell_ = 1.0;
  Eigen::Vector3i dims_ = Eigen::Vector3i::Ones();
  std::vector<int> cellStart_;  // points of cell c: order_[cellStart_[c] .. cellStart_[c+1])
  std::vector<int> order_;
};

}  // namespace markerlab
