#include "core/design/face_frame.h"

#include <Eigen/Geometry>
#include <algorithm>

#include "core/util/error.h"

namespace markerlab {

std::vector<double> largestShapeMotion(const Scans& scans) {
  std::vector<double> motion(scans.vertexCount(), 0.0);
  for (const VertexMatrix& shape : scans.shapes)
    for (int v = 0; v < scans.vertexCount(); ++v)
      motion[v] = std::max(motion[v], (shape.row(v) - scans.neutral.row(v)).norm());
  return motion;
}

Eigen::Vector3d FaceFrame::local(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d q = p - centre;
  return {q.dot(left), q.dot(up), q.dot(forward)};
}

FaceFrame faceFrame(const Scans& scans, const VertexMatrix& normals,
                    const std::vector<double>& motion, double minMotionMm) {
  const Eigen::Matrix3Xd p = scans.neutral.transpose();
  if (p.cols() < 3) throw InputError(scans.neutralSource + ": too few vertices for a face");
  // The plane of a subsample first (the wrong principal axes reflect the head into its empty
  // inside, where nearest-vertex queries are slow), then refined on every vertex.
  const Eigen::Index stride = std::max<Eigen::Index>(1, p.cols() / 1500);
  Eigen::Matrix3Xd sample(3, (p.cols() + stride - 1) / stride);
  for (Eigen::Index i = 0; i < sample.cols(); ++i) sample.col(i) = p.col(i * stride);
  FaceFrame f;
  f.plane = refineMirrorPlane(p, PointGrid(p), fitMirrorPlane(sample, PointGrid(sample))).oriented();
  Eigen::Vector3d normalSum = Eigen::Vector3d::Zero(), centroid = Eigen::Vector3d::Zero();
  int moving = 0, most = 0;
  for (int v = 0; v < scans.vertexCount(); ++v) {
    if (motion[v] > motion[most]) most = v;
    if (motion[v] <= minMotionMm) continue;
    normalSum += normals.row(v).transpose();
    centroid += p.col(v);
    ++moving;
  }
  if (moving == 0)
    throw InputError(scans.neutralSource + ": no shape moves a vertex by more than " +
                     std::to_string(minMotionMm) + " mm: there is no face to put markers on");
  centroid /= moving;
  const Eigen::Vector3d& lateral = f.plane.n;
  f.forward = (normalSum - normalSum.dot(lateral) * lateral).normalized();
  f.up = lateral.cross(f.forward).normalized();
  if (f.up.dot(p.col(most) - centroid) > 0) f.up = -f.up;
  f.left = f.up.cross(f.forward);
  f.centre = centroid - f.plane.signedDistance(centroid) * lateral;
  return f;
}

std::vector<int> mirrorPartners(const Eigen::Matrix3Xd& vertices, const PointGrid& grid,
                                const MirrorPlane& plane, double toleranceMm) {
  std::vector<int> partner(vertices.cols(), -1);
  for (Eigen::Index v = 0; v < vertices.cols(); ++v) {
    const NearestPoint q = grid.nearest(plane.reflect(vertices.col(v)));
    if (q.index >= 0 && q.distance <= toleranceMm) partner[v] = q.index;
  }
  return partner;
}

}  // namespace markerlab
