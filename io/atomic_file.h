#pragma once
// Every file MarkerLab writes goes to a temporary file beside the target and is renamed into
// place, so a crash, a full disk or a cancel never leaves a half-written result behind.
#include <filesystem>
#include <string_view>

namespace markerlab {

// Throws FileError when the folder cannot be written or the rename fails.
void writeFileAtomically(const std::filesystem::path& path, std::string_view contents);

// `folder / name`, the folder created if needed; throws FileError when it cannot be, or when
// the file exists and `overwrite` is false (nothing is replaced by surprise).
std::filesystem::path outputFileIn(const std::filesystem::path& folder, std::string_view name,
                                   bool overwrite);

}  // namespace markerlab
