#include "core/capture/stabilizer.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/util/error.h"
#include "core/capture/marker_data.h"
#include "core/util/parallel.h"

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
  std::vector<int> all(positions.cols() / 3);
  std::iota(all.begin(), all.end(), 0);
  return stabilise(positions, headMarkers, reference, all, 1);
}

StabilisedTake stabilise(const FrameMatrix& positions, const std::vector<int>& headMarkers,
                         const Eigen::Matrix3Xd& reference, const std::vector<int>& outputMarkers,
                         int threads) {
  const int frames = static_cast<int>(positions.rows());
  const int markers = static_cast<int>(outputMarkers.size());
  const int heads = static_cast<int>(headMarkers.size());
  StabilisedTake out;
  out.positionsMm.resize(frames, 3 * markers);
  out.frameValid.assign(frames, 0);
  // Frames are independent; the head residuals are kept per frame and summed afterwards in
  // frame order, so the totals are the same bits for any split of the frames.
  std::vector<double> residual2(static_cast<std::size_t>(frames) * heads);
  std::vector<int> residuals(frames, 0);
  constexpr int kBlock = 256;
  const int blocks = (frames + kBlock - 1) / kBlock;
  parallelFor(0, blocks, threads, [&](int block) {
    Eigen::Matrix3Xd from(3, heads), to(3, heads);
    const int end = std::min(frames, (block + 1) * kBlock);
    for (int f = block * kBlock; f < end; ++f) {
      int used = 0;
      for (int h = 0; h < heads; ++h) {
        const int m = headMarkers[h];
        if (!sampleValid(positions, f, m) || !reference.col(h).allFinite()) continue;
        from.col(used) = positions.block<1, 3>(f, 3 * m).transpose();
        to.col(used) = reference.col(h);
        ++used;
      }
      if (used < 3 || collinear(from.leftCols(used))) {
        out.positionsMm.row(f).setConstant(std::numeric_limits<double>::quiet_NaN());
        continue;
      }
      const RigidTransform t = fitRigid(from.leftCols(used), to.leftCols(used));
      for (int i = 0; i < markers; ++i) {
        const Eigen::Vector3d p = positions.block<1, 3>(f, 3 * outputMarkers[i]).transpose();
        out.positionsMm.block<1, 3>(f, 3 * i) = t.apply(p).transpose();  // NaN stays NaN
      }
      for (int i = 0; i < used; ++i)
        residual2[static_cast<std::size_t>(f) * heads + i] =
            (t.apply(from.col(i)) - to.col(i)).squaredNorm();
      residuals[f] = used;
      out.frameValid[f] = 1;
    }
  });
  double squaredSum = 0.0;
  long residualCount = 0;
  for (int f = 0; f < frames; ++f) {
    if (!out.frameValid[f]) ++out.framesSkipped;
    for (int i = 0; i < residuals[f]; ++i) {
      const double r2 = residual2[static_cast<std::size_t>(f) * heads + i];
      squaredSum += r2;
      out.headResidualMaxMm = std::max(out.headResidualMaxMm, std::sqrt(r2));
      ++residualCount;
    }
  }
  out.headResidualRmsMm = residualCount ? std::sqrt(squaredSum / residualCount) : 0.0;
  return out;
}

}  // namespace markerlab
