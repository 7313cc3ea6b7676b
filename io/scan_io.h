#pragma once
// 3D head scans: the neutral and the expression meshes an actor's blendshapes are made of.
// Parallel blendshapes are matched by vertex index, so every reader keeps the file's vertex
// order exactly: the i-th vertex of the file is row i of `vertices`.
#include <filesystem>

#include "core/animation/scans.h"

namespace markerlab {

struct ScanMesh {
  VertexMatrix vertices;     // mm, in file order
  TriangleMatrix triangles;  // 0-based; polygons fan-triangulated (v0 vi vi+1)
};

// Reads positions and faces (colours, normals, texture coordinates are ignored) from
//  - .obj: MarkerLab's own strict parser (double precision; `v` and `f` lines, 1-based or
//    negative indices, `f a/t/n` accepted, every other statement ignored);
//  - .ply (ASCII and binary; vertex and face elements), .off (ASCII), .stl (ASCII and
//    binary): OpenMesh, which stores single precision (about 1e-5 mm at head size). PLY and OFF
//    files are checked first (openmesh_guard.h), since OpenMesh's readers trust their counts. STL
//    has no shared vertices: OpenMesh merges bit-identical corners, in order of first appearance,
//    and drops degenerate triangles.
// Fan triangles that repeat a vertex are dropped. A file with vertices but no faces (a point
// cloud) gives an empty `triangles`. Safe to call from several threads (OpenMesh reads are
// serialised; OBJ reads run in parallel).
// Throws FileError: missing or unreadable file, unsupported extension, no vertices, a
// malformed `v`/`f` line (naming the line), a face index out of range (naming the OBJ line or
// the 0-based PLY/OFF face), a PLY/OFF value that is not a number or a file that ends early.
// OpenMesh's own messages go into the FileError instead of the console. ASCII STL is parsed
// leniently by OpenMesh: a bad number there goes unnoticed.
ScanMesh readScan(const std::filesystem::path& path);

// Writes `v x y z` (6 decimals, trailing zeros dropped: exact to 5e-7 mm) and `f a b c`
// (1-based) atomically. Throws FileError when a triangle names a vertex that does not exist,
// a position is not finite, or the file cannot be written.
void writeObj(const std::filesystem::path& path, const VertexMatrix& vertices,
              const TriangleMatrix& triangles);

}  // namespace markerlab
