#pragma once
// What the 3D views show of an actor: the neutral scan, where each marker sits on it, and the
// morph that animates the head from blendshape weights (Curio et al. 2006: a linear
// combination of the parallel blendshape scans).
#include <Eigen/Core>
#include <vector>

#include "core/study/study.h"

namespace markerlab {

using MarkerRestMm = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct HeadModel {
  bool hasScan = false;
  VertexMatrix neutral;  // empty without a scan
  TriangleMatrix triangles;
  MarkerRestMm markers;      // one row per layout marker: on the scan, else in the head frame
  std::vector<char> placed;  // 0 where a marker's position is unknown (NaN row)
};

// Markers with a layout `vertex` sit on that vertex. Others are placed from the stabilised
// rest pose of the first take (the basis neutral frame when there is a basis), registered to
// the scan by a rigid fit on the markers that do have vertices (3 or more needed); without a
// scan, the rest pose itself is shown.
HeadModel makeHeadModel(const Actor& actor);

// out = neutral + sum_s weights[s] * (shape_s - neutral), as one matrix-vector product over a
// precomputed delta matrix, so that playback morphs an 11k-vertex head well within a frame.
class HeadMorph {
 public:
  HeadMorph() = default;
  explicit HeadMorph(const Scans& scans);
  int shapeCount() const { return static_cast<int>(deltas_.cols()); }
  // weights: one per shape in Scans::shapeNames order; NaN weights count as 0.
  void apply(const Eigen::VectorXd& weights, VertexMatrix& out) const;

 private:
  Eigen::VectorXd neutral_;  // 3 * vertices
  Eigen::MatrixXd deltas_;   // 3 * vertices x shapes
};

}  // namespace markerlab
