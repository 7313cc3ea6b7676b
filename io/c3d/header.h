#pragma once
// The C3D header (block 1) and the processor byte that fixes how every number is stored.
#include <cstddef>
#include <filesystem>

#include "io/c3d/bytes.h"

namespace markerlab::c3d {

struct Header {
  const Bytes* file = nullptr;     // the file's start (up to kStartBytes)
  std::size_t fileSize = 0;        // the whole file's
  Decoder decoder;                 // from the processor byte of the first parameter block
  int parameterBlock = 0;          // 1-based, as the file counts blocks
  std::size_t parameterStart = 0;  // byte offset of the parameter section

  // Word k (1-based, as spec/c3d.md numbers them) in the file's byte order.
  int word(int k) const { return decoder.u16(&(*file)[2 * (k - 1)]); }
  double real(int k) const { return decoder.f32(&(*file)[2 * (k - 1)]); }
  std::size_t blocks() const { return (fileSize + kBlock - 1) / kBlock; }
};

// Throws FileError naming the header byte: an empty or too short file, a wrong key byte (not a
// C3D file), a parameter section outside the file, an unknown processor type. `file` is the
// start of a file of `fileSize` bytes (all of it, or kStartBytes), and must outlive the Header.
Header readHeader(const std::filesystem::path& path, const Bytes& file, std::size_t fileSize);

}  // namespace markerlab::c3d
