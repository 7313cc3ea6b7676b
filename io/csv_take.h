#pragma once
// Takes as CSV: the simplest exchange format, for spreadsheets and scripts.
//
//   # rate_hz=100                      (optional; written always)
//   frame,<name>_X,<name>_Y,<name>_Z,...
//   0,1.25,-3.5,1020.75,...
//
// Frames are numbered from 0, one row each, in millimetres. An empty cell or NaN is a missing
// sample; a marker with any of its three cells missing is a gap (all three NaN).
#include <filesystem>

#include "core/capture/take.h"

namespace markerlab {

// rateHz is used when the file has no "# rate_hz=" line. Throws FileError naming the line
// and column (both from 1) and what was expected there.
Take readCsvTake(const std::filesystem::path& path, double rateHz = 100.0);

// Shortest round-trip precision: reading the file back gives identical doubles. Written
// atomically (see atomic_file.h). Throws FileError when a marker name cannot be a column name.
void writeCsvTake(const std::filesystem::path& path, const Take& take);

}  // namespace markerlab
