#pragma once
// What the neutral scan's surface says about where a marker can sit: vertex normals, the skin
// as the largest connected piece of the mesh, the open edges (eye and mouth openings, the neck
// cut), and how much of the front hemisphere sees each vertex.
#include <Eigen/Core>
#include <vector>

#include "core/animation/scans.h"

namespace markerlab {

// Area-weighted vertex normals, unit length (zero for a vertex in no triangle). Oriented so
// that they point away from the centroid on the whole (a mesh wound the other way is flipped).
VertexMatrix vertexNormals(const VertexMatrix& vertices, const TriangleMatrix& triangles);

// 1 for the vertices of the connected piece with the most vertices (the skin; a separate
// eyeball, teeth or tongue mesh is another piece), else 0.
std::vector<char> largestComponent(int vertexCount, const TriangleMatrix& triangles);

// The closed loops of open edges (edges in exactly one triangle), each in walking order,
// longest first. A vertex where the walk is ambiguous ends its loop.
std::vector<std::vector<int>> boundaryLoops(int vertexCount, const TriangleMatrix& triangles);

// Per vertex, the fraction of `directions` (unit vectors toward a far camera) from which it is
// seen: it faces the camera (normal . direction >= minFacingCosine) and nothing of the mesh is
// in front of it, by an orthographic depth buffer of `pixelMm` per direction (a vertex counts
// as unoccluded when it is within 0.5 mm plus the depth its slope spans in one pixel of the
// nearest surface there). Directions run in parallel; the result does not depend on threads.
std::vector<double> visibleFraction(const VertexMatrix& vertices, const TriangleMatrix& triangles,
                                    const VertexMatrix& normals,
                                    const std::vector<Eigen::Vector3d>& directions,
                                    double minFacingCosine, double pixelMm, int threads);

// `count` directions spread evenly over the hemisphere about `pole` (a Fibonacci lattice,
// equal area each), built on the orthonormal frame (pole, a, b).
std::vector<Eigen::Vector3d> hemisphereDirections(const Eigen::Vector3d& pole,
                                                  const Eigen::Vector3d& a,
                                                  const Eigen::Vector3d& b, int count);

}  // namespace markerlab
