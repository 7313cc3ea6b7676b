#pragma once
// Where one blendshape of the mocap basis shows: the face markers it moves most, and the frame
// of a take in which the complete set's weight of that shape is largest. The per-expression
// error view uses them to point at the markers that see a badly recovered shape, and at the
// moment of the performance where that shape matters.
#include <Eigen/Core>
#include <vector>

#include "core/animation/basis.h"

namespace markerlab {

// The face markers (indices into the basis's face markers) with the largest displacement in
// the shape (Euclidean norm of their 3 rows in the shape's column, mm), largest first, ties to
// the lower index: at most `count`, and only those moved at least `minFraction` of the
// largest displacement (a shape that moves two markers points at two, not at the two and
// their still neighbours). None for a shape outside the basis or one that moves nothing.
std::vector<int> markersSeeingShape(const MocapBasis& basis, int shape, int count,
                                    double minFraction = 0.0);

// The frame (row of `weights`, frames x shapes) with the largest weight of `shape`, skipping
// rows that are not finite there (frames that were not solved); the first such frame on ties.
// -1 when no frame has a finite weight or the shape is outside the matrix.
int strongestFrame(const Eigen::MatrixXd& weights, int shape);

}  // namespace markerlab
