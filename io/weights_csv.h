#pragma once
// Blendshape weight tables (`*.weights.csv`): the ground truth a virtual actor was animated
// with, and what a solver writes. Header `frame,<shape>,...`, one row per frame.
#include <filesystem>

#include "core/animation/weights.h"

namespace markerlab {

// Throws FileError naming line and column: empty or malformed header, empty or duplicate
// shape name, wrong cell count, a frame that is not a non-negative integer or does not
// increase strictly, a weight that is not a finite number. Blank lines are ignored; a UTF-8
// byte order mark and CRLF line ends (spreadsheet exports) are accepted.
WeightTable readWeightsCsv(const std::filesystem::path& path);

// Writes atomically, each weight as the shortest decimal that reads back to the same double,
// so readWeightsCsv(writeWeightsCsv(t)) == t bit for bit. Throws FileError instead of writing
// a table readWeightsCsv would reject (inconsistent sizes, names with commas, ...).
void writeWeightsCsv(const std::filesystem::path& path, const WeightTable& weights);

}  // namespace markerlab
