#pragma once
// Errors about a file: they carry the path, the place in it (line, frame, byte offset,
// field) and what was expected, so that a researcher can go and fix the file.
#include <filesystem>
#include <string>

#include "core/util/error.h"

namespace markerlab {

class FileError : public InputError {
 public:
  // Message: "<path>: <place>: <what>", or "<path>: <what>" when place is empty.
  FileError(const std::filesystem::path& path, const std::string& place, const std::string& what)
      : InputError(path.string() + ": " + (place.empty() ? "" : place + ": ") + what),
        path_(path) {}
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace markerlab
