#pragma once
// Takes as TRC (Motion Analysis Cortex, OpenSim): tab-separated text.
//
//   PathFileType  4  (X/Y/Z)  take.trc
//   DataRate  CameraRate  NumFrames  NumMarkers  Units  OrigDataRate  OrigDataStartFrame  OrigNumFrames
//   100  100  3000  38  mm  100  1  3000
//   Frame#  Time  root-1        root-2        ...
//                 X1  Y1  Z1    X2  Y2  Z2    ...
//   (an optional empty line)
//   1  0  114.8  -183.47  1101.28  ...
//
// Units mm, cm or m (converted to mm). An empty cell (or NaN, or a row that ends early) is a
// missing sample; a marker with any coordinate missing is a gap.
#include <filesystem>

#include "core/capture/take.h"

namespace markerlab {

// Throws FileError naming the line and column (both from 1) and what was expected there.
Take readTrcTake(const std::filesystem::path& path);

// In mm, shortest round-trip precision (reading back gives identical doubles), gaps as empty
// cells; frames numbered from 1, Time = index / rate. Written atomically. Throws FileError
// when a marker name cannot be a TRC column (tab, line break, empty) or the rate is not
// positive.
void writeTrcTake(const std::filesystem::path& path, const Take& take);

}  // namespace markerlab
