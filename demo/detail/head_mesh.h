#pragma once
// The procedural head: a deformed UV sphere around the Y axis whose every vertex has an exact
// mirror vertex, so that paired markers and paired shapes can be mirror images to the bit.
#include "core/animation/scans.h"

namespace markerlab::demo {

// An even column count puts column 0 (the face) and column kColumns / 2 (the back of the
// head) on the midline, and column j mirrors column kColumns - j.
inline constexpr int kColumns = 80;
inline constexpr int kRings = 60;  // between the two poles
inline constexpr int kVertexCount = 2 + kRings * kColumns;

// Vertex 0 is the crown, kVertexCount - 1 the pole under the chin; columns wrap around.
int vertexAt(int ring, int column);
int ringOf(int vertex);
int columnOf(int vertex);
int mirrorVertex(int vertex);
// +X is the actor's left: columns 1 .. kColumns/2 - 1. The midline is the two midline
// columns and the poles.
bool onLeftHalf(int vertex);
bool onMidline(int vertex);

// Formulas are symmetric only up to rounding; copying the left half makes the mirror exact.
void makeSymmetric(VertexMatrix& field);
// The field mirrored at x = 0: what the right side does when the left side does `field`.
VertexMatrix mirroredField(const VertexMatrix& field);

struct FaceProportions {
  double widthScale;      // 1: a head 150 mm wide
  double heightScale;     // 1: 225 mm from the crown to under the chin
  double jawTaper;        // how much narrower the jaw is than the skull
  double noseMm;          // how far the nose tip stands out of the face
  double chinMm;          // how far the chin stands out
  double expressiveness;  // scales every expression
};

// The neutral head of an actor (mm, Y up, face toward +Z) and its triangles, the same for all.
VertexMatrix makeNeutral(const FaceProportions& f);
TriangleMatrix makeTriangles();

// The front vertex nearest to (x, y) of the reference head, scaled to the actor: on the
// midline column for x = 0, else on the left half.
int frontVertexNear(const VertexMatrix& neutral, const FaceProportions& f, double x, double y);
// The vertex of a column nearest to height y (reference head), for the markers on the skull.
int columnVertexNear(const VertexMatrix& neutral, const FaceProportions& f, int column, double y);

}  // namespace markerlab::demo
