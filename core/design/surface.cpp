#include "core/design/surface.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>

#include "core/util/parallel.h"

namespace markerlab {

VertexMatrix vertexNormals(const VertexMatrix& vertices, const TriangleMatrix& triangles) {
  VertexMatrix normals = VertexMatrix::Zero(vertices.rows(), 3);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t) {
    const Eigen::Vector3d a = vertices.row(triangles(t, 0)), b = vertices.row(triangles(t, 1)),
                          c = vertices.row(triangles(t, 2));
    const Eigen::RowVector3d n = (b - a).cross(c - a).transpose();  // length: twice the area
    for (int k = 0; k < 3; ++k) normals.row(triangles(t, k)) += n;
  }
  const Eigen::RowVector3d centroid = vertices.colwise().mean();
  double outward = 0;
  for (Eigen::Index v = 0; v < vertices.rows(); ++v) {
    const double length = normals.row(v).norm();
    if (length > 0) normals.row(v) /= length;
    outward += normals.row(v).dot(vertices.row(v) - centroid);
  }
  if (outward < 0) normals = -normals;
  return normals;
}

std::vector<char> largestComponent(int vertexCount, const TriangleMatrix& triangles) {
  std::vector<int> parent(vertexCount);
  std::iota(parent.begin(), parent.end(), 0);
  const auto root = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
    for (int k = 1; k < 3; ++k) {
      const int a = root(triangles(t, 0)), b = root(triangles(t, k));
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  std::vector<int> size(vertexCount, 0);
  std::vector<char> inTriangle(vertexCount, 0);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) inTriangle[triangles(t, k)] = 1;
  for (int v = 0; v < vertexCount; ++v)
    if (inTriangle[v]) ++size[root(v)];
  const int biggest = static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin());
  std::vector<char> out(vertexCount, 0);
  for (int v = 0; v < vertexCount; ++v) out[v] = inTriangle[v] && root(v) == biggest;
  return out;
}

std::vector<std::vector<int>> boundaryLoops(int vertexCount, const TriangleMatrix& triangles) {
  std::map<std::pair<int, int>, int> edgeUse;  // undirected edge -> triangles using it
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = triangles(t, k), b = triangles(t, (k + 1) % 3);
      ++edgeUse[{std::min(a, b), std::max(a, b)}];
    }
  std::vector<std::vector<int>> next(vertexCount);
  for (const auto& [edge, uses] : edgeUse)
    if (uses == 1) {
      next[edge.first].push_back(edge.second);
      next[edge.second].push_back(edge.first);
    }
  std::vector<char> done(vertexCount, 0);
  std::vector<std::vector<int>> loops;
  for (int start = 0; start < vertexCount; ++start) {
    if (done[start] || next[start].size() != 2) continue;
    std::vector<int> loop{start};
    done[start] = 1;
    int previous = start, current = next[start][0];
    while (current != start && !done[current] && next[current].size() == 2) {
      loop.push_back(current);
      done[current] = 1;
      const int step = next[current][0] == previous ? next[current][1] : next[current][0];
      previous = current;
      current = step;
    }
    if (current == start && loop.size() >= 3) loops.push_back(std::move(loop));
  }
  std::stable_sort(loops.begin(), loops.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return loops;
}

std::vector<Eigen::Vector3d> hemisphereDirections(const Eigen::Vector3d& pole,
                                                  const Eigen::Vector3d& a,
                                                  const Eigen::Vector3d& b, int count) {
  std::vector<Eigen::Vector3d> out;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < count; ++i) {
    const double z = (i + 0.5) / count;  // uniform in cos(polar angle): equal areas
    const double r = std::sqrt(1.0 - z * z), phi = golden * i;
    out.push_back((z * pole + r * std::cos(phi) * a + r * std::sin(phi) * b).normalized());
  }
  return out;
}

namespace {

// The vertices seen from one direction (0/1 each).
std::vector<char> seenFrom(const VertexMatrix& vertices, const TriangleMatrix& triangles,
                           const VertexMatrix& normals, const Eigen::Vector3d& d,
                           double minFacingCosine, double pixelMm) {
  const int n = static_cast<int>(vertices.rows());
  const Eigen::Vector3d e1 = d.unitOrthogonal(), e2 = d.cross(e1);
  Eigen::MatrixX3d uvz(n, 3);
  for (int v = 0; v < n; ++v) {
    const Eigen::Vector3d p = vertices.row(v).transpose();
    uvz.row(v) << p.dot(e1) / pixelMm, p.dot(e2) / pixelMm, p.dot(d);
  }
  const double u0 = uvz.col(0).minCoeff() - 1, v0 = uvz.col(1).minCoeff() - 1;
  const int width = static_cast<int>(uvz.col(0).maxCoeff() - u0) + 2;
  const int height = static_cast<int>(uvz.col(1).maxCoeff() - v0) + 2;
  std::vector<double> depth(static_cast<std::size_t>(width) * height,
                            -std::numeric_limits<double>::infinity());
  for (Eigen::Index t = 0; t < triangles.rows(); ++t) {
    Eigen::Vector3d u, w, z;
    for (int k = 0; k < 3; ++k) {
      u[k] = uvz(triangles(t, k), 0) - u0;
      w[k] = uvz(triangles(t, k), 1) - v0;
      z[k] = uvz(triangles(t, k), 2);
    }
    const double area = (u[1] - u[0]) * (w[2] - w[0]) - (u[2] - u[0]) * (w[1] - w[0]);
    if (std::abs(area) < 1e-12) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(u.minCoeff())));
    const int x1 = std::min(width - 1, static_cast<int>(std::ceil(u.maxCoeff())));
    const int y0 = std::max(0, static_cast<int>(std::floor(w.minCoeff())));
    const int y1 = std::min(height - 1, static_cast<int>(std::ceil(w.maxCoeff())));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        const double b0 = ((u[1] - px) * (w[2] - py) - (u[2] - px) * (w[1] - py)) / area;
        const double b1 = ((u[2] - px) * (w[0] - py) - (u[0] - px) * (w[2] - py)) / area;
        const double b2 = 1.0 - b0 - b1;
        if (b0 < -1e-9 || b1 < -1e-9 || b2 < -1e-9) continue;
        double& cell = depth[static_cast<std::size_t>(y) * width + x];
        cell = std::max(cell, b0 * z[0] + b1 * z[1] + b2 * z[2]);
      }
  }
  std::vector<char> seen(n, 0);
  for (int v = 0; v < n; ++v) {
    const double facing = normals.row(v).dot(d.transpose());
    if (!(facing >= minFacingCosine)) continue;
    const int x = static_cast<int>(uvz(v, 0) - u0), y = static_cast<int>(uvz(v, 1) - v0);
    const double slope = std::sqrt(std::max(0.0, 1.0 - facing * facing)) / facing;
    const double nearest = depth[static_cast<std::size_t>(y) * width + x];
    seen[v] = uvz(v, 2) >= nearest - (0.5 + slope * pixelMm);
  }
  return seen;
}

}  // namespace

std::vector<double> visibleFraction(const VertexMatrix& vertices, const TriangleMatrix& triangles,
                                    const VertexMatrix& normals,
                                    const std::vector<Eigen::Vector3d>& directions,
                                    double minFacingCosine, double pixelMm, int threads) {
  const int n = static_cast<int>(vertices.rows());
  std::vector<std::vector<char>> seen(directions.size());
  parallelFor(0, static_cast<int>(directions.size()), threads, [&](int i) {
    seen[i] = seenFrom(vertices, triangles, normals, directions[i], minFacingCosine, pixelMm);
  });
  std::vector<double> out(n, 0.0);
  if (directions.empty()) return out;
  for (int v = 0; v < n; ++v) {
    int count = 0;
    for (const auto& s : seen) count += s[v];
    out[v] = static_cast<double>(count) / static_cast<double>(directions.size());
  }
  return out;
}

}  // namespace markerlab
