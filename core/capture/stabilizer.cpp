#include "core/capture/stabilizer.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstring>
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

namespace {

// Fits every frame of `positions` and writes its output markers (3 * outputMarkers.size()
// values) where `rowOut(f)` points. A frame's values are computed into a scratch row before
// any is written, so `rowOut(f)` may point into frame f's own row of `positions`. Frames are
// independent; the head residuals are kept per frame and summed afterwards in frame order, so
// the totals are the same bits for any split of the frames.
template <typename RowOut>
StabilisedTake fitFrames(const FrameMatrix& positions, const std::vector<int>& headMarkers,
                         const Eigen::Matrix3Xd& reference, const std::vector<int>& outputMarkers,
                         int threads, const RowOut& rowOut) {
  const int frames = static_cast<int>(positions.rows());
  const int markers = static_cast<int>(outputMarkers.size());
  const int heads = static_cast<int>(headMarkers.size());
  StabilisedTake out;
  out.frameValid.assign(frames, 0);
  std::vector<double> residual2(static_cast<std::size_t>(frames) * heads);
  std::vector<int> residuals(frames, 0);
  constexpr int kBlock = 256;
  const int blocks = (frames + kBlock - 1) / kBlock;
  parallelFor(0, blocks, threads, [&](int block) {
    Eigen::Matrix3Xd from(3, heads), to(3, heads);
    std::vector<double> row(static_cast<std::size_t>(3) * markers);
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
        std::fill(row.begin(), row.end(), std::numeric_limits<double>::quiet_NaN());
      } else {
        const RigidTransform t = fitRigid(from.leftCols(used), to.leftCols(used));
        for (int i = 0; i < markers; ++i) {
          const Eigen::Vector3d p = positions.block<1, 3>(f, 3 * outputMarkers[i]).transpose();
          const Eigen::Vector3d q = t.apply(p);  // NaN stays NaN
          std::copy(q.data(), q.data() + 3, row.begin() + 3 * i);
        }
        for (int i = 0; i < used; ++i)
          residual2[static_cast<std::size_t>(f) * heads + i] =
              (t.apply(from.col(i)) - to.col(i)).squaredNorm();
        residuals[f] = used;
        out.frameValid[f] = 1;
      }
      std::copy(row.begin(), row.end(), rowOut(f));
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

// Keeps the first `columns` values of every row: the rows are moved up against each other
// (row f's lead lands at f * columns, never past its own start, so in frame order nothing is
// overwritten before it is moved) and the buffer's tail is given back by a realloc, which
// shortens it in place. Eigen only reallocates a row-major matrix whose column count stays,
// so the buffer is held as one column while it shrinks; resize() to the same number of
// values keeps them.
void keepLeadingColumns(FrameMatrix& m, Eigen::Index columns) {
  const Eigen::Index rows = m.rows(), stride = m.cols();
  if (columns == stride) return;
  double* data = m.data();
  for (Eigen::Index r = 1; r < rows; ++r)
    std::memmove(data + r * columns, data + r * stride, sizeof(double) * columns);
  m.resize(rows * stride, 1);
  m.conservativeResize(rows * columns, 1);
  m.resize(rows, columns);
}

}  // namespace

StabilisedTake stabilise(const FrameMatrix& positions, const std::vector<int>& headMarkers,
                         const Eigen::Matrix3Xd& reference, const std::vector<int>& outputMarkers,
                         int threads) {
  FrameMatrix stabilised(positions.rows(), 3 * static_cast<Eigen::Index>(outputMarkers.size()));
  StabilisedTake out = fitFrames(positions, headMarkers, reference, outputMarkers, threads,
                                 [&stabilised](int f) { return stabilised.row(f).data(); });
  out.positionsMm = std::move(stabilised);
  return out;
}

StabilisedTake stabiliseInPlace(FrameMatrix& positions, const std::vector<int>& headMarkers,
                                const Eigen::Matrix3Xd& reference,
                                const std::vector<int>& outputMarkers, int threads) {
  const Eigen::Index columns = 3 * static_cast<Eigen::Index>(outputMarkers.size());
  if (columns > positions.cols())
    throw Error("stabiliseInPlace: more output markers than the take has columns for");
  StabilisedTake out = fitFrames(positions, headMarkers, reference, outputMarkers, threads,
                                 [&positions](int f) { return positions.row(f).data(); });
  keepLeadingColumns(positions, columns);
  out.positionsMm = std::move(positions);
  positions.resize(0, 0);
  return out;
}

}  // namespace markerlab
