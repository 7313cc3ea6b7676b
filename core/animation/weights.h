#pragma once
// Blendshape weights over the frames of a take: what drives the 3D head.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace markerlab {

struct WeightTable {
  std::vector<std::string> shapeNames;  // column order
  std::vector<int> frames;              // 0-based frame index of each row
  Eigen::MatrixXd values;               // frames x shapes

  int shapeIndex(const std::string& name) const;  // -1 when absent
};

}  // namespace markerlab
