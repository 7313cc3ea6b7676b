#pragma once
// The actor's parallel blendshapes: a neutral 3D scan and one scan per expression, all with
// the same topology, so that the head is animated by morphing vertex positions.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace markerlab {

using VertexMatrix = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;  // mm
using TriangleMatrix = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct Scans {
  std::string neutralSource;
  VertexMatrix neutral;
  TriangleMatrix triangles;  // of the neutral; every shape shares them
  std::vector<std::string> shapeNames;
  std::vector<VertexMatrix> shapes;  // absolute positions, parallel to neutral

  int vertexCount() const { return static_cast<int>(neutral.rows()); }
  int shapeIndex(const std::string& name) const;  // -1 when absent
};

}  // namespace markerlab
