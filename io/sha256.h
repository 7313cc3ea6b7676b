#pragma once
// SHA-256 of a file's bytes, as `sha256sum` prints it: results.json records the study file's
// hash so that parts of one study run on many machines can be checked to be of the same
// study before they are merged (and a researcher can check it by hand).
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace markerlab {

// SHA-256 of bytes given piece by piece, so that a file is hashed through a small buffer
// rather than read whole (a take of 1M frames is 1.1 GB, held beside the study's samples).
class Sha256 {
 public:
  void update(const unsigned char* data, std::size_t size);
  // Lower-case hex, 64 characters, of the bytes so far (FIPS 180-4).
  std::string hex() const;

 private:
  std::array<std::uint32_t, 8> h_ = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                                     0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  std::array<unsigned char, 64> block_{};  // the bytes of a block not yet complete
  std::size_t pending_ = 0;
  std::uint64_t length_ = 0;
};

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
