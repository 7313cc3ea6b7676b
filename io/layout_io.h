#pragma once
// Marker layout files (*.layout.json, formats.md).
#include <filesystem>
#include <string>

#include "core/capture/layout.h"

namespace markerlab {

// Reads and validates; every fault is a FileError naming the file and the marker.
Layout readLayout(const std::filesystem::path& path);
std::string layoutToJson(const Layout& layout);
void writeLayout(const std::filesystem::path& path, const Layout& layout);  // atomic

}  // namespace markerlab
