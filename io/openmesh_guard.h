#pragma once
// Internal to io/: what OpenMesh's PLY and OFF readers trust about a file, checked before they
// see it. They read as many entries as a count says, from a stream whose failures they do not
// test: a property line before any element made the PLY reader write through an empty list
// (a crash), a count of two billion in a small file kept it looping, and an OFF file whose
// counts do not parse left them uninitialised, so that the reader allocated until memory ran
// out (all found by fuzz_scan).
#include <filesystem>

namespace markerlab {

// Throws FileError naming the header line unless the file starts with `ply`, a `format` line
// (ascii, binary_little_endian or binary_big_endian, version 1.0), then only `comment`,
// `obj_info`, `element vertex|face COUNT` and, after an element, `property TYPE NAME` or
// `property list COUNT_TYPE ITEM_TYPE NAME` lines up to `end_header`, the vertex element with
// x, y and z, the face element with a vertex_indices (or vertex_index) list; or, naming the entry
// ("face 12"), when the body does not hold the entries the header promises: ASCII values that
// are not numbers (integers for the integer types), lists shorter than their length, a binary
// list that runs past the end of the file.
void checkPlyFile(const std::filesystem::path& path);

// Throws FileError naming the line unless the file is an ASCII OFF file: a [ST][C][N]OFF
// keyword alone on its line, three counts that parse, that many vertex lines of at least three
// numbers, then that many face lines of a vertex count k >= 1 and k vertex indices below the
// vertex count. Binary OFF (`OFF BINARY`) is refused: OpenMesh's reader trusts its counts just
// the same, and this check reads ASCII only.
void checkOffFile(const std::filesystem::path& path);

}  // namespace markerlab
