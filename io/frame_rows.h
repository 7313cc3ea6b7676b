#pragma once
// A take's frames appended one at a time, for the text readers that do not know the count
// before the end. Internal to io.
#include <Eigen/Core>
#include <algorithm>

#include "core/capture/take.h"

namespace markerlab {

// The rows of `matrix` (row-major, `columns` wide) grow by doubling: Eigen reallocates a
// row-major matrix whose column count stays, and realloc moves a large block's pages instead
// of copying them, so a long take is built without a second copy of its samples. finish()
// cuts the matrix to the rows appended.
class FrameRows {
 public:
  FrameRows(FrameMatrix& matrix, Eigen::Index columns) : matrix_(matrix), columns_(columns) {
    matrix_.resize(0, columns_);
  }
  // The new frame's row, uninitialised.
  double* append() {
    if (rows_ == matrix_.rows())
      matrix_.conservativeResize(std::max<Eigen::Index>(1024, 2 * matrix_.rows()), columns_);
    return matrix_.row(rows_++).data();
  }
  void finish() { matrix_.conservativeResize(rows_, columns_); }

 private:
  FrameMatrix& matrix_;
  Eigen::Index columns_;
  Eigen::Index rows_ = 0;
};

}  // namespace markerlab
