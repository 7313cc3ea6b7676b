#include "demo/detail/head_mesh.h"

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "demo/detail/demo_math.h"

namespace markerlab::demo {
namespace {

bool isPole(int vertex) {
  return vertex == 0 || vertex == kVertexCount - 1;
}

Eigen::Vector3d reflected(const Eigen::Vector3d& p) {
  return {-p.x(), p.y(), p.z()};
}

// A smooth, human-looking head: a superellipse profile (flat forehead and face, not a ball),
// a narrower jaw, and nose, brows, eye sockets, cheekbones, lips and chin pushed out of the
// front. Feature sizes are for the reference head and scale with the actor's proportions.
Eigen::Vector3d headPoint(const FaceProportions& f, double theta, double phi) {
  const double uy = std::cos(theta);
  const double n = uy > 0.0 ? 2.6 : 4.0;  // the crown rounder than the jaw
  const double ring = std::pow(1.0 - std::pow(std::abs(uy), n), 1.0 / n);
  const double ux = ring * std::sin(phi);
  const double uz = ring * std::cos(phi);
  const double taper = 1.0 - f.jawTaper * smoothstep(-uy / 0.9);
  const double depthMm = 100.0 + 8.0 * (2.0 * smoothstep(0.5 + uz) - 1.0);  // face deeper than back
  const double x = 75.0 * f.widthScale * taper * ux;
  const double y = f.heightScale * (25.0 + (112.5 + 2.5 * uy) * uy);
  double z = depthMm * uz;

  const double xs = x / f.widthScale;
  const double ys = y / f.heightScale;
  const double ax = std::abs(xs);
  const double relief = f.noseMm * bump(xs / 14.0, (ys - 4.0) / 14.0) +
                        0.35 * f.noseMm * bump(xs / 9.0, (ys - 24.0) / 24.0) -
                        7.0 * bump((ax - 32.0) / 16.0, (ys - 34.0) / 12.0) +
                        3.0 * bump((ax - 28.0) / 28.0, (ys - 57.0) / 9.0) +
                        3.0 * bump((ax - 47.0) / 18.0, (ys - 12.0) / 15.0) +
                        5.0 * bump(xs / 26.0, (ys + 34.0) / 13.0) +
                        f.chinMm * bump(xs / 24.0, (ys + 66.0) / 15.0);
  z += smoothstep((std::cos(phi) - 0.4) / 0.4) * relief;
  return {x, y, z};
}

}  // namespace

int vertexAt(int ring, int column) {
  return 1 + ring * kColumns + ((column % kColumns) + kColumns) % kColumns;
}
int ringOf(int vertex) {
  return (vertex - 1) / kColumns;
}
int columnOf(int vertex) {
  return (vertex - 1) % kColumns;
}

int mirrorVertex(int vertex) {
  if (isPole(vertex)) return vertex;
  return vertexAt(ringOf(vertex), kColumns - columnOf(vertex));
}

bool onLeftHalf(int vertex) {
  if (isPole(vertex)) return false;
  const int c = columnOf(vertex);
  return c > 0 && c < kColumns / 2;
}
bool onMidline(int vertex) {
  if (isPole(vertex)) return true;
  const int c = columnOf(vertex);
  return c == 0 || c == kColumns / 2;
}

void makeSymmetric(VertexMatrix& field) {
  for (int v = 0; v < kVertexCount; ++v) {
    if (onMidline(v)) field(v, 0) = 0.0;
    if (!onLeftHalf(v)) continue;
    field.row(mirrorVertex(v)) = reflected(field.row(v).transpose()).transpose();
  }
}

VertexMatrix mirroredField(const VertexMatrix& field) {
  VertexMatrix out(field.rows(), 3);
  for (int v = 0; v < kVertexCount; ++v)
    out.row(v) = reflected(field.row(mirrorVertex(v)).transpose()).transpose();
  return out;
}

VertexMatrix makeNeutral(const FaceProportions& f) {
  VertexMatrix v(kVertexCount, 3);
  v.row(0) = headPoint(f, 0.0, 0.0).transpose();
  v.row(kVertexCount - 1) = headPoint(f, std::numbers::pi, 0.0).transpose();
  for (int r = 0; r < kRings; ++r) {
    // Rings closer together around the face (t = 1/2) than at the poles, where the skull
    // needs no detail: 3.5 mm apart at the mouth and eyes.
    const double t = static_cast<double>(r + 1) / (kRings + 1);
    const double theta = std::numbers::pi * t + 0.4 * std::sin(2.0 * std::numbers::pi * t) / 2.0;
    for (int c = 0; c < kColumns; ++c)
      v.row(vertexAt(r, c)) =
          headPoint(f, theta, 2.0 * std::numbers::pi * c / kColumns).transpose();
  }
  makeSymmetric(v);
  return v;
}

// Counter-clockwise seen from outside. The quad diagonal flips at the midline so that the
// triangulation, too, is its own mirror image.
TriangleMatrix makeTriangles() {
  std::vector<std::array<int, 3>> t;
  for (int c = 0; c < kColumns; ++c) {
    t.push_back({0, vertexAt(0, c), vertexAt(0, c + 1)});
    t.push_back({kVertexCount - 1, vertexAt(kRings - 1, c + 1), vertexAt(kRings - 1, c)});
  }
  for (int r = 0; r + 1 < kRings; ++r)
    for (int c = 0; c < kColumns; ++c) {
      const int a = vertexAt(r, c), b = vertexAt(r + 1, c), cc = vertexAt(r + 1, c + 1),
                d = vertexAt(r, c + 1);
      if (c < kColumns / 2) {
        t.push_back({a, b, cc});
        t.push_back({a, cc, d});
      } else {
        t.push_back({a, b, d});
        t.push_back({b, cc, d});
      }
    }
  TriangleMatrix out(static_cast<Eigen::Index>(t.size()), 3);
  for (std::size_t i = 0; i < t.size(); ++i)
    for (int k = 0; k < 3; ++k) out(static_cast<Eigen::Index>(i), k) = t[i][k];
  return out;
}

int frontVertexNear(const VertexMatrix& neutral, const FaceProportions& f, double x, double y) {
  const double tx = x * f.widthScale, ty = y * f.heightScale;
  int best = -1;
  double bestDistance = 0.0;
  const int firstColumn = x == 0.0 ? 0 : 1;
  const int lastColumn = x == 0.0 ? 0 : kColumns / 4;
  for (int r = 0; r < kRings; ++r)
    for (int c = firstColumn; c <= lastColumn; ++c) {
      const int v = vertexAt(r, c);
      const double dx = neutral(v, 0) - tx, dy = neutral(v, 1) - ty;
      const double d = dx * dx + dy * dy;
      if (best < 0 || d < bestDistance) {
        best = v;
        bestDistance = d;
      }
    }
  return best;
}

int columnVertexNear(const VertexMatrix& neutral, const FaceProportions& f, int column, double y) {
  int best = -1;
  double bestDistance = 0.0;
  for (int r = 0; r < kRings; ++r) {
    const int v = vertexAt(r, column);
    const double d = std::abs(neutral(v, 1) - y * f.heightScale);
    if (best < 0 || d < bestDistance) {
      best = v;
      bestDistance = d;
    }
  }
  return best;
}

}  // namespace markerlab::demo
