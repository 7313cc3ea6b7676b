#include "core/util/point_grid.h"

#include <algorithm>
#include <cmath>

namespace markerlab {

PointGrid::PointGrid(const Eigen::Matrix3Xd& points, double cellMm) : points_(points) {
  const int n = size();
  if (n == 0) {
    cellStart_.assign(2, 0);
    return;
  }
  origin_ = points_.rowwise().minCoeff();
  const Eigen::Vector3d extent = (points_.rowwise().maxCoeff() - origin_).cwiseMax(1e-9);
  if (cellMm <= 0) {
    // About 4 points per occupied cell for a surface: cells of the mean spacing times 2.
    const double area = std::max({extent.x() * extent.y(), extent.y() * extent.z(),
                                  extent.x() * extent.z()});
    cellMm = std::max(2.0 * std::sqrt(area / n), 1e-6);
  }
  cell_ = cellMm;
  for (int a = 0; a < 3; ++a)
    dims_[a] = static_cast<int>(std::min(1024.0, std::floor(extent[a] / cell_) + 1));
  const long cells = static_cast<long>(dims_.x()) * dims_.y() * dims_.z();
  std::vector<long> cellOfPoint(n);
  cellStart_.assign(cells + 1, 0);
  for (int i = 0; i < n; ++i) {
    cellOfPoint[i] = cellOf(cellCoordinates(points_.col(i)));
    ++cellStart_[cellOfPoint[i] + 1];
  }
  for (long c = 0; c < cells; ++c) cellStart_[c + 1] += cellStart_[c];
  order_.assign(n, 0);
  std::vector<int> fill(cellStart_.begin(), cellStart_.end() - 1);
  for (int i = 0; i < n; ++i) order_[fill[cellOfPoint[i]]++] = i;  // ascending within a cell
}

Eigen::Vector3i PointGrid::cellCoordinates(const Eigen::Vector3d& p) const {
  Eigen::Vector3i c;
  for (int a = 0; a < 3; ++a)
    c[a] = std::clamp(static_cast<int>(std::floor((p[a] - origin_[a]) / cell_)), 0, dims_[a] - 1);
  return c;
}

long PointGrid::cellOf(const Eigen::Vector3i& c) const {
  return (static_cast<long>(c.z()) * dims_.y() + c.y()) * dims_.x() + c.x();
}

NearestPoint PointGrid::nearest(const Eigen::Vector3d& q) const {
  NearestPoint best;
  if (size() == 0) return best;
  const Eigen::Vector3i centre = cellCoordinates(q);
  // Distance from q to the grid's box: rings closer than that hold nothing.
  const Eigen::Vector3d lo = origin_, hi = origin_ + cell_ * dims_.cast<double>();
  const double outside = (q.cwiseMax(lo).cwiseMin(hi) - q).norm();
  const int maxRing = dims_.maxCoeff();
  for (int ring = 0; ring <= maxRing; ++ring) {
    // Every point in ring r or beyond is at least (r - 1) cells away from q along some axis.
    if (ring > 0 && best.next <= std::max(outside, (ring - 1) * cell_)) break;
    for (int z = centre.z() - ring; z <= centre.z() + ring; ++z) {
      if (z < 0 || z >= dims_.z()) continue;
      for (int y = centre.y() - ring; y <= centre.y() + ring; ++y) {
        if (y < 0 || y >= dims_.y()) continue;
        for (int x = centre.x() - ring; x <= centre.x() + ring; ++x) {
          if (x < 0 || x >= dims_.x()) continue;
          const int chebyshev = std::max({std::abs(x - centre.x()), std::abs(y - centre.y()),
                                          std::abs(z - centre.z())});
          if (chebyshev != ring) continue;
          const long c = cellOf({x, y, z});
          for (int k = cellStart_[c]; k < cellStart_[c + 1]; ++k) {
            const int i = order_[k];
            const double d = (points_.col(i) - q).norm();
            if (d < best.distance || (d == best.distance && i < best.index)) {
              best.next = best.distance;
              best.distance = d;
              best.index = i;
            } else if (d < best.next) {
              best.next = d;
            }
          }
        }
      }
    }
  }
  return best;
}

std::vector<int> PointGrid::within(const Eigen::Vector3d& q, double radiusMm) const {
  std::vector<int> out;
  if (size() == 0) return out;
  const Eigen::Vector3i lo = cellCoordinates(q - Eigen::Vector3d::Constant(radiusMm));
  const Eigen::Vector3i hi = cellCoordinates(q + Eigen::Vector3d::Constant(radiusMm));
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const long c = cellOf({x, y, z});
        for (int k = cellStart_[c]; k < cellStart_[c + 1]; ++k)
          if ((points_.col(order_[k]) - q).norm() <= radiusMm) out.push_back(order_[k]);
      }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace markerlab
