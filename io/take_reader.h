#pragma once
// The take readers and how one is chosen for a file: by content first (BTK's CanReadFile), by
// extension when no content test says yes. New take formats are added to takeReaders().
#include <filesystem>
#include <span>
#include <string_view>

#include "core/capture/take.h"
#include "io/take_io.h"

namespace markerlab {

struct TakeReader {
  std::string_view name;       // "C3D": for messages
  std::string_view extension;  // ".c3d": the usual one, lower case
  // `first`: the file's first bytes (file_kind.h's firstBytes); `path` for formats that need
  // to look further.
  bool (*canRead)(const std::filesystem::path& path, std::string_view first);
  // Fills the reader's part of `info` (C3D: info.c3d, nonFiniteSamples, warnings).
  Take (*read)(const std::filesystem::path& path, TakeReadInfo& info);
};

std::span<const TakeReader> takeReaders();  // C3D, TRC, CSV

// The first reader whose content test accepts `first`, or nullptr.
const TakeReader* takeReaderByContent(const std::filesystem::path& path, std::string_view first);
// The reader for the path's extension (any case), or nullptr.
const TakeReader* takeReaderByExtension(const std::filesystem::path& path);

}  // namespace markerlab
