#pragma once
// Every file MarkerLab writes goes to a temporary file beside the target and is renamed into
// place, so a crash, a full disk or a cancel never leaves a half-written result behind.
#include <filesystem>
#include <string_view>

namespace markerlab {

// Throws FileError when the folder cannot be written or the rename fails.
void writeFileAtomically(const std::filesystem::path& path, std::string_view contents);

}  // namespace markerlab
