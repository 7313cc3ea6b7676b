#pragma once
// What the header and the POINT (and TRIAL) parameters say about the 3D points: how many,
// their labels, scale, units, frames, rate and where their data starts. Each value is the
// parameter's, else the header's, and is checked against the file before any data is read.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "io/c3d/bytes.h"
#include "io/c3d/header.h"
#include "io/c3d/parameters.h"

namespace markerlab::c3d {

struct PointSection {
  int points = 0;
  double scale = 0.0;  // negative: float storage
  bool floatStorage = false;
  std::string units;        // POINT:UNITS trimmed; empty when missing or blank (mm)
  double unitFactor = 1.0;  // to mm
  int frames = 0;
  int firstFrame = 0, lastFrame = 0;  // as numbered by the file
  int dataStartBlock = 0;             // 1-based
  std::size_t dataOffset = 0;
  int analogSamplesPerFrame = 0;
  std::size_t frameBytes = 0;
  double rateHz = 0.0;
  std::vector<std::string> labels;  // one per point, unique
  int labelCount = 0;               // names in POINT:LABELS, LABELS2, ...: can exceed points
  // Contradictions read past (see C3dInfo::warnings), each naming the file and both values.
  std::vector<std::string> warnings;
};

// Throws FileError naming the parameter (or the header word standing in for it) and what was
// expected, for every value that cannot describe a readable take; nothing is allocated from a
// count before it is checked against the file's size.
PointSection readPointSection(const std::filesystem::path& path, const Header& header,
                              const ParameterValues& values);

}  // namespace markerlab::c3d
