#pragma once
// SHA-256 of a file's bytes, as `sha256sum` prints it: results.json records the study file's
// hash so that parts of one study run on many machines can be checked to be of the same
// study before they are merged (and a researcher can check it by hand).
#include <filesystem>
#include <string>
#include <string_view>

namespace markerlab {

// Lower-case hex, 64 characters (FIPS 180-4).
std::string sha256Hex(std::string_view bytes);

// The hash of a study file; throws FileError naming the file when it cannot be read.
std::string fileSha256(const std::filesystem::path& path);

// The hash of what a study's analysis reads besides the study file: SHA-256 of one line
// "NAME<TAB>HASH<LF>" per file the study names (studyNamedFiles: the name as the study
// writes it, the hash of the file's bytes), in the study's order. Two runs on changed takes,
// layouts or scans differ in it even where the study file is the same. Throws FileError
// naming a file that cannot be read.
std::string studyFilesSha256(const std::filesystem::path& studyPath);

}  // namespace markerlab
