#pragma once
// One entry point for reading a take, whatever its format: the CLI and the GUI open takes by
// path and should not need to know the formats.
#include <filesystem>

#include "core/take.h"

namespace markerlab {

// By extension, case-insensitive: .c3d (readC3d), .csv (readCsvTake, 100 Hz unless the file
// says otherwise). Throws FileError for a missing file or an unsupported extension.
Take readTake(const std::filesystem::path& path);

}  // namespace markerlab
