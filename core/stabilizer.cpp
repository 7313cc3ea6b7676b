#include "stabilizer.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <limits>

#include "error.h"
#include "marker_data.h"

namespace markerlab {

RigidTransform fitRigid(const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to) {
  if (from.cols() < 3 || from.cols() != to.cols())
    throw Error("fitRigid needs at least 3 corresponding points");
  const Eigen::Vector3d fromMean = from.rowwise().mean();
  const Eigen::Vector3d toMean = to.rowwise().mean();
  const Eigen::Matrix3d covariance =
      (to.colwise() - toMean) * (from.colwise() - fromMean).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  // A reflection would fit mirror-imaged markers; a head never turns inside out.
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) d(2, 2) = -1.0;
  RigidTransform t;
  t.rotation = svd.matrixU() * d * svd.matrixV().transpose();
  t.translation = toMean - t.rotation * fromMean;
  return t;
}

bool collinear(const Eigen::Matrix3Xd& points) {
  const Eigen::Matrix3Xd centred = points.colwise() - points.rowwise().mean();
  const Eigen::Vector3d spread =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(centred * centred.transpose())
          .eigenvalues();  // ascending
  // Within about 1 % of their extent of a line (or a point), the markers leave the rotation
  // about that line to the noise.
  return !(spread[1] > 1e-4 * spread[2]);
}

Eigen::Matrix3Xd markerColumns(const FrameMatrix& positions, int frame,
                               const std::vector<int>& markers) {
  Eigen::Matrix3Xd out(3, markers.size());
  for (std::size_t i = 0; i < markers.size(); ++i)
    out.col(static_cast<int>(i)) = positions.block<1, 3>(frame, 3 * markers[i]).transpose();
  return out;
}

StabilisedTake stabilise(const FrameMatrix& positions, const std::vector<int>& headMarkers,
                         const Eigen::Matrix3Xd& reference) {
  const int frames = static_cast<int>(positions.rows());
  const int markers = static_cast<int>(positions.cols() / 3);
  StabilisedTake out;
  out.positionsMm.resize(frames, positions.cols());
  out.frameValid.assign(frames, 0);
  double squaredSum = 0.0;
  long residualCount = 0;
  Eigen::Matrix3Xd from(3, headMarkers.size()), to(3, headMarkers.size());
  for (int f = 0; f < frames; ++f) {
    int used = 0;
    for (std::size_t h = 0; h < headMarkers.size(); ++h) {
      const int m = headMarkers[h];
      if (!sampleValid(positions, f, m) || !reference.col(static_cast<int>(h)).allFinite())
        continue;
      from.col(used) = positions.block<1, 3>(f, 3 * m).transpose();
      to.col(used) = reference.col(static_cast<int>(h));
      ++used;
    }
    if (used < 3 || collinear(from.leftCols(used))) {
      out.positionsMm.row(f).setConstant(std::numeric_limits<double>::quiet_NaN());
      ++out.framesSkipped;
      continue;
    }
    const RigidTransform t = fitRigid(from.leftCols(used), to.leftCols(used));
    for (int m = 0; m < markers; ++m) {
      const Eigen::Vector3d p = positions.block<1, 3>(f, 3 * m).transpose();
      out.positionsMm.block<1, 3>(f, 3 * m) = t.apply(p).transpose();  // NaN stays NaN
    }
    for (int i = 0; i < used; ++i) {
      const double r2 = (t.apply(from.col(i)) - to.col(i)).squaredNorm();
      squaredSum += r2;
      out.headResidualMaxMm = std::max(out.headResidualMaxMm, std::sqrt(r2));
      ++residualCount;
    }
    out.frameValid[f] = 1;
  }
  out.headResidualRmsMm = residualCount ? std::sqrt(squaredSum / residualCount) : 0.0;
  return out;
}

}  // namespace markerlab
