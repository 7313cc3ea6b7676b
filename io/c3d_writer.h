#pragma once
// Writes a Take as a C3D file (c3d.org): Intel processor, float storage (POINT:SCALE -1),
// POINT:UNITS "mm", no analog data. A gap (NaN in any coordinate) is written as an invalid
// sample: coordinates 0 and residual -1; a valid sample has residual 0. readC3d gives back
// the same labels, rate and the coordinates rounded to float.
//
// Labels past 255 go to POINT:LABELS2, LABELS3, ...; more than 65535 frames are recorded in
// POINT:LONG_FRAMES and TRIAL:ACTUAL_START_FIELD / ACTUAL_END_FIELD (POINT:FRAMES and header
// word 5 then say 65535).
#include <filesystem>
#include <string>

#include "core/capture/take.h"

namespace markerlab {

// The bytes of the file. Throws FileError (naming `path`, used for messages only) for a take
// that C3D cannot hold: no markers or frames, more than 65535 markers, an empty label or one
// longer than 255 characters, a non-positive rate.
std::string c3dBytes(const Take& take, const std::filesystem::path& path = "take.c3d");

// c3dBytes written atomically (see atomic_file.h).
void writeC3d(const std::filesystem::path& path, const Take& take);

}  // namespace markerlab
