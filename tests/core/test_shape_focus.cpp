// Which markers see a shape, and the frame where a shape is strongest: hand-made numbers.
#include <gtest/gtest.h>

#include <limits>

#include "core/animation/shape_focus.h"

using namespace markerlab;

TEST(ShapeFocus, MarkersSeeingAShapeAreThoseItMovesMost) {
  MocapBasis basis;
  basis.shapesMm = Eigen::MatrixXd::Zero(12, 2);  // 4 markers, 2 shapes
  // Shape 0 moves marker 2 by 5 mm (3-4-0), marker 0 by 1 mm, marker 3 by 1 mm (a tie).
  basis.shapesMm.block(6, 0, 3, 1) << 3, -4, 0;
  basis.shapesMm(0, 0) = 1;
  basis.shapesMm(11, 0) = -1;
  basis.shapesMm(4, 1) = 2;  // shape 1: marker 1 alone
  EXPECT_EQ(markersSeeingShape(basis, 0, 3), (std::vector<int>{2, 0, 3}));
  EXPECT_EQ(markersSeeingShape(basis, 1, 1), (std::vector<int>{1}));
  EXPECT_EQ(markersSeeingShape(basis, 1, 4, 0.5), (std::vector<int>{1}));
  EXPECT_EQ(markersSeeingShape(basis, 0, 10).size(), 4u);
  // Half of the largest (5 mm): marker 2 alone; markers 0 and 3 move 1 mm, marker 1 none.
  EXPECT_EQ(markersSeeingShape(basis, 0, 10, 0.5), (std::vector<int>{2}));
  EXPECT_EQ(markersSeeingShape(basis, 0, 10, 0.2), (std::vector<int>{2, 0, 3}));
  basis.shapesMm.col(1).setZero();
  EXPECT_TRUE(markersSeeingShape(basis, 1, 3).empty());  // moves nothing: points at nothing
  EXPECT_TRUE(markersSeeingShape(basis, 2, 3).empty());
  EXPECT_TRUE(markersSeeingShape(basis, -1, 3).empty());
}

TEST(ShapeFocus, StrongestFrameSkipsUnsolvedFrames) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd w(4, 2);
  w << 0.1, 0.0,  //
      nan, nan,   // a frame that was not solved
      0.7, 0.2,   //
      0.7, 0.9;
  EXPECT_EQ(strongestFrame(w, 0), 2);  // the first of the two 0.7
  EXPECT_EQ(strongestFrame(w, 1), 3);
  EXPECT_EQ(strongestFrame(w, 2), -1);
  Eigen::MatrixXd unsolved = Eigen::MatrixXd::Constant(3, 1, nan);
  EXPECT_EQ(strongestFrame(unsolved, 0), -1);
}
